"""Dead loads: forces on nodes that keep their value as the sample deforms (a confining
pressure). The equilibrium solvers minimise the total potential energy U(u) - f . u; this
adapter hands them a model whose energy, gradient and line derivatives include the loads'
potential, everything else the model's own."""

from __future__ import annotations

import numpy as np


class DeadLoaded:
    """``model`` with the dead loads ``forces`` (N, dofs) on its nodes."""

    def __init__(self, model, forces: np.ndarray):
        self.model = model
        self.dead_load = np.ascontiguousarray(forces, dtype=float)

    def __getattr__(self, name):  # everything but the energy is the model's
        return getattr(self.model, name)

    def energy_gradient(self, u: np.ndarray, grad: np.ndarray) -> float:
        energy = self.model.energy_gradient(u, grad)
        grad -= self.dead_load
        return energy - float(np.vdot(self.dead_load, u))

    def line_derivatives(self, u: np.ndarray, direction: np.ndarray,
                         t: float) -> tuple[float, float]:
        d1, d2 = self.model.line_derivatives(u, direction, t)
        return d1 - float(np.vdot(self.dead_load, direction)), d2
