"""The network every element family and solver works on: nodes, elements, boundaries.

A generator (the triangular lattice of sec. 2 today; a particle packing or a contact graph
later) produces a :class:`Network`: reference node positions, the end nodes ``(node_i, node_j)``
of every element, a stable key per element (the generator's own numbering, so that random draws
per element do not depend on which elements a notch or a removal left out), the sample box of
eq. 2 and the node sets of the four sides, where grips attach. Nothing below this module knows
which generator made the network.

The sparsity pattern of the stiffness follows from the elements alone (:func:`node_pattern`):
each node's row holds itself and its neighbours in increasing order, and every element knows
where its four node-pair blocks sit in those rows. The pattern is fixed for the whole run.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from numba import njit


@dataclass(frozen=True)
class Network:
    positions: np.ndarray  # (N, 2) reference positions
    node_i: np.ndarray  # (M,) int64 first end node
    node_j: np.ndarray  # (M,) int64 second end node
    key: np.ndarray  # (M,) int64 generator's stable id of the element (draws per element)
    n_keys: int  # size of the generator's id space (every element it could have made)
    size: tuple[float, float]  # (L_x, L_y): the sample box of eq. 2
    spacing: float  # typical element length a (scales of residuals and jumps)
    sides: dict  # "x" / "y" -> (low-side nodes, high-side nodes): where the grips attach
    labels: dict = field(default_factory=dict)  # per-element generator labels (e.g. axis)
    attrs: dict = field(default_factory=dict)  # generator facts for the result's attributes
    notes: list = field(default_factory=list)  # warnings about the generated sample
    triangles: np.ndarray | None = None  # (T, 3) corner nodes of the generator's cells
    node_labels: dict = field(default_factory=dict)  # per-node labels (phase, particle, owner)
    particles: dict | None = None  # the meshed particles: "x", "y", "radius" (P,) arrays
    images: "Images | None" = None  # a periodic cell's image nodes (lem.geometry.periodic)

    @property
    def n_nodes(self) -> int:
        return self.positions.shape[0]

    @property
    def n_elements(self) -> int:
        return self.node_i.size

    @functools.cached_property
    def vectors(self) -> np.ndarray:
        """Reference vector and length ``(X, Y, l0)`` of every element, (M, 3)."""
        return element_vectors(np.ascontiguousarray(self.positions), self.node_i, self.node_j)

    @property
    def lengths(self) -> np.ndarray:
        """Reference length of every element."""
        return self.vectors[:, 2]

    @functools.cached_property
    def cell_area(self) -> np.ndarray:
        """Area each node stands for (node stresses): a third of every triangle it is a corner
        of. The areas sum to the triangulated area; an interior node of the regular lattice
        gets sqrt(3)/2 a^2, a node on a side half of it."""
        if self.triangles is None:
            raise ValueError("this network has no triangles: node areas (and stresses) need them")
        third = np.abs(signed_areas(self.positions, self.triangles)) / 3.0
        return sum(np.bincount(self.triangles[:, c], weights=third, minlength=self.n_nodes)
                   for c in range(3))

    @functools.cached_property
    def pattern(self) -> "Pattern":
        return Pattern(*node_pattern(self.n_nodes, self.node_i, self.node_j))


@dataclass(frozen=True)
class Images:
    """A periodic cell's nodes: the masters first, then the images that wrapped elements end
    on, each at its master's position plus a whole number of periods."""

    master: np.ndarray  # (N,) int64: the master of every node (a master its own)
    shift: np.ndarray  # (N, 2): position minus the master's (0 for a master)
    period: tuple[float, float]  # (L_x, L_y) of the wrapped directions, 0 where not wrapped

    @property
    def n_masters(self) -> int:
        return int(np.count_nonzero(self.master == np.arange(self.master.size)))


@dataclass(frozen=True)
class Pattern:
    """Node adjacency in CSR (each row: the node itself and its neighbours, sorted) and, per
    element, the position of each of its four blocks within its rows."""

    node_ptr: np.ndarray  # (N + 1,)
    node_cols: np.ndarray  # (nnz_nodes,)
    slot_ii: np.ndarray  # (M,) position of node i in row i
    slot_ij: np.ndarray  # position of node j in row i
    slot_ji: np.ndarray  # position of node i in row j
    slot_jj: np.ndarray  # position of node j in row j

    def dof_csr(self, dofs: int) -> tuple[np.ndarray, np.ndarray]:
        """Indptr and column indices of the full stiffness with ``dofs`` per node (dof
        ``dofs * node + c``), rows sorted: the layout :func:`lem.elements.assembly.scatter`
        writes into."""
        return dof_csr(self.node_ptr, self.node_cols, dofs)


