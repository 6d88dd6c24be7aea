"""Periodic cells of the triangular lattice (``lattice.periodic``).

A cell wrapped along x has ``nx`` nodes in every row (the odd rows' last node joins the first
across the side), period ``L_x = nx a`` (eq. 2); wrapped along y too, row ``ny - 1`` joins row
0 across the top (``ny`` even, so the rows' offsets alternate), period ``L_y = sqrt(3)/2 ny
a``. The masters are numbered row by row, ``l nx + c``. An element leaving the cell ends on an
*image* of its far node: a node of its own at the master's position plus the period, numbered
after the masters, so that every element family, criterion and kernel works on the cell as on
any network; the solver ties each image to its master (lem.solve.periodic). The disorder
moves a master and its images alike.
"""

from __future__ import annotations

import numpy as np

from ..streams import stream
from .lattice import (SQRT3_2, mesh_notes, mesh_quality, perturb_positions, removal_mask,
                      segments_cross)
from .network import Images, Network


def master_neighbours(nx: int, ny: int, wrap_y: bool):
    """Per master and lattice axis (0, 60, 120 degrees): the neighbour's master, its shift in
    periods (sx, sy), and whether the element exists (no row above the top unless wrapped)."""
    n = nx * ny
    row, col = np.divmod(np.arange(n), nx)
    odd = row % 2 == 1
    up = row + 1
    sy = np.where(up == ny, 1, 0)
    up_row = np.where(up == ny, 0, up)
    # along x, and up-right / up-left: an even row's upper neighbours are the odd row's
    # columns c and c - 1, an odd row's the even row's c + 1 and c (sec. 2's half offset)
    cols = (col + 1, np.where(odd, col + 1, col), np.where(odd, col, col - 1))
    target, shift, exists = [], [], []
    for d, c in enumerate(cols):
        sx = np.floor_divide(c, nx)
        r = row if d == 0 else up_row
        target.append(r * nx + (c - sx * nx))
        shift.append(np.column_stack([sx, np.zeros(n, int) if d == 0 else sy]))
        exists.append(np.ones(n, bool) if d == 0 else (wrap_y | (up < ny)))
    return np.array(target), np.array(shift), np.array(exists)


def periodic_lattice(nx: int, ny: int, spacing: float, alpha: float, beta: float,
                     notches: tuple[tuple[float, float, float, float], ...], seed: int,
                     periodic: str) -> Network:
    """The cell's network: masters, images and elements (keys ``d N + i`` of the master they
    start from, so beta removes by the same stream as on the rectangle); ``sides`` hold the
    masters of the first and last rows along y (the grips of a cell wrapped along x only)."""
    wrap_y = periodic == "xy"
    n = nx * ny
    period = np.array([nx * spacing, SQRT3_2 * ny * spacing if wrap_y else 0.0])
    row, col = np.divmod(np.arange(n), nx)
    base = np.column_stack([spacing * (col + 0.5 * (row % 2)), spacing * SQRT3_2 * row])
    masters = perturb_positions(base, alpha, spacing, stream(seed, "disorder"))
    target, shift, exists = master_neighbours(nx, ny, wrap_y)
    # images: one node per (master, shift) an element reaches outside the cell
    start = np.broadcast_to(np.arange(n), (3, n))
    wrapped = exists & np.any(shift != 0, axis=2)
    pairs = np.unique(np.column_stack([target[wrapped], shift[wrapped]]), axis=0)
    image_id = {tuple(p): n + k for k, p in enumerate(pairs.tolist())}
    end = target.copy()
    for d, i in zip(*np.nonzero(wrapped)):
        end[d, i] = image_id[(int(target[d, i]), *map(int, shift[d, i]))]
    master = np.concatenate([np.arange(n), pairs[:, 0]]).astype(np.int64)
    offset = np.vstack([np.zeros((n, 2)), pairs[:, 1:] * period])
    positions = masters[master] + offset
    slots = np.flatnonzero(exists.ravel())
    node_i, node_j = start.ravel()[slots], end.ravel()[slots]
    keep = ~removal_mask(slots.size, beta, stream(seed, "removal"))
    span = np.array([(nx - 1) * spacing, (ny - 1) * SQRT3_2 * spacing])
    for x0, y0, x1, y1 in notches:
        keep &= ~segments_cross(positions[node_i], positions[node_j],
                                np.array([x0, y0]) * span, np.array([x1, y1]) * span)
    # every master's up triangle (i, right, up-right) and down one (i, up-right, up-left)
    has_up = exists[1] & exists[2]
    triangles = np.vstack([np.column_stack([np.arange(n), end[0], end[1]])[has_up],
                           np.column_stack([np.arange(n), end[1], end[2]])[has_up]])
    empty = np.zeros(0, dtype=np.int64)
    sides = {"x": (empty, empty),
             "y": (np.flatnonzero(row == 0), np.flatnonzero(row == ny - 1))}
    net = Network(positions=positions, node_i=node_i[keep], node_j=node_j[keep],
                  key=slots[keep], n_keys=3 * n, size=(float(period[0]), SQRT3_2 * ny * spacing),
                  spacing=spacing, sides=sides, labels={"axis": slots[keep] // n},
                  triangles=triangles,
                  images=Images(master, offset, (float(period[0]), float(period[1]))))
    quality = mesh_quality(triangles, alpha, spacing, positions, net.lengths)
    net.attrs.update(triangles=quality.triangles, inverted_triangles=quality.inverted,
                     shortest_element=quality.shortest, short_elements=quality.short,
                     periodic=periodic, image_nodes=int(pairs.shape[0]))
    net.notes.extend(mesh_notes(quality, alpha))
    return net
