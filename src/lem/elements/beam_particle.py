"""The beam-particle model's failure criterion (sec. 7, eq. 30; D'Addetta, Kun & Ramm 2002).

The model's bonds are the frame element of beam.py between two particle centres (3 dofs
each), so eq. 27-29 follow from the same energy: ``alpha = E_b A / l`` (eq. 27) and the shear
stiffness ``beta = 12 E_b I / (l^3 (1 + Phi))`` with ``Phi = 12 E_b I / (G_b A l^2)`` (eq. 28;
the printed ``beta = 1 / (b + c / 12)`` is this once eq. 26's ``c = l^3 / (E_b I)``; ``b = 2`` is
``E_b / G_b = 2``, nu_b = 0). docs/beam-particle.md derives eq. 27-29 from the frame element and
corrects the sign of their delta term; the network is lem.geometry.bonds.

Failure (eq. 30): ``p = (eps+ / eps_max)^2 + max(|psi_i|, |psi_j|) / psi_max >= 1``, with
``eps = N / (E_b A)`` the bond strain and ``eps+ = max(eps, 0)``: a compressed bond does not break
by the strain term (the squared term is even in eps; taken literally it would break a cemented
contact as easily in compression as in tension). ``eps_max = F_c / (E_b A)`` comes from the
element threshold, so ``eps+ / eps_max = N+ / F_c``. ``psi_i = phi_i - beta`` is the end rotation
measured from the chord, so a rigid rotation breaks nothing.
"""

from __future__ import annotations

import numpy as np

from ..keys import Key
from .criteria import Criterion


class BeamParticle(Criterion):
    """Eq. 30 on a beam's forces (N, V, M_i, M_j)."""

    name = "beam-particle"
    help = "beam-particle: eq. 30, (N+ / F_c)^2 + max(|psi_i|, |psi_j|) / psi_max >= 1"
    families = ("beam",)
    keys = {"rotation_threshold": Key("float", float("inf"), "psi_max of the beam-particle "
                                      "criterion (eq. 30): end rotation from the chord at "
                                      "failure", low=0, low_open=True, allow_inf=True,
                                      unit="rad")}

    def __init__(self, model, rotation_threshold: float = float("inf")):
        super().__init__(model)
        self.c4, self.c2 = model.c4, model.c2
        self.rotation_threshold = float(rotation_threshold)

    def chord_rotations(self, forces: np.ndarray) -> np.ndarray:
        """End rotations from the chord, (M, 2), from the end moments ``M = C psi``."""
        c4, c2 = self.c4, self.c2
        det = c4 * c4 - c2 * c2
        psi_i = (c4 * forces[:, 2] - c2 * forces[:, 3]) / det
        psi_j = (c4 * forces[:, 3] - c2 * forces[:, 2]) / det
        return np.column_stack([psi_i, psi_j])

    def _terms(self, forces):
        """Strain ratio eps+ / eps_max and rotation ratio max|psi| / psi_max per bond."""
        strain = np.maximum(forces[:, 0], 0.0) / self.threshold
        rotation = np.abs(self.chord_rotations(forces)).max(axis=1) / self.rotation_threshold
        return strain, rotation

    def index(self, forces):
        strain, rotation = self._terms(forces)
        return strain * strain + rotation

    def load_factors(self, forces):
        """The root lambda > 0 of ``lambda^2 s^2 + lambda r = 1`` (eq. 30 is quadratic in the
        load, not homogeneous of degree 1)."""
        s, r = self._terms(forces)
        root = np.sqrt(r * r + 4.0 * s * s)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(r + root > 0, 2.0 / (r + root), np.inf)
