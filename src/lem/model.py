"""Element layer: what the solvers see of a sample (paper sec. 3.1, 4.1).

A model owns the per-slot element arrays (stiffness, threshold; shape ``(3, N)`` in the lattice's
slot layout) and offers the few operations every solver is written against: energy and gradient,
derivatives along a line, element forces, the small-displacement stiffness. Breaking an element
sets its stiffness to zero and bumps ``version`` so cached factorisations know they are stale.
Beams (3 dofs per node, sec. 3.2/4.2) or phases with their own k and f_c arrays are other
models with the same methods; the solvers do not change.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import kernels
from .lattice import Lattice


def draw_thresholds(shape: tuple, threshold: float, spread: float, weibull_modulus: float,
                    rng: np.random.Generator) -> np.ndarray:
    """Rupture forces per slot: ``threshold`` everywhere, or uniform in
    ``[f_c (1 - w), f_c (1 + w)]``, or Weibull of shape ``m`` and scale ``f_c``. One draw per
    slot of the full lattice, absent or not, so that alpha, beta and notches never change which
    threshold an element gets."""
    if spread > 0:
        return threshold * (1.0 + spread * rng.uniform(-1.0, 1.0, size=shape))
    if np.isfinite(weibull_modulus):
        return threshold * rng.weibull(weibull_modulus, size=shape)
    return np.full(shape, threshold)


class SpringModel:
    """Elastic-brittle springs on a lattice; ``linear`` selects the small-displacement energy."""

    dofs_per_node = 2

    def __init__(self, lattice: Lattice, stiffness: np.ndarray, threshold: np.ndarray,
                 linear: bool):
        if stiffness.shape != lattice.present.shape or threshold.shape != lattice.present.shape:
            raise ValueError("stiffness and threshold must have the slot shape (3, N)")
        self.lattice = lattice
        self.positions = np.ascontiguousarray(lattice.positions)
        self.offsets = lattice.offsets
        self.stiffness = np.where(lattice.present, stiffness, 0.0)
        self.threshold = np.where(lattice.present, threshold, np.inf)
        self.linear = bool(linear)
        self.version = 0
        # Dormant elements hang from a node that no other element holds: at equilibrium they carry
        # no force, so the solvers leave them (and their free node) out. See loading.stabilise.
        self.active = self.stiffness.copy()

    @property
    def n_dofs(self) -> int:
        return 2 * self.positions.shape[0]

    def energy_gradient(self, u: np.ndarray, grad: np.ndarray) -> float:
        """Eq. 17 and eq. 16; ``u`` and ``grad`` are ``(N, 2)``."""
        return kernels.energy_gradient(self.positions, u, self.offsets, self.active,
                                       self.linear, grad)

    def line_derivatives(self, u: np.ndarray, direction: np.ndarray, t: float):
        return kernels.line_derivatives(self.positions, u, direction, t, self.offsets,
                                        self.active, self.linear)

    def forces(self, u: np.ndarray) -> np.ndarray:
        """Radial force of every slot, ``(3, N)``, tension positive (eq. 4)."""
        out = np.empty_like(self.stiffness)
        kernels.element_forces(self.positions, u, self.offsets, self.active, self.linear, out)
        return out

    def stiffness_matrix(self, free_index: np.ndarray, prescribed: np.ndarray):
        """Small-displacement stiffness on the free dofs (CSR) and ``-K_fp u_p``."""
        indptr, indices, data, rhs = kernels.stiffness_csr(
            self.positions, self.offsets, self.active, free_index, prescribed)
        n = rhs.size
        return sp.csr_matrix((data, indices, indptr), shape=(n, n)), rhs

    def tangent_matrix(self, u: np.ndarray, free_index: np.ndarray) -> sp.csr_matrix:
        """Hessian of the exact energy (eq. 15) at ``u`` on the free dofs: per element
        ``k n n^T + k (l - l0) / l (I - n n^T)`` (derivations.md). The second term, negative
        in compression, is what lets a column buckle; the linear model has only the first."""
        slots = np.flatnonzero(self.active.reshape(-1) > 0)
        i, j = self.lattice.element_nodes(slots)
        k = self.active.reshape(-1)[slots]
        x0 = self.positions[j] - self.positions[i]
        d = x0 + (u[j] - u[i] if not self.linear else 0.0)
        length = np.hypot(d[:, 0], d[:, 1])
        n = d / length[:, None]
        nn = n[:, :, None] * n[:, None, :]
        geo = (0.0 if self.linear else (1.0 - np.hypot(x0[:, 0], x0[:, 1]) / length))
        block = k[:, None, None] * (nn + np.asarray(geo)[..., None, None]
                                    * (np.eye(2) - nn))
        dof_i = 2 * i[:, None] + np.arange(2)
        dof_j = 2 * j[:, None] + np.arange(2)
        rows, cols, vals = [], [], []
        for a, b, sign in ((dof_i, dof_i, 1), (dof_j, dof_j, 1), (dof_i, dof_j, -1),
                           (dof_j, dof_i, -1)):
            rows.append(np.repeat(a, 2, axis=1).reshape(-1))
            cols.append(np.tile(b, (1, 2)).reshape(-1))
            vals.append(sign * block.reshape(-1))
        rows, cols, vals = map(np.concatenate, (rows, cols, vals))
        fr, fc = free_index[rows], free_index[cols]
        keep = (fr >= 0) & (fc >= 0)
        n_free = int(free_index.max()) + 1
        return sp.csr_matrix((vals[keep], (fr[keep], fc[keep])), shape=(n_free, n_free))

    def carrying_nodes(self, u: np.ndarray, rel: float = 1e-6) -> np.ndarray:
        """Nodes with at least one element whose |force| exceeds ``rel`` times the largest:
        the load-bearing part of the sample (dormant, loose and unloaded parts carry none)."""
        f = np.abs(self.forces(u)).reshape(-1)
        carry = np.flatnonzero(f > rel * f.max()) if f.max() > 0 else np.empty(0, np.int64)
        i, j = self.lattice.element_nodes(carry)
        out = np.zeros(self.positions.shape[0], dtype=bool)
        out[i] = out[j] = True
        return out

    def break_slots(self, slots: np.ndarray) -> None:
        """Rupture (sec. 4.3): the stiffness of the element becomes zero."""
        self.stiffness.reshape(-1)[slots] = 0.0
        self.active.reshape(-1)[slots] = 0.0
        self.version += 1

    def set_dormant(self, dormant: np.ndarray) -> None:
        """Leave the given slots out of the solves (they stay intact)."""
        self.active = np.where(dormant, 0.0, self.stiffness)
        self.version += 1

    def intact(self) -> np.ndarray:
        return self.stiffness != 0.0
