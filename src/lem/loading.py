"""Uniaxial loading by imposed displacement and brittle failure (paper sec. 4.3).

The loaded grip (top row for ``axis: y``, the last node of every row for ``axis: x``) moves by
``strain * L`` (L from eq. 2 along the load); the opposite grip is held along the load.
Frictionless grips leave the grip nodes free across the load, with one node pinned against rigid
translation; clamped grips fix them. After each step's equilibrium, elements whose radial force
exceeds their threshold break, by one of the paper's two rules, with relaxation cycles at the same
imposed strain until no intact element exceeds its threshold.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from .lattice import (SHORT_ELEMENT, Lattice, MeshQuality, build_lattice, mesh_quality,
                      row_and_column, stream)
from .model import SpringModel, draw_thresholds
from .scene import Scene
from .solvers import (Constraints, StiffnessCache, lowest_mode, negative_curvature, solve_cg,
                      solve_dynamic, solve_linear)


@dataclass(frozen=True)
class Grips:
    """Node sets of the two grips and the imposed-displacement pattern per unit strain."""

    fixed_grip: np.ndarray  # nodes held along the load
    loaded_grip: np.ndarray  # nodes displaced along the load
    load_axis: int  # 0 = x, 1 = y
    length: float  # L along the load (eq. 2): strain = displacement / length
    width: float  # L across the load (eq. 2): stress = force / width
    constraints: Constraints


def make_grips(lattice: Lattice, axis: str, grips: str) -> Grips:
    row, col = row_and_column(lattice.nx, lattice.ny)
    lx, ly = lattice.size
    if axis == "y":
        low = np.flatnonzero(row == 0)
        high = np.flatnonzero(row == lattice.ny - 1)
        load_axis, length, width = 1, ly, lx
    else:
        rowlen = np.where(row % 2 == 1, lattice.nx - 1, lattice.nx)
        low = np.flatnonzero(col == 0)
        high = np.flatnonzero(col == rowlen - 1)
        load_axis, length, width = 0, lx, ly
    cross = 1 - load_axis
    n_dofs = 2 * lattice.n_nodes
    fixed = np.zeros(n_dofs, dtype=bool)
    template = np.zeros(n_dofs)
    fixed[2 * low + load_axis] = True
    fixed[2 * high + load_axis] = True
    template[2 * high + load_axis] = length
    if grips == "clamped":
        fixed[2 * low + cross] = True
        fixed[2 * high + cross] = True
    else:
        fixed[2 * low[low.size // 2] + cross] = True  # pin against rigid translation
    return Grips(low, high, load_axis, length, width, Constraints(fixed, template))


@dataclass
class History:
    """What one load path recorded, step by step (step 0 is the unloaded state)."""

    strain: list = field(default_factory=lambda: [0.0])
    stress: list = field(default_factory=lambda: [0.0])
    elastic_stress: list = field(default_factory=lambda: [0.0])  # before the step's breaks
    n_broken: list = field(default_factory=lambda: [0])
    iterations: list = field(default_factory=lambda: [0])
    cycles: list = field(default_factory=lambda: [0])
    residual: list = field(default_factory=lambda: [0.0])
    converged: list = field(default_factory=lambda: [True])
    wall_time: list = field(default_factory=lambda: [0.0])


@dataclass
class Run:
    """A finished simulation: the sample, its history and final state."""

    scene: Scene
    lattice: Lattice
    model: SpringModel
    grips: Grips
    history: History
    broken_step: np.ndarray  # (3, N) int, -1 where intact
    u_final: np.ndarray
    u_elastic: np.ndarray  # equilibrium of the first step, before any break there
    elastic_carrying: np.ndarray  # (N,) bool: nodes carrying load in u_elastic (measure.py)
    mesh: MeshQuality
    method: str
    method_reason: str
    status: str
    factorisations: int
    wall_time: float
    notes: list = field(default_factory=list)  # warnings a user must read (result attrs)
    step_overshoot: float = 0.0  # largest f / f_c - 1 at a step's first failure check


# The small-displacement model's error in sigma_Y grows with the strain at the peak, on average
# GEOMETRIC_ERROR * eps_peak (always an underestimate), and the peak strain is on average
# PEAK_STRAIN * f_c / (k a): the means over 8 samples (16^2, alpha = 0.3, seeds 11-18; event
# against the exact model at strain steps of 1e-5), 1.10 +- 0.10 and 0.879 +- 0.005 (SE). Single
# samples scatter (0.83 to 1.74 there). tests/test_auto.py re-measures both and fails when they
# move (docs/solvers.md).
GEOMETRIC_ERROR = 1.1
PEAK_STRAIN = 0.88


def expected_linear_error(scene: Scene) -> float:
    """Relative error in sigma_Y the small-displacement model is expected to make."""
    peak = PEAK_STRAIN * scene.element.threshold / (scene.element.stiffness
                                                    * scene.lattice.spacing)
    return GEOMETRIC_ERROR * min(scene.loading.max_strain, peak)


def choose_method(scene: Scene) -> tuple[str, str]:
    """The solver for ``method: auto`` and why: the cheapest whose expected error is within
    ``solver.accuracy`` (the speed_accuracy chart: the linear-model methods are one to two
    orders faster than the exact ones, at the error of the small-displacement model)."""
    if scene.solver.method != "auto":
        return scene.solver.method, "requested in the scene"
    if scene.loading.mode == "compression":
        return "cg", ("auto: compression; only the geometrically exact model (eq. 15) can "
                      "buckle, so cg")
    err = expected_linear_error(scene)
    if err > scene.solver.accuracy:
        return "cg", (f"auto: the small-displacement model's expected sigma_Y error "
                      f"{err:.2g} (peak strain of f_c / (k a)) exceeds solver.accuracy "
                      f"{scene.solver.accuracy:g}: geometrically exact cg")
    within = (f"the small-displacement model's expected sigma_Y error {err:.2g} is within "
              f"solver.accuracy {scene.solver.accuracy:g}")
    if scene.failure.rule == "most-critical":
        return "event", (f"auto: {within}; most-critical rule with linear springs: "
                         "event-driven, exact break strains and no strain-step error")
    return "linear", (f"auto: {within}; all-above rule: small-displacement solve at each "
                      "strain step")


def build_model(scene: Scene, linear: bool) -> tuple[Lattice, SpringModel]:
    lat_s = scene.lattice
    lattice = build_lattice(lat_s.nx, lat_s.ny, lat_s.spacing, lat_s.alpha, lat_s.beta,
                            lat_s.notch, lat_s.seed)
    shape = lattice.present.shape
    stiffness = np.full(shape, scene.element.stiffness)
    if scene.element.stiffness_scaling == "inverse_length":
        present = lattice.present
        stiffness[present] *= lat_s.spacing / lattice.slot_lengths()[present]
    el = scene.element
    threshold = draw_thresholds(shape, el.threshold, el.threshold_spread, el.weibull_modulus,
                                stream(lat_s.seed, "threshold"))
    model = SpringModel(lattice, stiffness, threshold, linear=linear)
    return lattice, model


def load_sign(scene: Scene) -> float:
    """+1 in tension, -1 in compression: the sign of the imposed strain."""
    return 1.0 if scene.loading.mode == "tension" else -1.0


def unit_force_scale(scene: Scene, model: SpringModel) -> float:
    """Typical element force at unit strain, ``k a``: the residual's yardstick (solvers.py)."""
    intact = model.intact()
    k_mean = float(model.stiffness[intact].mean()) if intact.any() else 1.0
    return k_mean * scene.lattice.spacing


