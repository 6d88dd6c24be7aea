"""Closed forms the figures and tests compare with (derivations in docs/derivations.md and
docs/paper-notes.md)."""

from __future__ import annotations

import numpy as np

from ..elements.beam import shear_parameter

E_SPRING = 2.0 / np.sqrt(3.0)  # Young modulus of the regular spring lattice / k
K_BULK = np.sqrt(3.0) / 2.0  # eq. 5: the 2D bulk modulus / k
CONDUCTIVITY = np.sqrt(3.0)  # conductivity of the regular fuse lattice / g
# bond percolation threshold of the triangular lattice, p_c = 2 sin(pi/18) (Sykes & Essam 1964)
BOND_PERCOLATION = 2.0 * np.sin(np.pi / 18.0)


def beam_lattice_moduli(ratio, modulus=1.0, poisson=0.2, theory="timoshenko"):
    """(E, nu) of the regular beam lattice: eq. 10 with 12 I / (A l^2) = C_r^2 (square
    section, eq. 20), divided by 1 + Phi for Timoshenko beams, and eq. 11 without its trailing
    ``- 1``; the 2D Young modulus is ``4 k mu / (k + mu)``."""
    ratio = np.asarray(ratio, dtype=float)
    phi = np.vectorize(lambda c: shear_parameter(c, poisson, theory))(ratio)
    r = ratio ** 2 / (1.0 + phi)
    axial = modulus * ratio ** 2  # E A / l with A = C_r^2 l^2
    k = np.sqrt(3.0) / 2.0 * axial
    mu = np.sqrt(3.0) / 4.0 * axial * (1.0 + r)
    return 4.0 * k * mu / (k + mu), (1.0 - r) / (3.0 + r)


def fuse_emt(beta):
    """Effective-medium conductivity of the bond-diluted triangular lattice (z = 6),
    ``sigma / sigma_0 = (p - 2/z) / (1 - 2/z) = 1 - 3 beta / 2`` (Kirkpatrick 1973), >= 0."""
    return np.clip(1.0 - 1.5 * np.asarray(beta, dtype=float), 0.0, None)
