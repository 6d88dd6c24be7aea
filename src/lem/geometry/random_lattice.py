"""Random lattices (``lattice.kind: random``): the Delaunay triangulation of a hard-core random
point set in the triangular lattice's node span.

The box is the regular lattice's node span, ``[0, (nx - 1) a] x [0, (ny - 1) sqrt3/2 a]``,
with as many nodes as the regular lattice of eq. 1 (the same density). Its four sides carry
nodes about a apart (the grips and the free sides, as on the regular lattice); the rest are
placed by random sequential adsorption: uniform candidates, each kept if no node lies within
``min_distance`` (Poisson-disk, hard-core), seeded. The elements are the triangulation's edges
(scipy.spatial.Delaunay), its triangles the cells; an element's key is its index in the
sorted edge list (a draw per element then depends on the seed alone). The Voronoi dual of a
Delaunay triangulation has no negative facet (lem.geometry.dual): the scaling
``stiffness_scaling: voronoi`` keeps every spring's stiffness positive.
"""

from __future__ import annotations

import numpy as np

from ..streams import stream
from .lattice import SQRT3_2, dimensions, mesh_notes, mesh_quality, node_count, removal_mask, \
    segments_cross
from .network import Images, Network

CANDIDATES_PER_NODE = 60  # adsorption attempts per missing node before it stops short


def side_points(span: np.ndarray, spacing: float) -> tuple[np.ndarray, dict]:
    """Nodes along the box's four sides, about ``spacing`` apart, corners once; and which of
    them lie on each side."""
    nx_side = max(int(round(span[0] / spacing)), 1)
    ny_side = max(int(round(span[1] / spacing)), 1)
    xs = np.linspace(0.0, span[0], nx_side + 1)
    ys = np.linspace(0.0, span[1], ny_side + 1)[1:-1]
    points = np.vstack([np.column_stack([xs, np.zeros_like(xs)]),
                        np.column_stack([xs, np.full_like(xs, span[1])]),
                        np.column_stack([np.zeros_like(ys), ys]),
                        np.column_stack([np.full_like(ys, span[0]), ys])])
    tol = 1e-9 * spacing
    sides = {"y": (np.flatnonzero(points[:, 1] <= tol), np.flatnonzero(points[:, 1] >= span[1] - tol)),
             "x": (np.flatnonzero(points[:, 0] <= tol), np.flatnonzero(points[:, 0] >= span[0] - tol))}
    return points, sides


