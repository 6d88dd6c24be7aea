"""Stresses inside the phases (sec. 6): the node stress tensors (their virial,
lem.elements.virial, re-exported here), the grips' virial they balance and phase means."""

from __future__ import annotations

import numpy as np

from ..elements.virial import element_virials, node_stress  # noqa: F401  (re-exported)


def boundary_virial(positions: np.ndarray, u: np.ndarray, gradient: np.ndarray,
                    linear: bool) -> np.ndarray:
    """``sum_k x_k (x) F_k`` of the nodal forces ``F = dU/du`` (the external forces at
    equilibrium: grip reactions), at the reference (linear) or current positions."""
    x = positions if linear else positions + u[:, :2]
    return x.T @ gradient[:, :2]


def mean_stress(stress: np.ndarray, area: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Area-weighted mean stress (2, 2) over a node set (NaN if it is empty)."""
    w = area[nodes]
    if w.sum() == 0:
        return np.full((2, 2), np.nan)
    return np.tensordot(w, stress[nodes], axes=1) / w.sum()
