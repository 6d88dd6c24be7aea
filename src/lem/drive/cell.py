"""A periodic cell's run (``lattice.periodic``): its elastic response, then its fracture.

Wrapped along x and y, the cell takes three unit mean strains (xx, yy and the engineering
shear gamma_xy) and answers each with the mean stress ``sigma_ab = 1/A sum_n g_na X_nb`` (the
derivative of its energy by the mean strain, ``g`` the forces at the nodes and images, ``A =
L_x L_y``): the columns of its stiffness tensor (lem.post.cell). Wrapped along x only, it
is the loading's uniaxial test between the grips on the y sides with no free side: the rows'
stretch across the load is free under frictionless grips (the mean lateral stress is then
zero) and held by clamped ones. One sparse factor serves every load case (lem.solve.periodic).
Then the cell breaks event by event under uniaxial stress along the load (the small-
displacement model; one factor per event), as ``solver.method: event`` breaks a sample.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..geometry.network import Network
from ..scene import Scene
from ..solve.periodic import cell_system, tie_matrix
from ..loading import end_grips
from ..outcomes import Note, Outcome
from .sample import build_model, build_network

# the unit mean strains of a cell wrapped both ways, Voigt order; gamma_xy = 2 eps_xy
UNIT_STRAINS = {"xx": ((1.0, 0.0), (0.0, 0.0)), "yy": ((0.0, 0.0), (0.0, 1.0)),
                "xy": ((0.0, 0.5), (0.5, 0.0))}


@dataclass(frozen=True)
class Fracture:
    """A cell's sequentially linear fracture under uniaxial stress along the load (event by
    event, as ``solver.method: event``): two rows per break at its strain, the stress just
    before and just after it."""

    strain: np.ndarray  # (rows,) signed mean strain along the load
    stress: np.ndarray  # (rows,) mean stress along the load
    n_broken: np.ndarray  # (rows,)
    breaks: np.ndarray  # (B,) the element of each event in order (a softening tooth or a break)
    status: str
    reason: Outcome


@dataclass(frozen=True)
class CellRecord:
    """A periodic cell's elastic response and fracture: plain data."""

    scene: Scene
    network: Network
    family: str
    dofs: int
    cases: tuple  # load case names: UNIT_STRAINS' keys, or ("y",) for the cell between grips
    u: np.ndarray  # (cases, N, dofs) displacement per unit load
    forces: np.ndarray  # (cases, N, dofs) the elements' forces on every node (K u)
    stress: np.ndarray  # (cases, 3): mean sigma_xx, sigma_yy, sigma_xy per unit load
    stretch: np.ndarray  # (cases,) the rows' stretch over one period (x only; 0 otherwise)
    fracture: Fracture
    wall_time: float
    notes: tuple  # lem.outcomes.Note


def mean_stress(forces: np.ndarray, positions: np.ndarray, area: float) -> np.ndarray:
    """``(sigma_xx, sigma_yy, sigma_xy)``: ``1/A sum_n g_na X_nb``, its shear symmetrised."""
    virial = forces[:, :2].T @ positions / area
    return np.array([virial[0, 0], virial[1, 1], 0.5 * (virial[0, 1] + virial[1, 0])])


class Cell:
    """A cell's tied system on the model's current state, and how to read its response."""

    def __init__(self, scene: Scene, model, network: Network):
        self.scene, self.model, self.network = scene, model, network
        images = network.images
        period = np.where(np.array(images.period) > 0, images.period, 1.0)
        self.periods = images.shift / period
        self.d = model.dofs
        self._ties: dict = {}
        if scene.lattice.periodic == "xy":
            self.held = np.zeros((network.n_nodes, self.d), dtype=bool)
            self.held[0, :2] = True  # the rigid translation; the mean strain holds the rest
            # the section's area: a family with a thickness (facets) has stresses per area,
            # as its uniaxial tests do (lem.loading.base); 1 otherwise
            self.area = images.period[0] * images.period[1] * model.thickness
        else:
            self.grips = end_grips(model, "y", scene.loading.grips)
            self.held = self.grips.constraints.fixed
            self.area = None

    def system(self, stretch: int | None):
        """The tied system on the model's current state (the ties made once per stretch:
        events change the stiffness, not the cell)."""
        if stretch not in self._ties:
            self._ties[stretch] = tie_matrix(self.network.images.master, self.periods, self.d,
                                             self.held, stretch)
        return cell_system(self.model.full_stiffness(), *self._ties[stretch])

    def response(self, forces: np.ndarray) -> np.ndarray:
        """Mean (sigma_xx, sigma_yy, sigma_xy) wrapped both ways; between the grips the
        loaded grip's reaction (its masters and their images) over the period, as sigma_yy."""
        if self.area is not None:
            return mean_stress(forces, self.network.positions, self.area)
        on_grip = np.isin(self.network.images.master, self.grips.loaded_grip)
        return np.array([np.nan, forces[on_grip, 1].sum()
                         / (self.network.images.period[0] * self.model.thickness), np.nan])

    def uniaxial(self) -> tuple[np.ndarray, int | None, int]:
        """The template of a unit strain along the load under uniaxial stress, the free
        stretch's axis and the load axis: wrapped both ways, the images along the load move by
        their shift along it and the stretch across it is free (mean shear strain held);
        between the grips, the grips' template (an image of a held master moves with it) and
        the rows' stretch free under frictionless grips."""
        n, d = self.network.n_nodes, self.d
        if self.area is not None:
            axis = 1 if self.scene.loading.axis == "y" else 0
            t = np.zeros((n, d))
            t[:, axis] = self.network.images.shift[:, axis]
            return t.reshape(-1), 1 - axis, axis
        t = self.grips.constraints.template.reshape(-1, d)[self.network.images.master]
        return t.reshape(-1), (0 if self.scene.loading.grips == "frictionless" else None), 1


