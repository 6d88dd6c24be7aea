"""Triangular lattice geometry and indexing (paper sec. 2, eq. 1-3).

Rows ``l = 0 .. ny-1``; even rows hold ``nx`` nodes at ``x = c a``, odd rows ``nx - 1`` nodes
shifted by ``a/2``. Nodes are numbered row by row, which is eq. 3 with the column ``k`` counted
in half spacings. With that numbering the three lattice axes have *constant* index offsets
(derivation in docs/derivations.md): an element is the slot ``(d, i)`` joining node ``i`` to node
``i + offset[d]`` with ``offset = (1, nx, nx - 1)`` for the axes at 0, 60 and 120 degrees. A slot
exists unless it runs off a row end or off the top row; no neighbour search is ever made.
:func:`build_lattice` generates the sample's :class:`~lem.geometry.network.Network` this way:
an element's key is its slot id ``d N + i``, its label ``axis`` the lattice axis ``d``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..streams import stream
from .network import Network, signed_areas

SQRT3_2 = np.sqrt(3.0) / 2.0


def node_count(nx: int, ny: int) -> int:
    """Eq. 1: ``N = nx ny - floor(ny / 2)`` (odd rows hold one node fewer)."""
    return nx * ny - ny // 2


def dimensions(nx: int, ny: int, spacing: float) -> tuple[float, float]:
    """Eq. 2: ``L_x = nx a`` and ``L_y = sqrt(3)/2 ny a`` (one cell of area sqrt(3)/2 a^2 per node)."""
    return nx * spacing, SQRT3_2 * ny * spacing


def node_span(size: tuple[float, float], spacing: float, axis: int) -> float:
    """The regular lattice's node span along an axis, ``(nx - 1) a`` or ``(ny - 1) sqrt(3)/2
    a``, from eq. 2's size (the nominal one: alpha moves nodes, not the sample)."""
    return size[axis] - (spacing if axis == 0 else SQRT3_2 * spacing)


def node_index(k, l, nx: int):
    """Eq. 3: index of the node at half-spacing column ``k`` (``k + l`` even) of row ``l``."""
    return (np.asarray(k) + np.asarray(l) * (2 * nx - 1)) // 2


def axis_offsets(nx: int) -> np.ndarray:
    """Index offsets of the neighbour along the axes e0 (0 deg), e1 (60 deg), e2 (120 deg)."""
    return np.array([1, nx, nx - 1], dtype=np.int64)


