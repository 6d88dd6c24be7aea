"""Stiffness assembly on the network's fixed pattern, for any number of dofs per node.

A family's kernel computes each element's ``2d x 2d`` block in global coordinates and calls
:func:`scatter` to add it at the positions the pattern gave the element
(:class:`lem.geometry.network.Pattern`): no search, no sort, no duplicate summation. The full
matrix is then restricted to the free dofs (:func:`restrict`), which also moves the columns of
prescribed dofs to the right-hand side.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numba import njit


@njit(cache=True, inline="always")
def scatter(data, node_ptr, dofs, i, j, s_ii, s_ij, s_ji, s_jj, block):
    """Add the element block (``block[a, b]``, local dofs ``[i_0..i_d, j_0..j_d]``) into the
    full dof CSR ``data`` (layout of :func:`lem.geometry.network.dof_csr`)."""
    deg_i = node_ptr[i + 1] - node_ptr[i]
    deg_j = node_ptr[j + 1] - node_ptr[j]
    base_i = dofs * dofs * node_ptr[i]
    base_j = dofs * dofs * node_ptr[j]
    for c in range(dofs):
        row_i = base_i + c * dofs * deg_i
        row_j = base_j + c * dofs * deg_j
        for cc in range(dofs):
            data[row_i + s_ii * dofs + cc] += block[c, cc]
            data[row_i + s_ij * dofs + cc] += block[c, dofs + cc]
            data[row_j + s_ji * dofs + cc] += block[dofs + c, cc]
            data[row_j + s_jj * dofs + cc] += block[dofs + c, dofs + cc]


@njit(cache=True)
def restrict(node_ptr, node_cols, dofs, data, free_index, prescribed):
    """Rows and columns of the free dofs (``free_index[dof] >= 0``) of the full matrix
    ``data`` (layout of :func:`lem.geometry.network.dof_csr`, read from the node pattern, not
    from a dof-level index array), in CSR, and ``rhs = -K_fp u_p`` from the prescribed values."""
    n_free = 0
    for q in range(free_index.size):
        if free_index[q] >= 0:
            n_free += 1
    n = node_ptr.size - 1
    out_ptr = np.zeros(n_free + 1, dtype=np.int64)
    for a in range(n):
        cols = 0
        for p in range(node_ptr[a], node_ptr[a + 1]):
            b = node_cols[p]
            for cc in range(dofs):
                if free_index[b * dofs + cc] >= 0:
                    cols += 1
        for c in range(dofs):
            r = free_index[a * dofs + c]
            if r >= 0:
                out_ptr[r + 1] = cols
    for r in range(n_free):
        out_ptr[r + 1] += out_ptr[r]
    out_idx = np.empty(out_ptr[n_free], dtype=np.int32)  # scipy's own index type: no copy
    out_data = np.empty(out_ptr[n_free])
    rhs = np.zeros(n_free)
    for a in range(n):
        deg = node_ptr[a + 1] - node_ptr[a]
        for c in range(dofs):
            r = free_index[a * dofs + c]
            if r < 0:
                continue
            w = out_ptr[r]
            start = dofs * dofs * node_ptr[a] + c * dofs * deg
            for s in range(deg):
                b = node_cols[node_ptr[a] + s]
                for cc in range(dofs):
                    dof = b * dofs + cc
                    v = data[start + s * dofs + cc]
                    col = free_index[dof]
                    if col >= 0:
                        out_idx[w] = col
                        out_data[w] = v
                        w += 1
                    else:
                        rhs[r] -= v * prescribed[dof]
    return out_ptr, out_idx, out_data, rhs


def free_matrix(pattern, dofs, data, free_index, prescribed):
    """The restricted matrix as scipy CSR and its right-hand side."""
    ptr, idx, vals, rhs = restrict(pattern.node_ptr, pattern.node_cols, dofs, data, free_index,
                                   prescribed)
    n = rhs.size
    if ptr[-1] >= 2 ** 31:
        raise ValueError("stiffness too large for 32-bit sparse indices")
    return sp.csr_matrix((vals, idx, ptr.astype(np.int32)), shape=(n, n)), rhs
