"""What the driver does with a test's grips (lem.loading: each test makes its own, sec. 4.3):
their reaction, the free sides' strain, and the constraints that keep every equilibrium well
posed as cracks leave nodes and fragments loose."""

from __future__ import annotations

import numpy as np

from ..elements.base import ElementModel
from ..geometry.network import connected_components
from ..loading import Grips
from ..solve.constraints import Constraints


def held_by_grips(model: ElementModel, grips: Grips) -> np.ndarray:
    """Nodes joined through intact elements to both grips: the body a pressure can act on
    (a side node cut off from it would be pushed away by its load, resisted by nothing)."""
    intact = np.flatnonzero(model.intact & model.active)
    _, label = connected_components(model.n_nodes, model.node_i[intact], model.node_j[intact])
    body = np.intersect1d(label[grips.fixed_grip], label[grips.loaded_grip])
    return np.isin(label, body)


def load_path_gap(model: ElementModel, grips: Grips) -> str | None:
    """Why no chain of intact elements joins the two grips, in words (None: one does): a
    grip whose nodes have no element at all (they lie in pores), or a solid that does not
    reach from one grip to the other."""
    intact = np.flatnonzero(model.intact)
    _, label = connected_components(model.n_nodes, model.node_i[intact], model.node_j[intact])
    if np.intersect1d(label[grips.fixed_grip], label[grips.loaded_grip]).size:
        return None
    degree = np.bincount(model.node_i[intact], minlength=model.n_nodes) + np.bincount(
        model.node_j[intact], minlength=model.n_nodes)
    for name, nodes in (("loaded", grips.loaded_grip), ("held", grips.fixed_grip)):
        if not degree[nodes].any():
            return (f"the {name} grip's {nodes.size} nodes have no element (they lie in pores: "
                    "a lattice larger than its packing's box or image, or too little "
                    "matrix.fraction at the sample's edge)")
    return ("no chain of elements joins the grips: the solid does not percolate between them "
            "(more matrix.fraction, a lower lattice.beta, notches that leave a ligament)")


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
    return float((u[high, cross].mean() - u[low, cross].mean()) / model.sample_size()[cross])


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
