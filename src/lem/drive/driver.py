"""The pieces every load path shares (sec. 4.3): one equilibrium, the failure rule, breaking
and re-stabilising, recording a row, the stop test. The strain-stepping loop (stepping.py) and
the event-driven loop (events.py) are written with these and nothing else."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..elements.base import ElementModel
from ..geometry.network import Network
from ..scene import Scene
from ..solve.constraints import Constraints, Equilibrium
from ..solve.dynamic import solve_dynamic
from ..solve.equilibrium import solve_cg, solve_linear
from ..solve.factor import StiffnessCache
from ..solve.updates import LinearSystem
from .grips import Grips, reaction, stabilise

# the exact energy's forces carry a round-off of ~eps k a per element, a residual floor of
# ~ROUNDOFF_FLOOR / |strain| that no iteration goes below (derivations.md)
ROUNDOFF_FLOOR = 64 * np.finfo(float).eps


@dataclass
class History:
    """What one load path recorded, row by row (row 0 is the unloaded state)."""

    strain: list = field(default_factory=lambda: [0.0])
    stress: list = field(default_factory=lambda: [0.0])
    elastic_stress: list = field(default_factory=lambda: [0.0])  # before the row's breaks
    energy: list = field(default_factory=lambda: [0.0])  # elastic energy after the row
    n_broken: list = field(default_factory=lambda: [0])
    iterations: list = field(default_factory=lambda: [0])
    cycles: list = field(default_factory=lambda: [0])
    residual: list = field(default_factory=lambda: [0.0])
    converged: list = field(default_factory=lambda: [True])
    wall_time: list = field(default_factory=lambda: [0.0])


@dataclass
class Breaks:
    """Every break in order: the element, the macroscopic stress of the state it broke from
    (the load of a load-controlled test, for bursts) and the elastic energy released at fixed
    grips (shared equally by the elements broken together)."""

    element: list = field(default_factory=list)
    stress: list = field(default_factory=list)
    energy_released: list = field(default_factory=list)
    pending: tuple = ()  # (first index, count, energy before) awaiting the next equilibrium


@dataclass
class Run:
    """A finished simulation: the sample, its history and final state."""

    scene: Scene
    network: Network
    model: ElementModel
    grips: Grips
    history: History
    breaks: Breaks
    broken_step: np.ndarray  # (M,) int, -1 where intact
    u_final: np.ndarray
    u_elastic: np.ndarray  # equilibrium of the first step, before any break there
    elastic_carrying: np.ndarray  # (N,) bool: nodes carrying load in u_elastic (measure.py)
    method: str
    method_reason: str
    status: str
    factorisations: int
    wall_time: float
    notes: list = field(default_factory=list)  # warnings a user must read (result attrs)
    step_overshoot: float = 0.0  # largest failure index - 1 at a step's first failure check
    elastic_end_forces: np.ndarray | None = None  # (M, 2) ElementModel.end_forces at u_elastic
    updates: int = 0  # rank-1 terms added to factors instead of refactorising (solve/updates.py)


def _linear(driver, constraints, u, tol, force_scale):
    return solve_linear(driver.model, constraints, u, driver.cache, tol, force_scale,
                        driver.scene.solver.max_iter)


def _cg(driver, constraints, u, tol, force_scale):
    precondition = driver.scene.solver.preconditioner == "stiffness"
    return solve_cg(driver.model, constraints, u, driver.cache if precondition else None, tol,
                    force_scale, driver.scene.solver.max_iter)


def _dynamic(driver, constraints, u, tol, force_scale):
    s = driver.scene.solver
    return solve_dynamic(driver.model, constraints, u, driver.cache, tol, force_scale,
                         s.max_iter, s.time_step, s.damping, driver.model.network.spacing)


def _lammps(driver, constraints, u, tol, force_scale):
    """The cohesive DEM reference: LAMMPS's damped dynamics to rest (lem.reference.lammps_bpm).
    Converged means LAMMPS's own residual met ``tol``; the gradient is our element's at
    LAMMPS's state (the grip reaction of the same bonds). Damped dynamics creeps below
    ``TOL_FLOOR`` (1e-7: 3e5 steps on 30 disks, 1e-8: 2e6): solver.tol is raised to it."""
    from ..reference.lammps_bpm import TOL_FLOOR, run_bpm, unavailable
    from ..scene import SceneError

    reason = unavailable()
    if reason:
        raise SceneError(f"scene key 'model.type': dem needs LAMMPS: {reason}")
    ref = run_bpm(driver.model, constraints, tol=max(tol, TOL_FLOOR))
    grad = np.empty_like(ref.u)
    energy = driver.model.energy_gradient(ref.u, grad)
    msg = (f"LAMMPS: {ref.steps} steps, residual {ref.residual:.2g}, {ref.bad_rows} bad "
           "bond/local rows" if ref.converged else
           f"LAMMPS did not come to rest in {ref.steps} steps (residual {ref.residual:.2g})")
    return Equilibrium(ref.u, grad, energy, ref.steps, ref.residual, ref.converged, msg)


@dataclass(frozen=True)
class Method:
    """A solver.method: which energy (small-displacement or exact), which equilibrium solver,
    which load path (``steps``: strain steps with relaxation cycles; ``events``: one break per
    event at its exact load)."""

    linear: bool
    solve: object
    path: str


METHODS = {
    "linear": Method(True, _linear, "steps"),
    "event": Method(True, _linear, "events"),
    "cg": Method(False, _cg, "steps"),
    "dynamic": Method(False, _dynamic, "steps"),
    "lammps": Method(True, _lammps, "steps"),  # model.type dem only (drive/auto.py)
}


class Driver:
    """The state of one load path and the operations on it."""

    def __init__(self, scene: Scene, model: ElementModel, grips: Grips, method: str, progress):
        self.scene = scene
        self.model = model
        self.grips = grips
        self.method = METHODS[method]
        self.progress = progress
        self.constraints = stabilise(model, grips, model.zeros(), 0.0)
        # small-displacement methods: broken elements keep a residual stiffness, the free set
        # is fixed and one factor is updated (solve/updates.py); the exact energy re-pins
        # what breaks leave loose and preconditions with a refreshed factor
        self.fixed_pattern = self.method.linear
        self.cache = (LinearSystem if self.fixed_pattern else StiffnessCache)(model,
                                                                              self.constraints)
        self.factorisations = 0
        self.unit_scale = model.unit_force()
        self.history = History()
        self.breaks = Breaks()
        self.broken_step = np.full(model.network.n_elements, -1, dtype=np.int64)
        self.u_elastic = None
        self.elastic_end_forces = None
        self.carrying = np.zeros(model.n_nodes, dtype=bool)
        self.status = "completed"
        self.notes: list[str] = []
        self.peak = 0.0
        self.n_broken = 0
        self._floor_noted = False

    # ---- equilibrium -----------------------------------------------------------------------
    def equilibrium(self, constraints: Constraints, u: np.ndarray,
                    force_scale: float) -> Equilibrium:
        tol = self.scene.solver.tol
        if not self.model.linear:
            floor = ROUNDOFF_FLOOR * self.unit_scale / force_scale
            if floor > tol:
                tol = floor
                if not self._floor_noted:
                    self._floor_noted = True
                    self.notes.append(
                        f"solver.tol {self.scene.solver.tol:g} is below the round-off floor of "
                        f"the exact energy at strain {constraints.scale:.3g} ({floor:.2g} = 64 "
                        "eps / |strain|): such equilibria converged to the floor")
        return self.method.solve(self, constraints, u, tol, force_scale)

    def stress(self, eq: Equilibrium) -> float:
        """Grip reaction over the width (eq. 2): stress, or current density for fuses."""
        return reaction(eq.grad, self.grips) / self.grips.width

    def elastic_state(self, u: np.ndarray) -> None:
        """Keep the first equilibrium before any break: E and nu are measured on it."""
        if self.u_elastic is None:
            self.u_elastic = u.copy()
            self.carrying = self.model.carrying_nodes(u)
            if self.model.network.particles is not None and self.model.length_dofs:  # contacts (post/contacts.py)
                self.elastic_end_forces = self.model.end_forces(u)

    # ---- failure ---------------------------------------------------------------------------
    def critical(self, u: np.ndarray) -> tuple[np.ndarray, float]:
        """Elements to break now by the failure rule (sec. 4.3: all with index > 1, or only the
        one with the largest index) and that largest index over the intact elements."""
        index = self.model.failure_index(u)
        index[~self.model.intact] = -np.inf
        best = int(np.argmax(index)) if index.size else 0
        largest = float(index[best]) if index.size else -np.inf
        if self.scene.failure.rule == "most-critical":
            chosen = np.array([best]) if largest > 1.0 else np.empty(0, dtype=np.int64)
        else:
            chosen = np.flatnonzero(index > 1.0)
        return chosen, largest

    def break_elements(self, elements: np.ndarray, stamp: int, u: np.ndarray, scale: float,
                       stress: float, energy: float) -> None:
        """Break, log, and (exact energy) re-stabilise; the factor is rebuilt only if the free
        set changed.
        ``energy`` is the elastic energy of the state they broke from; the energy released is
        completed by :meth:`settled` at the next equilibrium."""
        self.broken_step[elements] = stamp
        self.n_broken += elements.size
        b = self.breaks
        b.pending = (len(b.element), elements.size, energy)
        b.element.extend(int(e) for e in elements)
        b.stress.extend([stress] * elements.size)
        b.energy_released.extend([np.nan] * elements.size)
        self.model.break_elements(elements)
        if self.fixed_pattern:  # the residual stiffness keeps it definite (solve/updates.py)
            c = self.constraints
            self.constraints = Constraints(c.fixed, c.template, scale)
            return
        new = stabilise(self.model, self.grips, u, scale)
        if not np.array_equal(new.fixed, self.constraints.fixed):
            self.factorisations += self.cache.factorisations
            self.cache = StiffnessCache(self.model, new)
        self.constraints = new

    def settled(self, energy: float) -> None:
        """The equilibrium after a break at the same load: share out the energy released."""
        b = self.breaks
        if b.pending:
            first, count, before = b.pending
            b.energy_released[first:first + count] = [(before - energy) / count] * count
            b.pending = ()

    # ---- records ---------------------------------------------------------------------------
    def record(self, strain, stress, elastic, energy, iterations, cycles, residual, converged,
               t0) -> None:
        h = self.history
        h.strain.append(strain)
        h.stress.append(stress)
        h.elastic_stress.append(elastic)
        h.energy.append(energy)
        h.n_broken.append(self.n_broken)
        h.iterations.append(iterations)
        h.cycles.append(cycles)
        h.residual.append(residual)
        h.converged.append(converged)
        h.wall_time.append(time.perf_counter() - t0)

    def stop(self, stress: float, where: str) -> bool:
        """Stop once elements broke and the stress fell below failure.stop_stress_ratio of its
        peak (sets the status)."""
        ratio = self.scene.failure.stop_stress_ratio
        if (ratio > 0 and self.peak > 0 and self.n_broken > 0
                and abs(stress) <= ratio * self.peak):
            self.status = f"sample failed: stress fell below {ratio:g} of its peak at {where}"
            return True
        return False

    def finish(self, u: np.ndarray, method: str, reason: str, t_start: float,
               overshoot: float = 0.0) -> Run:
        if self.u_elastic is None:
            self.u_elastic = np.full_like(u, np.nan)
        return Run(self.scene, self.model.network, self.model, self.grips, self.history,
                   self.breaks, self.broken_step, u, self.u_elastic, self.carrying, method,
                   reason, self.status, self.factorisations + self.cache.factorisations,
                   time.perf_counter() - t_start, self.notes, overshoot, self.elastic_end_forces,
                   getattr(self.cache, "updates", 0))
