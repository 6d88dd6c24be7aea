"""The Voronoi dual of a triangulated network: each element's facet (the segment of the
Voronoi diagram between the circumcentres of the triangles on either side of it).

The circumcentre of a triangle lies ``(l/2) cot(theta)`` from the midpoint of a side of length
l, theta the angle opposite it (signed: beyond the side for an obtuse theta), so an element's
facet over its length is ``h / l = (cot theta_1 + cot theta_2) / 2`` over its one or two
triangles (one on the boundary): the cotangent weights. Non-negative on a Delaunay
triangulation (theta_1 + theta_2 <= pi); a folded or non-Delaunay mesh can make it negative.
On the regular lattice an interior element has ``h/l = 1/sqrt3``, a boundary one half of it.
"""

from __future__ import annotations

import numpy as np

from .network import Network


def edge_keys(network: Network, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """One integer per undirected node pair; on a periodic cell per pair of masters and the
    periods between them, so that a side of a triangle across the cell finds its element."""
    images = network.images
    if images is None:
        n = network.n_nodes
        return np.minimum(a, b) * n + np.maximum(a, b)
    n = images.n_masters
    period = np.where(np.array(images.period) > 0, images.period, 1.0)
    shift = np.rint((images.shift[b] - images.shift[a]) / period).astype(np.int64)
    ma, mb = images.master[a], images.master[b]
    swap = ma > mb
    lo, hi = np.where(swap, mb, ma), np.where(swap, ma, mb)
    shift = np.where(swap[:, None], -shift, shift) + 2  # periods between: -1, 0, 1 -> 1, 2, 3
    return ((lo * n + hi) * 5 + shift[:, 0]) * 5 + shift[:, 1]


def facet_ratio(network: Network) -> np.ndarray:
    """(M,) ``h / l`` of every element: its Voronoi facet over its length (0 for an element
    in no triangle)."""
    return facets(network)[0]


def facets(network: Network) -> tuple[np.ndarray, np.ndarray]:
    """(M,) ``h / l`` and ``e / l`` of every element: its Voronoi facet's length and the
    offset of the facet's midpoint from the element's axis (positive to the left of node_i
    -> node_j), over its length. The facet joins the circumcentres of the element's triangles
    (the element's midpoint for a boundary element's missing one); each lies ``(l/2) cot
    theta`` from the element's midpoint on its triangle's side, so the facet's midpoint is
    ``(l/4) sum(s cot theta)`` off the axis, s = +1 for a triangle on the left, -1 on the
    right (0 for the regular lattice's interior)."""
    if network.triangles is None:
        raise ValueError("the Voronoi facets need the network's triangles")
    pos, tri = network.positions, network.triangles
    keys = edge_keys(network, network.node_i, network.node_j)
    order = np.argsort(keys)
    ratio = np.zeros(network.n_elements)
    offset = np.zeros(network.n_elements)
    for c in range(3):  # the side opposite corner c, and the angle at c
        a, b = tri[:, (c + 1) % 3], tri[:, (c + 2) % 3]
        u, v = pos[a] - pos[tri[:, c]], pos[b] - pos[tri[:, c]]
        cot = np.einsum("ij,ij->i", u, v) / np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        side = edge_keys(network, a, b)
        where = np.searchsorted(keys, side, sorter=order)
        where = order[np.minimum(where, keys.size - 1)]
        found = keys[where] == side  # sides whose element was removed (beta, notch) are skipped
        np.add.at(ratio, where[found], 0.5 * cot[found])
        # the corner's side of its element's axis node_i -> node_j: of the side a -> b in the
        # triangle's own coordinates (a periodic cell's element may join other copies), turned
        # by the side's direction along the element
        e = where[found]
        side_vec = pos[b[found]] - pos[a[found]]
        to_corner = pos[tri[found, c]] - pos[a[found]]
        left = np.sign(side_vec[:, 0] * to_corner[:, 1] - side_vec[:, 1] * to_corner[:, 0])
        along = np.sign(np.einsum("ij,ij->i", side_vec,
                                  pos[network.node_j[e]] - pos[network.node_i[e]]))
        np.add.at(offset, e, 0.25 * cot[found] * left * along)
    return ratio, offset