def reaction(grad: np.ndarray, grips: Grips) -> float:
    """Force the loaded grip applies along the load: sum of the energy gradient on its nodes."""
    return float(grad[grips.loaded_grip, grips.load_axis].sum())


def critical_slots(model: SpringModel, u: np.ndarray, rule: str) -> tuple[np.ndarray, float]:
    """Slots to break now (all with ``f > f_c``, or only the one with the largest ``f / f_c``)
    and that largest ``f / f_c`` over the intact elements."""
    ratio = model.forces(u) / model.threshold
    ratio[~model.intact()] = -np.inf
    flat = ratio.reshape(-1)
    best = int(np.argmax(flat))
    if rule == "most-critical":
        slots = np.array([best]) if flat[best] > 1.0 else np.empty(0, dtype=np.int64)
    else:
        slots = np.flatnonzero(flat > 1.0)
    return slots, float(flat[best])


def stabilise(model: SpringModel, grips: Grips, u: np.ndarray, scale: float) -> Constraints:
    """Constraints that leave no zero-energy mode the load cannot reach (sec. 4.3 aftermath).

    Cracks and removed elements leave (1) nodes held by at most one element, whose element then
    carries no force at equilibrium: they are pruned, repeatedly, their element made dormant and
    the node held where it is; (2) fragments with rigid-body modes the grips do not block (a piece
    cut loose, or the upper half of a cut sample with frictionless grips): one or two of their
    nodes are held where they are. Neither changes the equilibrium or any element force; both make
    the stiffness definite so that the solvers converge. Returns the constraints at ``scale``.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    base = grips.constraints
    lat = model.lattice
    n = lat.n_nodes
    fixed = base.fixed.copy()
    template = base.template.copy()
    slots = np.flatnonzero(model.intact().reshape(-1))
    node_i, node_j = lat.element_nodes(slots)
    held = fixed.reshape(-1, 2).any(axis=1)
    alive = np.ones(slots.size, dtype=bool)
    while True:
        degree = np.bincount(node_i[alive], minlength=n) + np.bincount(node_j[alive], minlength=n)
        loose = (degree <= 1) & ~held
        drop = alive & (loose[node_i] | loose[node_j])
        if not drop.any():
            break
        alive &= ~drop
    free_node = degree == 0
    free_node &= ~(fixed.reshape(-1, 2).all(axis=1))
    dormant = np.zeros(model.stiffness.size, dtype=bool)
    dormant[slots[~alive]] = True
    if dormant.any() or model.active.reshape(-1)[slots].min(initial=1.0) == 0.0:
        model.set_dormant(dormant.reshape(model.stiffness.shape))
    # nodes with no active element: held in place
    for c in range(2):
        dofs = 2 * np.flatnonzero(free_node) + c
        newly = dofs[~fixed[dofs]]
        fixed[newly] = True
        template[newly] = (u.reshape(-1)[newly] / scale if scale else 0.0)
    # rigid modes of every connected piece must be blocked by its fixed dofs
    graph = coo_matrix((np.ones(alive.sum()), (node_i[alive], node_j[alive])), shape=(n, n))
    n_comp, label = connected_components(graph, directed=False)
    fixed_nodes = fixed.reshape(-1, 2)
    pos = lat.positions
    for comp in range(n_comp):
        members = np.flatnonzero(label == comp)
        if members.size == 1 and free_node[members[0]]:
            continue
        rows = _rigid_rows(members, fixed_nodes, pos)
        if rows.shape[0] >= 3 and np.linalg.matrix_rank(rows) == 3:
            continue
        a = members[0]
        b = members[np.argmax(np.hypot(*(pos[members] - pos[a]).T))]
        for node, c in ((a, 0), (a, 1), (b, 0), (b, 1)):
            if fixed_nodes[node, c]:
                continue
            trial = fixed_nodes.copy()
            trial[node, c] = True
            if np.linalg.matrix_rank(_rigid_rows(members, trial, pos)) > (
                    np.linalg.matrix_rank(rows) if rows.size else 0):
                fixed_nodes[node, c] = True
                template[2 * node + c] = u[node, c] / scale if scale else 0.0
                rows = _rigid_rows(members, fixed_nodes, pos)
            if rows.size and np.linalg.matrix_rank(rows) == 3:
                break
    return Constraints(fixed_nodes.reshape(-1), template, scale)


def _rigid_rows(members, fixed_nodes, pos):
    """Rigid modes (x, y translation, rotation) seen by the fixed dofs of a piece."""
    fx = members[fixed_nodes[members, 0]]
    fy = members[fixed_nodes[members, 1]]
    rx = np.column_stack([np.ones(fx.size), np.zeros(fx.size), -pos[fx, 1]])
    ry = np.column_stack([np.zeros(fy.size), np.ones(fy.size), pos[fy, 0]])
    return np.vstack([rx, ry])


# Relative errors above 1 % that a run can measure on itself become notes: the strain-step
# overshoot (f / f_c - 1 <= the step's strain increment over the break strain, linear springs)
# and the curvature of the exact model's stress-strain line at the first step.
NOTE_THRESHOLD = 0.01
ROUNDOFF_FLOOR = 64 * np.finfo(float).eps
INSTABILITY_TOL = 1e-9  # eigenvalues below -1e-9 mean(diag) count as negative curvature
ESCAPES = 4  # perturb-and-reminimise attempts before an unstable equilibrium is reported


def escape_instability(model, constraints, eq, cache, force_scale, equilibrium, spacing):
    """Leave an unstable equilibrium (a saddle of eq. 15: the symmetric state of a column past
    its buckling load, which a minimiser started on the symmetry never leaves).

    The tangent stiffness's inertia tells whether ``eq`` is a minimum. If not, the state moves
    along the lowest mode, by up to a/10 per node, in the direction of lower energy, and is
    re-minimised; repeated up to ESCAPES times. Returns (equilibrium, escapes); an equilibrium
    still unstable comes back unconverged with the reason."""
    free = ~constraints.fixed
    free_index = constraints.free_index
    for escapes in range(ESCAPES + 1):
        tangent = model.tangent_matrix(eq.u, free_index)
        negative = negative_curvature(tangent, INSTABILITY_TOL)
        if negative == 0:
            return eq, escapes
        if escapes == ESCAPES:
            break
        mode = np.zeros(model.n_dofs)
        mode[free] = lowest_mode(tangent, cache.preconditioner())
        mode = mode.reshape(-1, 2) * (0.1 * spacing / np.abs(mode).max())
        grad = np.empty_like(eq.u)
        trials = [eq.u + sign * mode for sign in (1.0, -1.0)]
        energies = [model.energy_gradient(t, grad) for t in trials]
        start = trials[int(np.argmin(energies))]
        its = eq.iterations
        eq = equilibrium(constraints, start, cache, force_scale)
        eq = replace(eq, iterations=its + eq.iterations)
        if not eq.converged:
            return eq, escapes + 1
    return replace(eq, converged=False,
                   message=f"unstable equilibrium: the tangent stiffness has {negative} negative "
                           f"eigenvalue(s) after {ESCAPES} escapes along the lowest mode"), ESCAPES


def mesh_notes(mesh: MeshQuality, alpha: float) -> list[str]:
    """A folded mesh is the user's choice of alpha, but never a silent one."""
    if not mesh.inverted and not mesh.short:
        return []
    return [f"folded mesh: alpha = {alpha:g} inverted {mesh.inverted} of {mesh.triangles} "
            f"triangles ({mesh.inverted / mesh.triangles:.2%}) and left {mesh.short} elements "
            f"shorter than {SHORT_ELEMENT:g} a (shortest {mesh.shortest:.3g} a): the elements "
            "of an inverted triangle cross one another (the mesh overlaps itself); lower alpha "
            "unless this is the material meant"]


