"""The beam-particle model (sec. 7; D'Addetta, Kun & Ramm 2002): beams between particle centres.

Each bond is the frame element of beam.py between two centres (3 dofs each), so eq. 27-29
follow from the same energy: ``alpha = E_b A / l`` (eq. 27) and the shear stiffness
``beta = 12 E_b I / (l^3 (1 + Phi))`` with ``Phi = 12 E_b I / (G_b A l^2)`` (eq. 28; the printed
``beta = 1 / (b + c / 12)`` is this once eq. 26's ``c = l^3 / (E_b I)``; ``b = 2`` is
``E_b / G_b = 2``, nu_b = 0). docs/beam-particle.md derives eq. 27-29 from the frame element and
corrects the sign of their delta term.

Failure (eq. 30): ``p = (eps+ / eps_max)^2 + max(|psi_i|, |psi_j|) / psi_max >= 1``, with
``eps = N / (E_b A)`` the bond strain and ``eps+ = max(eps, 0)``: a compressed bond does not break
by the strain term (the squared term is even in eps; taken literally it would break a cemented
contact as easily in compression as in tension). ``eps_max = F_c / (E_b A)`` comes from the
element threshold, so ``eps+ / eps_max = N+ / F_c``. ``psi_i = phi_i - beta`` is the end rotation
measured from the chord, so a rigid rotation breaks nothing.
"""

from __future__ import annotations

import numpy as np

from .beam import BeamModel


class BeamParticleModel(BeamModel):
    """Bonds between particle centres with the eq.-30 failure criterion."""

    def __init__(self, network, modulus: np.ndarray, ratio: float, shear: float,
                 threshold: np.ndarray, rotation_threshold: float, linear: bool):
        super().__init__(network, modulus, ratio, shear, threshold, linear, 0.0)
        self.rotation_threshold = float(rotation_threshold)

    def chord_rotations(self, f: np.ndarray) -> np.ndarray:
        """End rotations from the chord, (M, 2), from the end moments ``M = C psi``."""
        c4, c2 = self._c4_all, self._c2_all
        det = c4 * c4 - c2 * c2
        psi_i = (c4 * f[:, 2] - c2 * f[:, 3]) / det
        psi_j = (c4 * f[:, 3] - c2 * f[:, 2]) / det
        return np.column_stack([psi_i, psi_j])

    def _terms(self, u):
        """Strain ratio eps+ / eps_max and rotation ratio max|psi| / psi_max per bond."""
        f = self.forces(u)
        strain = np.maximum(f[:, 0], 0.0) / self.threshold
        rotation = np.abs(self.chord_rotations(f)).max(axis=1) / self.rotation_threshold
        return strain, rotation

    def _index(self, u):
        strain, rotation = self._terms(u)
        return strain * strain + rotation

    def load_factors(self, u_unit):
        """The root lambda > 0 of ``lambda^2 s^2 + lambda r = 1`` for ``lambda u_unit``
        (eq. 30 is quadratic in the load, not homogeneous of degree 1)."""
        s, r = self._terms(u_unit)
        root = np.sqrt(r * r + 4.0 * s * s)
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = np.where(r + root > 0, 2.0 / (r + root), np.inf)
        lam[~self.intact] = np.inf
        return lam
