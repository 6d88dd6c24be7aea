"""Elimination orders from the geometry: the lattice knows its own separators.

Geometric nested dissection (George 1973): a piece of the network is cut across its longer
extent at the middle of its bounding box; the nodes of the upper part that touch the lower part
are the separator; both parts are ordered the same way, then the separator last. On a 2D
lattice this gives the N log N fill of nested dissection with no graph partitioner: at 580^2 the
factor has 3 % fewer entries than METIS's and the analysis takes 0.66 s against 1.05 s, but
PARDISO's solves are 1.5-1.7x slower with a user order (docs/throughput.md).
"""

from __future__ import annotations

import numpy as np
from numba import njit

LEAF = 8  # pieces of at most this many nodes keep their order (32: 5 % more fill; docs/throughput.md)


@njit(cache=True)
def nested_dissection(x, y, ptr, cols, leaf):
    """Node elimination order (N,) from node coordinates and the node adjacency (CSR)."""
    n = x.size
    work = np.arange(n)
    tmp = np.empty(n, dtype=np.int64)
    stamp = np.zeros(n, dtype=np.int64)
    stack_lo = np.empty(2 * n // max(leaf, 1) + 64, dtype=np.int64)
    stack_hi = np.empty_like(stack_lo)
    stack_lo[0], stack_hi[0], top, split = 0, n, 1, 0
    while top > 0:
        top -= 1
        lo, hi = stack_lo[top], stack_hi[top]
        if hi - lo <= leaf:
            continue
        xmin = xmax = x[work[lo]]
        ymin = ymax = y[work[lo]]
        for k in range(lo, hi):
            v = work[k]
            xmin, xmax = min(xmin, x[v]), max(xmax, x[v])
            ymin, ymax = min(ymin, y[v]), max(ymax, y[v])
        along_x = xmax - xmin >= ymax - ymin
        cut = 0.5 * (xmin + xmax) if along_x else 0.5 * (ymin + ymax)
        split += 1
        n_low = 0
        for k in range(lo, hi):
            v = work[k]
            if (x[v] if along_x else y[v]) < cut:
                stamp[v] = split
                tmp[lo + n_low] = v
                n_low += 1
        n_high, n_sep = 0, 0
        for k in range(lo, hi):
            v = work[k]
            if (x[v] if along_x else y[v]) < cut:
                continue
            touches = False
            for p in range(ptr[v], ptr[v + 1]):
                if stamp[cols[p]] == split:
                    touches = True
                    break
            if touches:  # separator: at the end of the piece, eliminated last
                tmp[hi - 1 - n_sep] = v
                n_sep += 1
            else:
                tmp[lo + n_low + n_high] = v
                n_high += 1
        if n_low == 0 or n_low + n_sep == hi - lo:  # no proper cut: keep the piece's order
            continue
        for k in range(lo, hi):
            work[k] = tmp[k]
        stack_lo[top], stack_hi[top] = lo, lo + n_low
        stack_lo[top + 1], stack_hi[top + 1] = lo + n_low, lo + n_low + n_high
        top += 2
    return work


def free_dof_order(network, dofs: int, free_index: np.ndarray) -> np.ndarray:
    """The elimination order of the free dofs (the rows of a free stiffness, in the order to
    eliminate them): the nodes' nested-dissection order, each node's dofs together."""
    pattern = network.pattern
    nodes = nested_dissection(np.ascontiguousarray(network.positions[:, 0]),
                              np.ascontiguousarray(network.positions[:, 1]), pattern.node_ptr,
                              pattern.node_cols, LEAF)
    rows = free_index[(dofs * nodes[:, None] + np.arange(dofs)).ravel()]
    return rows[rows >= 0]