def simulate(scene: Scene, progress=None) -> Run:
    """Run the load path of a scene: strain steps, equilibria, failure rule (sec. 4.3)."""
    start = time.perf_counter()
    method, reason = choose_method(scene)
    lattice, model = build_model(scene, linear=(method in ("linear", "event")))
    grips = make_grips(lattice, scene.loading.axis, scene.loading.grips)
    constraints = stabilise(model, grips, np.zeros_like(lattice.positions), 0.0)
    mesh = mesh_quality(lattice)
    notes = mesh_notes(mesh, scene.lattice.alpha)
    if model.linear and scene.loading.mode == "compression":
        notes.append("the small-displacement model cannot buckle: under compression its "
                     "stresses hold only below the buckling strain of the sample; "
                     "solver.method: cg follows the buckled branch (docs/solvers.md)")
    if method == "event":
        from .events import run_events

        hist = History()
        broken_step = np.full(model.stiffness.shape, -1, dtype=np.int64)
        u, u_elastic, carrying, status, nfact = run_events(
            scene, lattice, model, grips, constraints, hist, broken_step, progress)
        return Run(scene, lattice, model, grips, hist, broken_step, u, u_elastic, carrying,
                   mesh, method, reason, status, nfact, time.perf_counter() - start, notes)
    cache = StiffnessCache(model, constraints)
    factorisations = 0
    precondition = method == "linear" or scene.solver.preconditioner == "stiffness"
    sign = load_sign(scene)
    unit_scale = unit_force_scale(scene, model)
    hist = History()
    broken_step = np.full(model.stiffness.shape, -1, dtype=np.int64)
    u = np.zeros_like(lattice.positions)
    u_elastic = None
    status = "completed"
    peak = 0.0
    steps = scene.loading.steps
    buckled = False
    overshoot = 0.0
    floor_noted = False
    # buckling exists only in the exact model, and under compression (docs/solvers.md)
    check_stability = not model.linear and scene.loading.mode == "compression"

    def equilibrium(constraints, u, cache, force_scale):
        # the exact energy's forces carry a round-off of ~eps k a per element, a residual
        # floor of ~ROUNDOFF_FLOOR / |strain| that no iteration goes below (derivations.md)
        nonlocal floor_noted
        tol = scene.solver.tol
        if not model.linear:
            floor = ROUNDOFF_FLOOR * unit_scale / force_scale
            if floor > tol:
                tol = floor
                if not floor_noted:
                    floor_noted = True
                    notes.append(f"solver.tol {scene.solver.tol:g} is below the round-off "
                                 f"floor of the exact energy at strain {constraints.scale:.3g} "
                                 f"({floor:.2g} = 64 eps / |strain|): such equilibria "
                                 "converged to the floor")
        if method == "linear":
            return solve_linear(model, constraints, u, cache, tol, force_scale,
                                scene.solver.max_iter)
        if method == "dynamic":
            return solve_dynamic(model, constraints, u, cache, tol, force_scale,
                                 scene.solver.max_iter, scene.solver.time_step,
                                 scene.solver.damping, scene.lattice.spacing)
        return solve_cg(model, constraints, u, cache if precondition else None, tol,
                        force_scale, scene.solver.max_iter)

    for step in range(1, steps + 1):
        t_step = time.perf_counter()
        strain = sign * scene.loading.max_strain * step / steps
        prev = hist.strain[-1]
        if prev != 0.0:
            u = u * (strain / prev)  # the linear response to the same stiffness scales with load
        constraints = Constraints(constraints.fixed, constraints.template, strain)
        force_scale = unit_scale * abs(strain)
        its = 0
        cycles = 0
        ok = True
        elastic = None
        while True:
            eq = equilibrium(constraints, u, cache, force_scale)
            if eq.converged and check_stability:
                eq, escapes = escape_instability(model, constraints, eq, cache, force_scale,
                                                 equilibrium, scene.lattice.spacing)
                if escapes and not buckled:
                    buckled = True
                    notes.append(f"buckling: the equilibrium at strain {strain:.6g} (step "
                                 f"{step}) was unstable (negative tangent stiffness); it left "
                                 "along its lowest mode to the buckled branch")
            its += eq.iterations
            u = eq.u
            if not eq.converged:
                ok = False
                status = f"not converged at step {step}, cycle {cycles}: {eq.message}"
                break
            if elastic is None:
                elastic = reaction(eq.grad, grips) / grips.width
                if u_elastic is None:
                    u_elastic = u.copy()
                    carrying = model.carrying_nodes(u)
            slots, largest = critical_slots(model, u, scene.failure.rule)
            if slots.size == 0:
                break
            if cycles == 0:  # how far past the threshold the step went before it looked
                overshoot = max(overshoot, largest - 1.0)
            if cycles >= scene.failure.max_cycles:
                ok = False
                status = (f"not converged at step {step}: still elements over threshold "
                          f"after {cycles} relaxation cycles (failure.max_cycles)")
                break
            broken_step.reshape(-1)[slots] = step
            model.break_slots(slots)
            new = stabilise(model, grips, u, strain)
            if not np.array_equal(new.fixed, constraints.fixed):
                factorisations += cache.factorisations
                cache = StiffnessCache(model, new)
            constraints = new
            cycles += 1
        stress = reaction(eq.grad, grips) / grips.width
        hist.strain.append(strain)
        hist.stress.append(stress)
        hist.elastic_stress.append(np.nan if elastic is None else elastic)
        hist.n_broken.append(int((broken_step >= 0).sum()))
        hist.iterations.append(its)
        hist.cycles.append(cycles)
        hist.residual.append(eq.residual)
        hist.converged.append(ok)
        hist.wall_time.append(time.perf_counter() - t_step)
        if progress is not None:
            progress(step, steps)
        if not ok:
            break
        peak = max(peak, abs(stress))
        ratio = scene.failure.stop_stress_ratio
        if ratio > 0 and peak > 0 and hist.n_broken[-1] > 0 and abs(stress) <= ratio * peak:
            status = f"sample failed: stress fell below {ratio:g} of its peak at step {step}"
            break
    if u_elastic is None:
        u_elastic = np.full_like(u, np.nan)
        carrying = np.zeros(lattice.n_nodes, dtype=bool)
    secant = hist.elastic_stress[1:3]
    if not model.linear and len(secant) == 2 and hist.n_broken[1] == 0 and secant[0]:
        # E is the secant at the first step; the second step's secant shows how far the
        # exact model has already curved away from the initial slope (measure.py)
        s1, s2 = secant[0] / hist.strain[1], secant[1] / hist.strain[2]
        if abs(s2 / s1 - 1) > NOTE_THRESHOLD:
            notes.append(f"E is the secant at strain {hist.strain[1]:.3g}, where the exact model "
                         f"is already nonlinear: the next step's secant differs by "
                         f"{s2 / s1 - 1:+.2%}; a smaller first step (more loading.steps) "
                         "brings E closer to the initial slope")
    if overshoot > NOTE_THRESHOLD:
        enough = int(np.ceil(steps * overshoot / NOTE_THRESHOLD))
        notes.append(
            f"strain steps too large: elements were found at up to {1 + overshoot:.4g} times "
            f"their threshold, so failure strains and sigma_Y carry errors up to about "
            f"{overshoot:.2%}; use loading.steps >= {enough} or solver.method: event (exact, "
            "most-critical rule)")
    return Run(scene, lattice, model, grips, hist, broken_step, u, u_elastic, carrying, mesh,
               method, reason, status, factorisations + cache.factorisations,
               time.perf_counter() - start, notes, overshoot)