def fracture_cell(cell: Cell, sign: float) -> Fracture:
    """Break the cell event by event under uniaxial stress (lem.drive.events' rules: the
    most critical element at its load factor, never below the strain reached; stop at
    loading.max_strain, failure.max_cycles or failure.stop_stress_ratio of the peak)."""
    scene, model = cell.scene, cell.model
    template, stretch, axis = cell.uniaxial()
    strain, stress, broken, breaks = [0.0], [0.0], [0], []
    before = np.count_nonzero(~model.intact)
    n_broken = lambda: int(np.count_nonzero(~model.intact) - before)  # noqa: E731
    eps, peak, status = 0.0, 0.0, ""
    while True:
        u, f, _ = cell.system(stretch).solve(sign * template)
        s1 = cell.response(f.reshape(-1, cell.d))[axis]
        if breaks:  # the row just after the last break
            strain.append(sign * eps)
            stress.append(s1 * eps)
            broken.append(n_broken())
            ratio = scene.failure.stop_stress_ratio
            if ratio > 0 and abs(s1 * eps) <= ratio * peak:
                status = (f"sample failed: stress fell below {ratio:g} of its peak at event "
                          f"{len(breaks)}")
                reason = Outcome.SAMPLE_FAILED
                break
        factors = model.load_factors(u.reshape(-1, cell.d))
        factors[~model.intact] = np.inf
        best = int(np.argmin(factors)) if factors.size else 0
        next_event = float(factors[best]) if factors.size else np.inf
        if not np.isfinite(next_event):
            status = f"no element is loaded towards its threshold after {len(breaks)} events"
            reason = Outcome.NOTHING_LOADED
            break
        if max(eps, next_event) > scene.loading.max_strain:
            strain.append(sign * scene.loading.max_strain)
            stress.append(s1 * scene.loading.max_strain)
            broken.append(n_broken())
            status = f"reached max_strain after {len(breaks)} events"
            reason = Outcome.REACHED_END
            break
        if len(breaks) >= scene.failure.max_cycles:
            status = f"stopped after {len(breaks)} events (failure.max_cycles)"
            reason = Outcome.MAX_EVENTS
            break
        eps = max(eps, next_event)
        strain.append(sign * eps)
        stress.append(s1 * eps)
        broken.append(n_broken())
        peak = max(peak, abs(s1 * eps))
        # one event: a softening element's next tooth, or its break (ElementModel.fail)
        model.onset(np.array([best]), u.reshape(-1, cell.d))
        model.fail(np.array([best]))
        breaks.append(best)
    return Fracture(np.array(strain), np.array(stress), np.array(broken, dtype=np.int64),
                    np.array(breaks, dtype=np.int64), status, reason)


def simulate_cell(scene: Scene) -> CellRecord:
    """The cell's displacements, forces and mean stresses per unit load, then its fracture."""
    start = time.perf_counter()
    network = build_network(scene)
    model = build_model(scene, network, linear=True)
    cell = Cell(scene, model, network)
    d, pos = model.dofs, network.positions
    if scene.lattice.periodic == "xy":
        system = cell.system(None)
        templates = {}
        for name, strain in UNIT_STRAINS.items():
            t = np.zeros((network.n_nodes, d))
            t[:, :2] = pos @ np.asarray(strain).T
            templates[name] = t.reshape(-1)
    else:
        template, stretch, _ = cell.uniaxial()
        system = cell.system(stretch)
        templates = {"y": template}
    us, fs, stresses, stretches = [], [], [], []
    for template in templates.values():
        u, f, stretch = system.solve(template)
        u, f = u.reshape(-1, d), f.reshape(-1, d)
        stresses.append(cell.response(f))
        us.append(u)
        fs.append(f)
        stretches.append(stretch)
    fracture = fracture_cell(cell, scene.mode.sign)
    return CellRecord(scene, network, scene.element.type, d, tuple(templates), np.array(us),
                      np.array(fs), np.array(stresses), np.array(stretches), fracture,
                      time.perf_counter() - start,
                      tuple(Note("sample", text) for text in network.notes))