def signed_areas(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Signed area of each triangle (positive counter-clockwise)."""
    u = positions[triangles[:, 1]] - positions[triangles[:, 0]]
    v = positions[triangles[:, 2]] - positions[triangles[:, 0]]
    return 0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])


@njit(cache=True)
def element_vectors(pos, node_i, node_j):
    out = np.empty((node_i.size, 3))
    for e in range(node_i.size):
        x = pos[node_j[e], 0] - pos[node_i[e], 0]
        y = pos[node_j[e], 1] - pos[node_i[e], 1]
        out[e, 0] = x
        out[e, 1] = y
        out[e, 2] = np.sqrt(x * x + y * y)
    return out


@njit(cache=True)
def node_pattern(n, node_i, node_j):
    degree = np.ones(n, dtype=np.int64)
    for e in range(node_i.size):
        degree[node_i[e]] += 1
        degree[node_j[e]] += 1
    ptr = np.zeros(n + 1, dtype=np.int64)
    for a in range(n):
        ptr[a + 1] = ptr[a] + degree[a]
    cols = np.empty(ptr[n], dtype=np.int64)
    fill = np.zeros(n, dtype=np.int64)
    for a in range(n):
        cols[ptr[a]] = a
        fill[a] = 1
    for e in range(node_i.size):
        i, j = node_i[e], node_j[e]
        cols[ptr[i] + fill[i]] = j
        fill[i] += 1
        cols[ptr[j] + fill[j]] = i
        fill[j] += 1
    for a in range(n):  # insertion sort: rows are short (6 on the lattice)
        for p in range(ptr[a] + 1, ptr[a + 1]):
            v = cols[p]
            q = p - 1
            while q >= ptr[a] and cols[q] > v:
                cols[q + 1] = cols[q]
                q -= 1
            cols[q + 1] = v
    diag = np.empty(n, dtype=np.int64)  # position of the node itself in its row
    for a in range(n):
        for p in range(ptr[a], ptr[a + 1]):
            if cols[p] == a:
                diag[a] = p - ptr[a]
    m = node_i.size
    s_ii = np.empty(m, dtype=np.int64)
    s_ij = np.empty(m, dtype=np.int64)
    s_ji = np.empty(m, dtype=np.int64)
    s_jj = np.empty(m, dtype=np.int64)
    for e in range(m):
        i, j = node_i[e], node_j[e]
        s_ii[e] = diag[i]
        s_jj[e] = diag[j]
        for p in range(ptr[i], ptr[i + 1]):
            if cols[p] == j:
                s_ij[e] = p - ptr[i]
        for p in range(ptr[j], ptr[j + 1]):
            if cols[p] == i:
                s_ji[e] = p - ptr[j]
    return ptr, cols, s_ii, s_ij, s_ji, s_jj


@njit(cache=True)
def dof_csr(node_ptr, node_cols, dofs):
    n = node_ptr.size - 1
    indptr = np.zeros(n * dofs + 1, dtype=np.int64)
    indices = np.empty(node_ptr[n] * dofs * dofs, dtype=np.int64)
    for a in range(n):
        deg = node_ptr[a + 1] - node_ptr[a]
        for c in range(dofs):
            r = a * dofs + c
            start = dofs * dofs * node_ptr[a] + c * dofs * deg
            indptr[r + 1] = start + dofs * deg
            for s in range(deg):
                b = node_cols[node_ptr[a] + s]
                for cc in range(dofs):
                    indices[start + s * dofs + cc] = b * dofs + cc
    return indptr, indices


@njit(cache=True)
def connected_components(n, node_i, node_j):
    """Pieces of the graph of ``n`` nodes joined by the given elements: (count, label per
    node), labels numbered in the order of each piece's lowest node (as scipy's csgraph).
    Union-find with path halving; a node without elements is a piece of its own."""
    parent = np.arange(n)
    for e in range(node_i.size):
        a, b = node_i[e], node_j[e]
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        while parent[b] != b:
            parent[b] = parent[parent[b]]
            b = parent[b]
        if a != b:
            if a < b:
                parent[b] = a
            else:
                parent[a] = b
    label = np.empty(n, dtype=np.int64)
    count = 0
    for v in range(n):
        r = v
        while parent[r] != r:
            r = parent[r]
        if r == v:
            label[v] = count
            count += 1
        else:
            label[v] = label[r]
    return count, label


def check_network(net: Network) -> None:
    """Reject what the pattern and the kernels assume away: self-loops, repeated pairs,
    out-of-range nodes, zero-length elements."""
    n = net.n_nodes
    if net.node_i.size and (min(net.node_i.min(), net.node_j.min()) < 0
                            or max(net.node_i.max(), net.node_j.max()) >= n):
        raise ValueError("network: element end node out of range")
    if np.any(net.node_i == net.node_j):
        raise ValueError("network: an element joins a node to itself")
    lo, hi = np.minimum(net.node_i, net.node_j), np.maximum(net.node_i, net.node_j)
    if np.unique(lo * n + hi).size != lo.size:
        raise ValueError("network: two elements join the same pair of nodes")
    if np.any(net.lengths <= 0):
        raise ValueError("network: an element has zero reference length")