def row_and_column(nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """Row ``l`` and in-row column ``c`` of every node, by inverting eq. 3."""
    i = np.arange(node_count(nx, ny), dtype=np.int64)
    pair = 2 * nx - 1  # nodes in one even + odd pair of rows
    row = 2 * (i // pair)
    rest = i % pair
    odd = rest >= nx
    row = row + odd
    col = np.where(odd, rest - nx, rest)
    return row, col


def regular_positions(nx: int, ny: int, spacing: float) -> np.ndarray:
    """Reference positions ``(N, 2)`` of the regular lattice, node 0 at the origin."""
    row, col = row_and_column(nx, ny)
    pos = np.empty((row.size, 2))
    pos[:, 0] = spacing * (col + 0.5 * (row % 2))
    pos[:, 1] = spacing * SQRT3_2 * row
    return pos


def slot_exists(nx: int, ny: int) -> np.ndarray:
    """Boolean ``(3, N)``: does the element from node ``i`` along axis ``d`` exist."""
    row, col = row_and_column(nx, ny)
    odd = (row % 2) == 1
    rowlen = np.where(odd, nx - 1, nx)
    below_top = row < ny - 1
    exists = np.empty((3, row.size), dtype=bool)
    exists[0] = col < rowlen - 1
    exists[1] = below_top & (odd | (col < nx - 1))  # up-right: even rows need col <= nx-2
    exists[2] = below_top & (odd | (col > 0))  # up-left: even rows need col >= 1
    return exists


def all_slot_nodes(nx: int, ny: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Slot ids and end nodes of every element of the full lattice."""
    exists = slot_exists(nx, ny)
    slots = np.flatnonzero(exists.ravel())
    d, i = np.divmod(slots, node_count(nx, ny))
    return slots, i, i + axis_offsets(nx)[d]


@dataclass(frozen=True)
class MeshQuality:
    """How far geometric disorder folded the mesh (alpha near 0.5)."""

    triangles: int  # triangles of the full lattice
    inverted: int  # of them, with a non-positive signed area (folded over)
    shortest: float  # shortest present element over the spacing a
    short: int  # present elements shorter than SHORT_ELEMENT a


SHORT_ELEMENT = 0.1  # elements below a/10: the stability map's 'extreme alpha' (docs/solvers.md)
# Below this alpha no triangle can fold: a corner moves towards the opposite side by at most
# alpha a (|n_x| + |n_y|) <= 1.366 alpha a and the side towards it by as much, against a height
# of sqrt(3)/2 a (docs/derivations.md)
FOLD_FREE_ALPHA = (3.0 - np.sqrt(3.0)) / 4.0


def mesh_quality(triangles: np.ndarray, alpha: float, spacing: float, positions: np.ndarray,
                 lengths: np.ndarray) -> MeshQuality:
    """Count inverted triangles (non-positive signed area: the lattice's triangles are all
    counter-clockwise before disorder, so that is a fold; none below FOLD_FREE_ALPHA) and
    short elements."""
    inverted = 0 if alpha < FOLD_FREE_ALPHA else int((signed_areas(positions, triangles) <= 0)
                                                     .sum())
    length = lengths / spacing
    return MeshQuality(int(triangles.shape[0]), inverted,
                       float(length.min()) if length.size else np.nan,
                       int((length < SHORT_ELEMENT).sum()))


def lattice_triangles(nx: int, ny: int) -> np.ndarray:
    """Corner nodes (T, 3) of every triangle of the full lattice, counter-clockwise in the
    regular lattice: the up triangle ``(i, i+1, i+nx)`` over each horizontal element and the
    down triangle ``(j, j+nx, j+nx-1)`` (index arithmetic, sec. 2)."""
    n = node_count(nx, ny)
    exists = slot_exists(nx, ny)
    m = n - nx  # exists[1, i] (up-right) implies i < n - nx
    up = np.flatnonzero(exists[0, :m] & exists[1, :m] & exists[2, 1:m + 1])
    down = np.flatnonzero(exists[2, :m] & exists[1, :m] & exists[0, nx - 1:n - 1])
    return np.vstack([np.column_stack([up, up + 1, up + nx]),
                      np.column_stack([down, down + nx, down + nx - 1])])


def perturb_positions(positions: np.ndarray, alpha: float, spacing: float,
                      rng: np.random.Generator) -> np.ndarray:
    """Geometric disorder (sec. 5.2): each node uniform in a square of side ``2 alpha a``."""
    shift = rng.uniform(-1.0, 1.0, size=positions.shape)
    return positions + alpha * spacing * shift


def removal_mask(n_elements: int, beta: float, rng: np.random.Generator) -> np.ndarray:
    """Boolean mask of exactly ``round(beta n)`` removed elements (sec. 5.2, Fig. 7).

    The removal order is one random permutation, so for one seed the sets removed at
    increasing beta are nested: a beta sweep compares like with like.
    """
    n_remove = int(round(beta * n_elements))
    order = rng.permutation(n_elements)
    mask = np.zeros(n_elements, dtype=bool)
    mask[order[:n_remove]] = True
    return mask


def segments_cross(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Vectorised test: does segment ``p[m]-q[m]`` cross the notch ``a-b`` (its ends
    included: a notch cut from a side starts on it). A node exactly on the notch's line
    belongs to its positive side (half-open), so that an element from it to the other side is
    cut: a notch through a node column separates the halves instead of leaving them joined by
    that node."""

    def orient(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (
            w[..., 0] - u[..., 0]
        )

    o1 = orient(a, b, p)
    o2 = orient(a, b, q)
    o3 = orient(p, q, a)
    o4 = orient(p, q, b)
    return ((o1 < 0) != (o2 < 0)) & (o3 * o4 <= 0) & (o3 != o4)


def build_lattice(nx: int, ny: int, spacing: float, alpha: float, beta: float,
                  notches: tuple[tuple[float, float, float, float], ...],
                  seed: int) -> Network:
    """Generate a sample's network. All randomness comes from ``seed`` through independent
    streams (disorder, removal), so changing alpha does not change which elements beta removes.
    The result's attributes carry the mesh counts (:class:`MeshQuality`)."""
    positions = regular_positions(nx, ny, spacing)
    positions = perturb_positions(positions, alpha, spacing, stream(seed, "disorder"))
    slots, node_i, node_j = all_slot_nodes(nx, ny)
    keep = ~removal_mask(slots.size, beta, stream(seed, "removal"))
    span = np.array([(nx - 1) * spacing, (ny - 1) * SQRT3_2 * spacing])
    for x0, y0, x1, y1 in notches:
        a = np.array([x0, y0]) * span
        b = np.array([x1, y1]) * span
        keep &= ~segments_cross(positions[node_i], positions[node_j], a, b)
    row, col = row_and_column(nx, ny)
    rowlen = np.where(row % 2 == 1, nx - 1, nx)
    sides = {"y": (np.flatnonzero(row == 0), np.flatnonzero(row == ny - 1)),
             "x": (np.flatnonzero(col == 0), np.flatnonzero(col == rowlen - 1))}
    n = positions.shape[0]
    triangles = lattice_triangles(nx, ny)
    net = Network(positions=positions, node_i=node_i[keep], node_j=node_j[keep],
                  key=slots[keep], n_keys=3 * n, size=dimensions(nx, ny, spacing),
                  spacing=spacing, sides=sides, labels={"axis": (slots[keep] // n)},
                  triangles=triangles)
    quality = mesh_quality(triangles, alpha, spacing, positions, net.lengths)
    net.attrs.update(triangles=quality.triangles, inverted_triangles=quality.inverted,
                     shortest_element=quality.shortest, short_elements=quality.short)
    net.notes.extend(mesh_notes(quality, alpha))
    return net


def mesh_notes(mesh: MeshQuality, alpha: float) -> list[str]:
    """A folded mesh is the user's choice of alpha, but never a silent one."""
    if not mesh.inverted and not mesh.short:
        return []
    return [f"folded mesh: alpha = {alpha:g} inverted {mesh.inverted} of {mesh.triangles} "
            f"triangles ({mesh.inverted / mesh.triangles:.2%}) and left {mesh.short} elements "
            f"shorter than {SHORT_ELEMENT:g} a (shortest {mesh.shortest:.3g} a): the elements "
            "of an inverted triangle cross one another (the mesh overlaps itself); lower alpha "
            "unless this is the material meant"]
