"""Grips and the constraints that keep every equilibrium well posed (sec. 4.3).

The loaded grip (the network's high side along the load) moves by ``strain * L`` (L from eq. 2
along the load); the opposite grip is held along the load. For springs and beams, frictionless
grips leave the grip nodes free across the load, with one node pinned against rigid
translation, and clamped grips fix them; beam rotations are free on frictionless grips and
fixed on clamped ones. For fuses the "displacement along the load" is the potential: the grips
impose a potential drop of ``field * L``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..elements.base import ElementModel
from ..geometry.lattice import node_span
from ..geometry.network import connected_components
from ..scene import SceneError
from ..solve.constraints import Constraints


@dataclass(frozen=True)
class Grips:
    """Node sets of the two grips and the imposed-displacement pattern per unit strain."""

    fixed_grip: np.ndarray  # nodes held along the load
    loaded_grip: np.ndarray  # nodes displaced along the load
    load_axis: int  # geometric axis of the load: 0 = x, 1 = y
    load_column: int  # dof column driven by the grip (the potential's 0 for fuses; shear: across)
    length: float  # L along the load (eq. 2): strain = displacement / length
    width: float  # L across the load (eq. 2): stress = force / width
    constraints: Constraints


def bending_grips(model: ElementModel, axis: str, span: float, contact: float) -> Grips:
    """Three-point bending along ``axis``: two supports on the low side ``span`` (a fraction
    of the node span across the load) apart about the middle, each the side's node nearest its
    place, both held along the load and the first across it too (a pin and a roller); the load
    on the high side's nodes within ``contact / 2`` spacings of the middle, moved by
    ``strain * S`` towards the supports. Strain is the deflection over the span S; the response
    the load per unit thickness."""
    net = model.network
    low, high = net.sides[axis]
    load_axis = 1 if axis == "y" else 0
    cross = 1 - load_axis
    pos = net.positions
    extent = node_span(net.size, net.spacing, cross)  # nominal: the lattice starts at 0
    middle, length = 0.5 * extent, span * extent
    supports = np.array([low[np.argmin(np.abs(pos[low, cross] - (middle + side * length / 2)))]
                         for side in (-1.0, 1.0)])
    loaded = high[np.abs(pos[high, cross] - middle) <= 0.5 * contact * net.spacing]
    if not loaded.size:  # a contact narrower than the spacing: the node nearest the middle
        loaded = high[[np.argmin(np.abs(pos[high, cross] - middle))]]
    d = model.dofs
    fixed = np.zeros((net.n_nodes, d), dtype=bool)
    template = np.zeros((net.n_nodes, d))
    fixed[supports, load_axis] = fixed[loaded, load_axis] = True
    fixed[supports[0], cross] = True
    template[loaded, load_axis] = length
    return Grips(supports, loaded, load_axis, load_axis, length, 1.0,
                 Constraints(fixed.reshape(-1), template.reshape(-1)))


def make_grips(model: ElementModel, axis: str, grips: str, mode: str = "tension") -> Grips:
    """The grips of a load along ``axis``. In simple shear (``mode``) both grips are clamped
    and the loaded one moves across the load by ``strain * L``: the shear strain gamma, its
    reaction across the load over the width the shear stress."""
    net = model.network
    low, high = net.sides[axis]
    lx, ly = net.size
    load_axis, length, width = (1, ly, lx) if axis == "y" else (0, lx, ly)
    d = model.dofs
    column = load_axis if d >= 2 else 0
    fixed = np.zeros((net.n_nodes, d), dtype=bool)
    template = np.zeros((net.n_nodes, d))
    fixed[low, column] = fixed[high, column] = True
    if mode == "brazilian":
        width = 1.0  # the response is the platen force per unit thickness, P
        if grips == "frictionless" and min(low.size, high.size) < 2:
            # one node per platen, free to slide: the disk turns about the contacts (a rigid
            # rotation accommodates the platens' approach; both models carry no load)
            raise SceneError(
                f"scene key 'loading.contact': the frictionless platens hold {low.size} and "
                f"{high.size} rim nodes; allowed: a contact holding 2 or more on each (wider "
                "loading.contact), or loading.grips: clamped (a point load that cannot turn "
                "the disk)")
    if mode == "shear":
        column = 1 - load_axis  # the grip moves, and its reaction is read, across the load
        fixed[low, :] = fixed[high, :] = True
        template[high, column] = length
        return Grips(low, high, load_axis, column, length, width,
                     Constraints(fixed.reshape(-1), template.reshape(-1)))
    template[high, column] = length
    if d >= 2:
        cross = 1 - load_axis
        if grips == "clamped":
            fixed[low, cross] = fixed[high, cross] = True
            fixed[low, 2:] = fixed[high, 2:] = True  # beam rotations
        else:
            fixed[low[low.size // 2], cross] = True  # pin against rigid translation
    return Grips(low, high, load_axis, column, length, width,
                 Constraints(fixed.reshape(-1), template.reshape(-1)))


def side_pressure(model: ElementModel, axis: str, pressure: float) -> np.ndarray:
    """Dead loads (N, dofs) of a pressure on the two free sides (the sides across the load):
    each side node pushed inwards by ``pressure`` times its tributary length (half the gaps to
    its neighbours along the side), scaled so that a side carries pressure x eq. 2's length
    along the load."""
    net = model.network
    load_axis = 1 if axis == "y" else 0
    cross = 1 - load_axis
    loads = np.zeros((net.n_nodes, model.dofs))
    for nodes, inward in zip(net.sides["x" if cross == 0 else "y"], (1.0, -1.0)):
        order = nodes[np.argsort(net.positions[nodes, load_axis], kind="stable")]
        gaps = np.diff(net.positions[order, load_axis])
        share = 0.5 * (np.append(gaps, 0.0) + np.insert(gaps, 0, 0.0))
        loads[order, cross] += inward * pressure * share * (net.size[load_axis] / share.sum())
    return loads


def held_by_grips(model: ElementModel, grips: Grips) -> np.ndarray:
    """Nodes joined through intact elements to both grips: the body a pressure can act on
    (a side node cut off from it would be pushed away by its load, resisted by nothing)."""
    intact = np.flatnonzero(model.intact & model.active)
    _, label = connected_components(model.n_nodes, model.node_i[intact], model.node_j[intact])
    body = np.intersect1d(label[grips.fixed_grip], label[grips.loaded_grip])
    return np.isin(label, body)


FIRM = 1e-6  # a node whose own stiffness block is this close to singular is on a hinge


def firm_nodes(model: ElementModel) -> np.ndarray:
    """Nodes whose own small-displacement stiffness block (their length dofs, the elements
    left) is definite: a pressure on any other node acts on a mechanism."""
    d, n = model.dofs, model.n_nodes
    k = model.full_stiffness()
    rows = d * np.arange(n)[:, None] + np.arange(2)
    block = np.empty((n, 2, 2))
    for a in range(2):
        for b in range(2):
            block[:, a, b] = np.asarray(k[rows[:, a], rows[:, b]]).ravel()
    lam = np.linalg.eigvalsh(block)
    scale = max(float(lam[:, 1].max()), 1e-300)
    return lam[:, 0] > FIRM * scale


def lateral_strain(u: np.ndarray, model: ElementModel, grips: Grips) -> float:
    """The free sides' mean displacement across the load, apart, over eq. 2's length across:
    the sample's lateral strain (tension positive)."""
    net = model.network
    cross = 1 - grips.load_axis
    low, high = net.sides["x" if cross == 0 else "y"]
    return float((u[high, cross].mean() - u[low, cross].mean()) / net.size[cross])


