"""Stability of an equilibrium: the inertia of the tangent stiffness and its lowest mode."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .factor import Factor, pardiso_library


def negative_curvature(matrix: sp.csr_matrix, tol: float) -> int:
    """Number of eigenvalues of a symmetric matrix below ``-tol * mean(diag)`` (PARDISO's LDL^T
    inertia, shifted; without MKL, 0 or 1 from the smallest eigenvalue by Lanczos)."""
    if matrix.shape[0] == 0:
        return 0
    diag = matrix.diagonal()
    shift = tol * float(np.abs(diag).mean())
    shifted = (matrix + sp.identity(matrix.shape[0], format="csr") * shift).tocsr()
    if pardiso_library() is not None:
        return Factor(shifted, -1, indefinite=True).negative_eigenvalues
    low = spla.eigsh(shifted, k=1, which="SA", return_eigenvectors=False)[0]
    return int(low < 0)


def lowest_mode(matrix: sp.csr_matrix, preconditioner: Factor, seed: int = 0) -> np.ndarray:
    """Eigenvector of the smallest eigenvalue (LOBPCG, preconditioned by the factor of the
    small-displacement stiffness; the start vector from a seeded generator)."""
    start = np.random.default_rng(seed).standard_normal((matrix.shape[0], 1))
    op = spla.LinearOperator(matrix.shape, matvec=preconditioner.solve, dtype=float)
    _, vec = spla.lobpcg(matrix, start, M=op, largest=False, tol=1e-6, maxiter=500)
    return vec[:, 0]