def hard_core_points(fixed: np.ndarray, count: int, span: np.ndarray, distance: float,
                     rng: np.random.Generator) -> np.ndarray:
    """Up to ``count`` uniform points in the box, none within ``distance`` of another or of
    ``fixed`` (random sequential adsorption on a grid of cells of side ``distance``)."""
    cell = distance
    shape = (int(np.ceil(span[0] / cell)) + 1, int(np.ceil(span[1] / cell)) + 1)
    grid: dict = {}
    for p in fixed:
        grid.setdefault((int(p[0] // cell), int(p[1] // cell)), []).append(p)
    kept = []
    candidates = rng.uniform(0.0, 1.0, size=(CANDIDATES_PER_NODE * max(count, 1), 2)) * span
    d2 = distance * distance
    for p in candidates:
        if len(kept) == count:
            break
        cx, cy = int(p[0] // cell), int(p[1] // cell)
        near = (q for gx in range(max(cx - 1, 0), min(cx + 2, shape[0]))
                for gy in range(max(cy - 1, 0), min(cy + 2, shape[1]))
                for q in grid.get((gx, gy), ()))
        if any((q[0] - p[0]) ** 2 + (q[1] - p[1]) ** 2 < d2 for q in near):
            continue
        grid.setdefault((cx, cy), []).append(p)
        kept.append(p)
    return np.array(kept).reshape(-1, 2)


def random_lattice(nx: int, ny: int, spacing: float, min_distance: float, beta: float,
                   notches: tuple[tuple[float, float, float, float], ...],
                   seed: int, box: tuple[float, float] | None = None) -> Network:
    """The random lattice's network (sides, cells and mesh counts as the regular lattice's);
    ``box``: the node span (width, height) itself instead of the regular lattice's, at its
    density (one node per sqrt(3)/2 a^2 of eq. 2's area)."""
    from scipy.spatial import Delaunay

    if box is None:
        span = np.array([(nx - 1) * spacing, (ny - 1) * SQRT3_2 * spacing])
        total = node_count(nx, ny)
    else:
        span = np.array(box, dtype=float)
        size = (span[0] + spacing, span[1] + SQRT3_2 * spacing)
        total = int(round(size[0] * size[1] / (SQRT3_2 * spacing ** 2)))
    boundary, sides = side_points(span, spacing)
    target = total - boundary.shape[0]
    inner = hard_core_points(boundary, target, span, min_distance * spacing,
                             stream(seed, "disorder"))
    positions = np.vstack([boundary, inner])
    tri = Delaunay(positions).simplices.astype(np.int64)
    u = positions[tri[:, 1]] - positions[tri[:, 0]]
    v = positions[tri[:, 2]] - positions[tri[:, 0]]
    clockwise = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] < 0
    tri[clockwise] = tri[clockwise][:, [0, 2, 1]]
    edges = np.unique(np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]),
                              axis=1), axis=0)
    node_i, node_j = edges[:, 0], edges[:, 1]
    keep = ~removal_mask(edges.shape[0], beta, stream(seed, "removal"))
    for x0, y0, x1, y1 in notches:
        keep &= ~segments_cross(positions[node_i], positions[node_j],
                                np.array([x0, y0]) * span, np.array([x1, y1]) * span)
    keys = np.arange(edges.shape[0])
    size = dimensions(nx, ny, spacing) if box is None else (
        float(span[0] + spacing), float(span[1] + SQRT3_2 * spacing))
    net = Network(positions=positions, node_i=node_i[keep], node_j=node_j[keep], key=keys[keep],
                  n_keys=edges.shape[0], size=size, spacing=spacing, sides=sides,
                  triangles=tri)
    quality = mesh_quality(tri, 1.0, spacing, positions, net.lengths)
    net.attrs.update(triangles=quality.triangles, inverted_triangles=quality.inverted,
                     shortest_element=quality.shortest, short_elements=quality.short,
                     random_nodes=int(positions.shape[0]))
    net.notes.extend(mesh_notes(quality, 0.0))
    if inner.shape[0] < target:
        net.notes.append(f"random lattice: {inner.shape[0]} of {target} interior nodes placed "
                         f"at lattice.min_distance {min_distance:g} a (random sequential "
                         f"adsorption jams near 0.547 of the area: at this density below "
                         f"{np.sqrt(0.547 / 0.9069):.3g} a); the lattice is sparser than the "
                         "regular one")
    return net


