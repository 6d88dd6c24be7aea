"""Node stress tensors from the element forces (sec. 6), on the elements' floor: a family's
law reads the stress at its own nodes (lem.elements.facet), post-processing reports it
(lem.post.stress).

The stress of node i is the virial of its elements over its area,
``sigma_i = 1 / (2 Omega_i) sum_j r_ij (x) f_ij`` with ``r_ij = x_j - x_i`` and ``f_ij`` the force
element ij exerts on node i; ``Omega_i`` is the node's cell area (a third of each lattice
triangle it is a corner of). Each element appears at both of its nodes with the same
``r (x) f``, so ``sum_i Omega_i sigma_i = sum_elements r (x) f``, which at equilibrium equals
the virial ``sum_k x_k (x) F_k`` of the forces the grips apply: the identity the tests check.
Tension is positive. Beams add an antisymmetric part (their end moments); the symmetric part is
reported.
"""

from __future__ import annotations

import numpy as np


def element_virials(chords: np.ndarray, end_forces: np.ndarray) -> np.ndarray:
    """``r (x) f`` of every element, (M, 2, 2): ``[a, b] = r_a f_b``, from the element vectors
    and the forces on their node i (a run's ``chords`` and ``end_forces``)."""
    return chords[:, :, None] * end_forces[:, None, :]


def node_stress(network, chords: np.ndarray, end_forces: np.ndarray) -> np.ndarray:
    """Stress tensor of every node, (N, 2, 2) (0 at nodes without elements)."""
    virial = element_virials(chords, end_forces).reshape(-1, 4)
    n = network.n_nodes
    total = np.zeros((n, 4))
    for c in range(4):
        total[:, c] = (np.bincount(network.node_i, weights=virial[:, c], minlength=n)
                       + np.bincount(network.node_j, weights=virial[:, c], minlength=n))
    area = 2.0 * np.broadcast_to(network.cell_area[:, None], total.shape)
    return np.divide(total, area, out=np.zeros_like(total), where=area > 0).reshape(-1, 2, 2)
