"""Numba kernels for spring elements (paper sec. 3.1, 4.1). Pure functions on arrays.

Every kernel sweeps the three lattice axes by index (sec. 4, Fig. 2b): the element in slot
``(d, i)`` joins node ``i`` to ``j = i + offsets[d]``; ``stiffness[d, i] == 0`` marks a slot with
no element (absent, removed or broken), so no neighbour list is read. Rest lengths are the
reference lengths ``|X_j - X_i|``: the sample is stress-free at ``u = 0`` (sec. 5.2).

``linear=False`` is the geometrically exact energy of eq. 15, ``U = k/2 (|X_ij + u_ij| - l0)^2``;
``linear=True`` its small-displacement limit ``U = k/2 (n . u_ij)^2`` with ``n = X_ij / l0``.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def energy_gradient(pos, u, offsets, stiffness, linear, grad):
    """Total energy (eq. 17) and its gradient (eq. 16) into ``grad`` (N, 2); returns energy."""
    n = pos.shape[0]
    grad[:, :] = 0.0
    energy = 0.0
    for d in range(3):
        o = offsets[d]
        for i in range(n - o):
            k = stiffness[d, i]
            if k == 0.0:
                continue
            j = i + o
            X = pos[j, 0] - pos[i, 0]
            Y = pos[j, 1] - pos[i, 1]
            l0 = np.sqrt(X * X + Y * Y)
            dux = u[j, 0] - u[i, 0]
            duy = u[j, 1] - u[i, 1]
            if linear:
                ext = (X * dux + Y * duy) / l0
                fx = k * ext * X / l0
                fy = k * ext * Y / l0
            else:
                rx = X + dux
                ry = Y + duy
                length = np.sqrt(rx * rx + ry * ry)
                ext = length - l0
                s = k * ext / length
                fx = s * rx
                fy = s * ry
            energy += 0.5 * k * ext * ext
            grad[j, 0] += fx
            grad[j, 1] += fy
            grad[i, 0] -= fx
            grad[i, 1] -= fy
    return energy


@njit(cache=True)
def line_derivatives(pos, u, direction, t, offsets, stiffness, linear):
    """First and second derivative of ``phi(t) = U(u + t direction)`` (for the line search)."""
    n = pos.shape[0]
    d1 = 0.0
    d2 = 0.0
    for d in range(3):
        o = offsets[d]
        for i in range(n - o):
            k = stiffness[d, i]
            if k == 0.0:
                continue
            j = i + o
            X = pos[j, 0] - pos[i, 0]
            Y = pos[j, 1] - pos[i, 1]
            l0 = np.sqrt(X * X + Y * Y)
            px = direction[j, 0] - direction[i, 0]
            py = direction[j, 1] - direction[i, 1]
            rx = X + u[j, 0] - u[i, 0] + t * px
            ry = Y + u[j, 1] - u[i, 1] + t * py
            if linear:
                dn = (X * px + Y * py) / l0
                ext = (X * (rx - X) + Y * (ry - Y)) / l0
                d1 += k * ext * dn
                d2 += k * dn * dn
            else:
                length = np.sqrt(rx * rx + ry * ry)
                rp = (rx * px + ry * py) / length  # d length / dt
                ext = length - l0
                d1 += k * ext * rp
                d2 += k * rp * rp + k * ext * (px * px + py * py - rp * rp) / length
    return d1, d2


@njit(cache=True)
def element_forces(pos, u, offsets, stiffness, linear, out):
    """Radial force ``f = k (l - l0)`` of every slot (eq. 4; tension positive) into ``out``."""
    n = pos.shape[0]
    out[:, :] = 0.0
    for d in range(3):
        o = offsets[d]
        for i in range(n - o):
            k = stiffness[d, i]
            if k == 0.0:
                continue
            j = i + o
            X = pos[j, 0] - pos[i, 0]
            Y = pos[j, 1] - pos[i, 1]
            l0 = np.sqrt(X * X + Y * Y)
            dux = u[j, 0] - u[i, 0]
            duy = u[j, 1] - u[i, 1]
            if linear:
                out[d, i] = k * (X * dux + Y * duy) / l0
            else:
                rx = X + dux
                ry = Y + duy
                out[d, i] = k * (np.sqrt(rx * rx + ry * ry) - l0)


# Coupled nodes of node i in increasing index order: below along e1, e2, e0, itself, then above
# along e0, e2, e1 (offsets nx > nx - 1 >= 1; for nx = 2 the equal offsets never both exist).
_STENCIL_AXIS = (1, 2, 0, -1, 0, 2, 1)
_STENCIL_SIDE = (-1, -1, -1, 0, 1, 1, 1)


@njit(cache=True)
def _node_blocks(pos, i, offsets, stiffness, nodes, blocks):
    """Stiffness row of node ``i``: its coupled nodes in increasing order (itself included) into
    ``nodes`` and their 2x2 blocks into ``blocks`` (``-k n n^T`` off the diagonal, the sum of
    ``k n n^T`` on it). Returns the number of coupled nodes (at most 7)."""
    n = pos.shape[0]
    m = 0
    diag = -1
    for s in range(7):
        side = _STENCIL_SIDE[s]
        if side == 0:
            diag = m
            nodes[m] = i
            for c in range(4):
                blocks[m, c] = 0.0
            m += 1
            continue
        d = _STENCIL_AXIS[s]
        j = i + side * offsets[d]
        if j < 0 or j >= n:
            continue
        k = stiffness[d, i] if side > 0 else stiffness[d, j]
        if k == 0.0:
            continue
        X = pos[j, 0] - pos[i, 0]
        Y = pos[j, 1] - pos[i, 1]
        l2 = X * X + Y * Y
        nodes[m] = j
        blocks[m, 0] = -k * X * X / l2
        blocks[m, 1] = -k * X * Y / l2
        blocks[m, 2] = blocks[m, 1]
        blocks[m, 3] = -k * Y * Y / l2
        m += 1
    for b in range(m):
        if b != diag:
            for c in range(4):
                blocks[diag, c] -= blocks[b, c]
    return m


@njit(cache=True)
def stiffness_csr(pos, offsets, stiffness, free_index, prescribed):
    """Small-displacement stiffness restricted to the free dofs, in CSR, and its load vector.

    ``free_index[dof]`` is the row of a free dof or -1 for a prescribed one; ``prescribed`` holds
    the imposed displacement of every dof (read only where prescribed). Returns
    ``(indptr, indices, data, rhs)`` with ``rhs = -K_fp u_p``. The element stiffness is
    ``k n n^T`` on the block of its two nodes (linearised eq. 15). Rows are built node by node
    from the lattice stencil, already sorted: no search, no duplicate summation.
    """
    n = pos.shape[0]
    n_free = 0
    for q in range(free_index.size):
        if free_index[q] >= 0:
            n_free += 1
    nodes = np.empty(7, dtype=np.int64)
    blocks = np.empty((7, 4))
    counts = np.zeros(n_free + 1, dtype=np.int64)
    for i in range(n):
        m = _node_blocks(pos, i, offsets, stiffness, nodes, blocks)
        cols = 0
        for b in range(m):
            for c in range(2):
                if free_index[2 * nodes[b] + c] >= 0:
                    cols += 1
        for c in range(2):
            r = free_index[2 * i + c]
            if r >= 0:
                counts[r + 1] = cols
    indptr = np.cumsum(counts)
    indices = np.empty(indptr[-1], dtype=np.int64)
    data = np.empty(indptr[-1])
    rhs = np.zeros(n_free)
    for i in range(n):
        m = _node_blocks(pos, i, offsets, stiffness, nodes, blocks)
        for c in range(2):
            r = free_index[2 * i + c]
            if r < 0:
                continue
            p = indptr[r]
            for b in range(m):
                for cc in range(2):
                    dof = 2 * nodes[b] + cc
                    col = free_index[dof]
                    v = blocks[b, 2 * c + cc]
                    if col >= 0:
                        indices[p] = col
                        data[p] = v
                        p += 1
                    else:
                        rhs[r] -= v * prescribed[dof]
    return indptr, indices, data, rhs