def periodic_points(count: int, period: np.ndarray, distance: float,
                    rng: np.random.Generator) -> np.ndarray:
    """Up to ``count`` uniform points in the periodic box ``[0, period)``, none within
    ``distance`` of another across the box's sides either (random sequential adsorption on a
    wrapped grid of cells of side at least ``distance``)."""
    shape = np.maximum((period // distance).astype(int), 1)
    cell = period / shape
    grid: dict = {}
    kept = []
    d2 = distance * distance
    for p in rng.uniform(0.0, 1.0, size=(CANDIDATES_PER_NODE * max(count, 1), 2)) * period:
        if len(kept) == count:
            break
        cx, cy = int(p[0] // cell[0]) % shape[0], int(p[1] // cell[1]) % shape[1]
        close = False
        for gx in (cx - 1, cx, cx + 1):
            for gy in (cy - 1, cy, cy + 1):
                for q in grid.get((gx % shape[0], gy % shape[1]), ()):
                    d = np.abs(q - p)
                    d = np.minimum(d, period - d)  # the nearest copy
                    close |= d[0] * d[0] + d[1] * d[1] < d2
        if close:
            continue
        grid.setdefault((cx, cy), []).append(p)
        kept.append(p)
    return np.array(kept).reshape(-1, 2)


def periodic_random_lattice(nx: int, ny: int, spacing: float, min_distance: float,
                            beta: float, seed: int) -> Network:
    """A periodic cell of the random lattice (``lattice.kind: random``, ``periodic: xy``): the
    triangular cell's periods (``nx a`` by ``sqrt3/2 ny a``) and node count, hard-core points
    wrapped across its sides, and the Delaunay triangulation of the point set tiled 3 x 3:
    every edge and triangle of the tiling once, from a copy with a master at its first node;
    an element leaving the cell ends on an image node (lem.geometry.periodic's convention)."""
    from scipy.spatial import Delaunay

    period = np.array([nx * spacing, SQRT3_2 * ny * spacing])
    masters = periodic_points(nx * ny, period, min_distance * spacing,
                              stream(seed, "disorder"))
    n = masters.shape[0]
    shifts = np.array([(sx, sy) for sx in (-1, 0, 1) for sy in (-1, 0, 1)])
    tiled = (masters[None, :, :] + shifts[:, None, :] * period).reshape(-1, 2)
    master_of = np.tile(np.arange(n), shifts.shape[0])
    shift_of = np.repeat(shifts, n, axis=0)
    tri = Delaunay(tiled).simplices.astype(np.int64)
    # triangles once: the copy whose first (smallest-master) corner is in the cell
    first = np.argmin(master_of[tri], axis=1)
    lead = tri[np.arange(tri.shape[0]), first]
    tri = tri[np.all(shift_of[lead] == 0, axis=1)]
    u = tiled[tri[:, 1]] - tiled[tri[:, 0]]
    v = tiled[tri[:, 2]] - tiled[tri[:, 0]]
    clockwise = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] < 0
    tri[clockwise] = tri[clockwise][:, [0, 2, 1]]
    # edges once: (master i, master j, j's shift from i) with i the smaller master
    ends = np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    a, b = master_of[ends[:, 0]], master_of[ends[:, 1]]
    rel = shift_of[ends[:, 1]] - shift_of[ends[:, 0]]
    swap = a > b
    a, b = np.where(swap, b, a), np.where(swap, a, b)
    rel = np.where(swap[:, None], -rel, rel)
    edges = np.unique(np.column_stack([a, b, rel]), axis=0)
    # nodes: the masters, then an image for every (master, shift) an element or triangle uses
    needed = np.vstack([np.column_stack([edges[:, 1], edges[:, 2:]]),
                        np.column_stack([master_of[tri.ravel()], shift_of[tri.ravel()]])])
    needed = np.unique(needed[np.any(needed[:, 1:] != 0, axis=1)], axis=0)
    node_of = {(int(m), 0, 0): int(m) for m in range(n)}
    node_of.update({tuple(map(int, r)): n + k for k, r in enumerate(needed)})
    master = np.concatenate([np.arange(n), needed[:, 0]]).astype(np.int64)
    offset = np.vstack([np.zeros((n, 2)), needed[:, 1:] * period])
    positions = masters[master] + offset
    node_i = edges[:, 0].astype(np.int64)
    node_j = np.array([node_of[(int(m), int(sx), int(sy))] for m, sx, sy in edges[:, 1:]],
                      dtype=np.int64)
    triangles = np.array([[node_of[(int(master_of[c]), *map(int, shift_of[c]))] for c in t]
                          for t in tri], dtype=np.int64)
    keep = ~removal_mask(edges.shape[0], beta, stream(seed, "removal"))
    keys = np.arange(edges.shape[0])
    empty = np.zeros(0, dtype=np.int64)
    net = Network(positions=positions, node_i=node_i[keep], node_j=node_j[keep],
                  key=keys[keep], n_keys=edges.shape[0], size=(float(period[0]),
                                                               float(period[1])),
                  spacing=spacing, sides={"x": (empty, empty), "y": (empty, empty)},
                  triangles=triangles,
                  images=Images(master, offset, (float(period[0]), float(period[1]))))
    quality = mesh_quality(triangles, 1.0, spacing, positions, net.lengths)
    net.attrs.update(triangles=quality.triangles, inverted_triangles=quality.inverted,
                     shortest_element=quality.shortest, short_elements=quality.short,
                     periodic="xy", image_nodes=int(needed.shape[0]), random_nodes=n)
    net.notes.extend(mesh_notes(quality, 0.0))
    return net