def reaction(grad: np.ndarray, grips: Grips) -> float:
    """Force the loaded grip applies along the load: sum of the energy gradient on its nodes."""
    return float(grad[grips.loaded_grip, grips.load_column].sum())


RANK_TOL = 1e-6  # a rigid mode blocked by a lever under 1e-6 of the piece's size is not blocked


def _rank(rows: np.ndarray, extent: float) -> int:
    """Rank of (fixed dofs x rigid modes) with the rotation measured over the piece's extent,
    so that a rotation held only through a vanishing lever (two held nodes on one line with
    the rotation centre, to round-off) counts as free: the stiffness would be singular."""
    scaled = rows.copy()
    if scaled.shape[1] > 2:
        scaled[:, 2] /= extent
    return int(np.linalg.matrix_rank(scaled, tol=RANK_TOL))


def stabilise(model: ElementModel, grips: Grips, u: np.ndarray, scale: float) -> Constraints:
    """Constraints that leave no zero-energy mode the load cannot reach (sec. 4.3 aftermath).

    Cracks and removed elements leave (1) nodes held by at most one element, whose element then
    carries no force at equilibrium: they are pruned, repeatedly, their element made dormant and
    the node held where it is; (2) fragments with rigid-body modes (``model.rigid_modes``) the
    grips do not block (a piece cut loose, or the upper half of a cut sample with frictionless
    grips): dofs of one or two of their nodes are held where they are. Neither changes the
    equilibrium or any element force; both make the stiffness definite so that the solvers
    converge. Returns the constraints at ``scale``.
    """
    base = grips.constraints
    n, d = model.n_nodes, model.dofs
    fixed = base.fixed.reshape(n, d).copy()
    template = base.template.reshape(n, d).copy()
    values = u.reshape(n, d) / scale if scale else np.zeros((n, d))
    intact = np.flatnonzero(model.intact)
    node_i, node_j = model.node_i[intact], model.node_j[intact]
    held = fixed.any(axis=1)
    alive = np.ones(intact.size, dtype=bool)
    while True:
        degree = np.bincount(node_i[alive], minlength=n) + np.bincount(node_j[alive], minlength=n)
        loose = (degree <= 1) & ~held
        drop = alive & (loose[node_i] | loose[node_j])
        if not drop.any():
            break
        alive &= ~drop
    free_node = (degree == 0) & ~fixed.all(axis=1)
    dormant = np.zeros(model.intact.size, dtype=bool)
    dormant[intact[~alive]] = True
    if not np.array_equal(dormant, model.dormant):
        model.set_dormant(dormant)
    # nodes with no active element: held in place
    newly = free_node[:, None] & ~fixed
    fixed[newly] = True
    template[newly] = values[newly]
    # rigid modes of every connected piece must be blocked by its fixed dofs
    n_comp, label = connected_components(n, node_i[alive], node_j[alive])
    pos = model.positions
    order = np.argsort(label, kind="stable")
    bounds = np.searchsorted(label[order], np.arange(n_comp + 1))
    for comp in range(n_comp):
        members = order[bounds[comp]:bounds[comp + 1]]
        if members.size == 1 and free_node[members[0]]:
            continue
        held_here = members[fixed[members].any(axis=1)]
        centre = pos[members].mean(axis=0)
        extent = max(float(np.ptp(pos[members], axis=0).max()), float(model.network.spacing))
        rows = model.rigid_modes(pos[held_here] - centre)[:, fixed[held_here]].T
        need = rows.shape[1]
        if rows.shape[0] >= need and _rank(rows, extent) == need:
            continue  # the fixed dofs block every rigid mode of the piece (the common case)
        modes = model.rigid_modes(pos[members] - centre)  # (n_modes, m, d)

        def rank(mask):
            rows = modes[:, mask].T  # fixed dofs x modes
            return _rank(rows, extent) if rows.size else 0

        r = rank(fixed[members])
        a = 0
        b = int(np.argmax(np.hypot(*(pos[members] - pos[members[0]]).T)))
        for local in (a, b):
            for c in range(d):
                node = members[local]
                if fixed[node, c]:
                    continue
                fixed[node, c] = True
                trial = rank(fixed[members])
                if trial > r:
                    r = trial
                    template[node, c] = values[node, c]
                else:
                    fixed[node, c] = False
                if r == need:
                    break
            if r == need:
                break
    return Constraints(fixed.reshape(-1), template.reshape(-1), scale)
