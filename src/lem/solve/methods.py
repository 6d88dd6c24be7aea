"""The solver methods (``solver.method``, sec. 4): which energy, which equilibrium solver, which
load path. :data:`METHODS` is the one table of their names (the scene's choices, the stability
map and the figures read it). Each equilibrium solver is made from the scene's solver options
once, and is called with the model, its system (the factor the method keeps) and the
constraints."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import SceneError
from ..outcomes import Outcome
from .constraints import Constraints, Equilibrium
from .dynamic import solve_dynamic
from .equilibrium import solve_cg, solve_linear, solve_newton
from .factor import StiffnessCache
from .updates import LinearSystem


# Newton's iterations per equilibrium (each a factorisation; a few near a minimum)
NEWTON_MAX_ITER = 200


def hand_over(eq: Equilibrium, first: str, then: str, solve_then) -> Equilibrium:
    """``eq`` if it converged (or diverged); else ``solve_then`` from where ``first`` stopped,
    its message saying so (remarked: the driver notes it once), the iterations of both."""
    if eq.converged or eq.reason is Outcome.NON_FINITE:
        return eq
    new = solve_then(eq.u)
    message = (f"{then} took over after {first} stalled ({eq.message})" if new.converged
               else f"{eq.message}; {then} from there: {new.message}")
    return replace(new, iterations=eq.iterations + new.iterations, message=message,
                   remark=f"{then} took over after {first} stalled" if new.converged else "")


class LinearSolve:
    """The small-displacement solve on one factor kept current through breaks
    (lem.solve.updates): broken elements keep the residual stiffness, the free set is fixed.
    ``ordering``: geometric (lem.geometry.ordering) or metis (PARDISO's), as auto chose."""

    fixed_pattern = True

    def __init__(self, options, ordering: str = "metis"):
        self.max_iter = options.max_iter
        self.ordering = ordering

    def system(self, model, constraints: Constraints, analysis=None) -> LinearSystem:
        order = None
        if self.ordering == "geometric":
            from ..geometry.ordering import free_dof_order

            order = free_dof_order(model.network, model.dofs, constraints.free_index)
        return LinearSystem(model, constraints, analysis, order)

    def __call__(self, model, system, constraints, u, tol, force_scale) -> Equilibrium:
        return solve_linear(model, constraints, u, system, tol, force_scale, self.max_iter)


class NCGSolve:
    """Nonlinear CG on the exact energy, preconditioned by a refreshed factor of the
    small-displacement stiffness (or plain, as in the paper). Its factors follow the elements
    left, each analysed afresh: PARDISO orders them (``ordering`` is the linear solve's)."""

    fixed_pattern = False

    def __init__(self, options, ordering: str = "metis"):
        self.max_iter = options.max_iter
        self.precondition = options.preconditioner == "stiffness"

    def system(self, model, constraints: Constraints, analysis=None) -> StiffnessCache:
        return StiffnessCache(model, constraints)

    def __call__(self, model, system, constraints, u, tol, force_scale) -> Equilibrium:
        eq = solve_cg(model, constraints, u, system if self.precondition else None, tol,
                      force_scale, self.max_iter)
        # NCG stalled (near-mechanisms of a compressed or fragmented sample): Newton
        return hand_over(eq, "NCG", "Newton", lambda u1: solve_newton(
            model, constraints, u1, tol, force_scale, min(self.max_iter, NEWTON_MAX_ITER)))


class NewtonSolve:
    """Newton's method on the exact energy, its tangent shifted until positive definite
    (lem.solve.equilibrium.solve_newton), preconditioned NCG from where it stopped if it stalls.
    Its system preconditions that NCG and the escape from unstable equilibria."""

    fixed_pattern = False

    def __init__(self, options, ordering: str = "metis"):
        self.max_iter = min(options.max_iter, NEWTON_MAX_ITER)
        self.ncg_max_iter = options.max_iter

    def system(self, model, constraints: Constraints, analysis=None) -> StiffnessCache:
        return StiffnessCache(model, constraints)

    def __call__(self, model, system, constraints, u, tol, force_scale) -> Equilibrium:
        eq = solve_newton(model, constraints, u, tol, force_scale, self.max_iter)
        return hand_over(eq, "Newton", "NCG", lambda u1: solve_cg(
            model, constraints, u1, system, tol, force_scale, self.ncg_max_iter))


class FIRESolve:
    """Damped explicit dynamics to rest (FIRE) on the exact energy (no factor: ``ordering``
    unused)."""

    fixed_pattern = False

    def __init__(self, options, ordering: str = "metis"):
        self.max_iter = options.max_iter
        self.time_step = options.time_step
        self.damping = options.damping

    def system(self, model, constraints: Constraints, analysis=None) -> StiffnessCache:
        return StiffnessCache(model, constraints)

    def __call__(self, model, system, constraints, u, tol, force_scale) -> Equilibrium:
        return solve_dynamic(model, constraints, u, system, tol, force_scale, self.max_iter,
                             self.time_step, self.damping, model.network.spacing)


class LammpsSolve(LinearSolve):
    """The DEM references (bonded-particle, pair-wise cohesive): LAMMPS's damped dynamics to
    rest (lem.reference.lammps_bpm).
    Converged means LAMMPS's own residual met ``tol``; the gradient is our element's at
    LAMMPS's state (the grip reaction of the same bonds). Damped dynamics creeps below
    ``TOL_FLOOR`` (1e-7: 3e5 steps on 30 disks, 1e-8: 2e6; pair-wise bonds 1e-6): solver.tol
    is raised to it. ``solver.processes`` above 1 runs LAMMPS on MPI (mpirun)."""

    def __init__(self, options, ordering: str = "metis"):
        super().__init__(options, ordering)
        self.processes = options.processes

    def __call__(self, model, system, constraints, u, tol, force_scale) -> Equilibrium:
        from ..reference.lammps_bpm import run_bpm, tol_floor, unavailable

        reason = unavailable()
        if reason:
            raise SceneError(f"scene key 'model.type': dem and cohesive-dem need LAMMPS: "
                             f"{reason}")
        ref = run_bpm(model, constraints, tol=max(tol, tol_floor(model)),
                      processes=self.processes)
        grad = np.empty_like(ref.u)
        energy = model.energy_gradient(ref.u, grad)
        if ref.closed_contacts:
            reason = Outcome.CONTACT_CLOSED
            msg = (f"LAMMPS: {ref.closed_contacts} particle pairs without a bond came into "
                   "contact: their forces are LAMMPS's, not the bonds' (the reaction and the "
                   "contact forces would miss them)")
        elif ref.converged:
            reason = Outcome.CONVERGED
            msg = (f"LAMMPS: {ref.steps} steps, residual {ref.residual:.2g}, {ref.bad_rows} "
                   "bad bond/local rows")
        else:
            reason = Outcome.ITERATION_LIMIT
            msg = f"LAMMPS did not come to rest in {ref.steps} steps (residual {ref.residual:.2g})"
        return Equilibrium(ref.u, grad, energy, ref.steps, ref.residual, reason, msg,
                           remark="LAMMPS" if ref.converged else "")


@dataclass(frozen=True)
class Method:
    """A solver.method: the energy (small-displacement or geometrically exact), the
    equilibrium solver, the load path (``steps``: strain steps with relaxation cycles,
    drive/stepping.py; ``events``: one break per event at its exact load, drive/events.py),
    what it is in words, and whether a scene may ask for it (``solver.method``)."""

    small_displacement: bool
    solver: type
    load_path: str
    help: str
    chosen: bool = True  # a value of solver.method (else forced by a model.type)

    @property
    def proportional(self) -> bool:
        """It needs a response proportional to one load (events: the next break's load
        factor on the unit-load solution)."""
        return self.load_path == "events"


METHODS = {
    "linear": Method(True, LinearSolve, "steps", "small-displacement sparse solve"),
    "event": Method(True, LinearSolve, "events", "exact event-driven failure of linear "
                    "springs (one break per event at its exact strain; loading.steps unused, "
                    "failure.max_cycles caps the events)"),
    "cg": Method(False, NCGSolve, "steps", "geometrically exact energy minimisation by "
                 "nonlinear conjugate gradient (sec. 4.1)"),
    "newton": Method(False, NewtonSolve, "steps", "Newton's method on the exact energy, its "
                     "tangent shifted until positive definite (converges where NCG stalls: "
                     "compression, fragments; cg falls back to it)"),
    "dynamic": Method(False, FIRESolve, "steps", "damped explicit dynamics to rest (FIRE) on "
                      "the exact energy"),
    # model.type dem, cohesive-dem (scene.MODEL_TYPES)
    "lammps": Method(True, LammpsSolve, "steps", "LAMMPS's damped dynamics (the DEM "
                     "references)", chosen=False),
}
CHOSEN = tuple(name for name, m in METHODS.items() if m.chosen)  # solver.method's values
