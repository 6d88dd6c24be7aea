"""Fuses: scalar elements of conductance g that burn out above a threshold current (sec. 3;
the random fuse model of de Arcangelis, Redner & Herrmann, and Herrmann & Roux).

One potential per node; an element carries the current ``i = g (phi_i - phi_j)`` from node i
to node j, and the network's energy (the dissipated power over two) is
``U = 1/2 sum g (phi_j - phi_i)^2``, minimised by Kirchhoff's laws. The model is linear: the
small-displacement and exact energies coincide. A fuse burns out when ``|i| > i_c``, in either
direction.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..keys import Key
from .assembly import scatter
from .base import ELECTRICAL, ElementModel


@njit(cache=True)
def energy_gradient(u, node_i, node_j, conductance, grad):
    grad[:, 0] = 0.0
    energy = 0.0
    for e in range(node_i.size):
        g = conductance[e]
        if g == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        drop = u[j, 0] - u[i, 0]
        energy += 0.5 * g * drop * drop
        grad[j, 0] += g * drop
        grad[i, 0] -= g * drop
    return energy


@njit(cache=True)
def line_derivatives(u, direction, t, node_i, node_j, conductance):
    d1 = 0.0
    d2 = 0.0
    for e in range(node_i.size):
        g = conductance[e]
        if g == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        p = direction[j, 0] - direction[i, 0]
        drop = u[j, 0] - u[i, 0] + t * p
        d1 += g * drop * p
        d2 += g * p * p
    return d1, d2


@njit(cache=True)
def assemble(node_i, node_j, conductance, node_ptr, s_ii, s_ij, s_ji, s_jj, data):
    block = np.empty((2, 2))
    for e in range(node_i.size):
        g = conductance[e]
        if g == 0.0:
            continue
        block[0, 0] = g
        block[1, 1] = g
        block[0, 1] = -g
        block[1, 0] = -g
        scatter(data, node_ptr, 1, node_i[e], node_j[e], s_ii[e], s_ij[e], s_ji[e], s_jj[e],
                block)


class FuseModel(ElementModel):
    """Fuses of conductance g and burn-out current i_c."""

    family = "fuse"
    help = "fuse (sec. 3, 1 dof: the potential)"
    dofs = 1
    length_dofs = 0
    keys = {"conductance": Key("float", 1.0, "fuse conductance g (current / potential)", low=0,
                               low_open=True, unit="current / potential", per_phase=True)}
    property_key = "conductance"
    threshold_units = "current"
    default_criterion = "absolute"
    quantities = ELECTRICAL
    node_variables = (("potential", "potential", "node potential at the last step"),)
    force_variables = (("element_current", "current", "current from node_i to node_j at the "
                        "last step"),)

    def __init__(self, network, conductance: np.ndarray, threshold: np.ndarray,
                 linear: bool = True, residual: float = 0.0, criterion: str | None = None,
                 **criterion_keys):
        """Kirchhoff's laws are linear: ``linear`` is always True (the exact energy is the
        small-displacement one)."""
        if conductance.shape != (network.n_elements,):
            raise ValueError("conductance must hold one value per element")
        self.conductance = np.asarray(conductance, dtype=float)
        super().__init__(network, threshold, True, residual, criterion, **criterion_keys)

    @classmethod
    def scene_arguments(cls, element, network, value):
        return {"conductance": value}

    @classmethod
    def scene_stiffness(cls, element, spacing):
        return None  # Kirchhoff's laws are linear: there is no other model

    @property
    def axial(self):
        return self.conductance

    def _update(self, elements=None):
        if elements is None:
            self._g = self.weights * self.conductance
        else:
            self._g[elements] = self.weights[elements] * self.conductance[elements]

    def element_stiffness(self, elements):
        """``g [[1, -1], [-1, 1]]`` (Kirchhoff's law, sec. 3)."""
        unit = np.array([[1.0, -1.0], [-1.0, 1.0]])
        return self.conductance[elements, None, None] * unit

    def energy_gradient(self, u, grad):
        return energy_gradient(u, self.node_i, self.node_j, self._g, grad)

    def line_derivatives(self, u, direction, t):
        return line_derivatives(u, direction, t, self.node_i, self.node_j, self._g)

    def forces(self, u):
        drop = u[self.node_i, 0] - u[self.node_j, 0]
        return (self._g * drop)[:, None]

    def assemble(self, data):
        p = self.pattern
        assemble(self.node_i, self.node_j, self._g, p.node_ptr, p.slot_ii, p.slot_ij, p.slot_ji,
                 p.slot_jj, data)

    def assemble_tangent(self, u, data):
        self.assemble(data)

    def rigid_modes(self, positions):
        return np.ones((1, positions.shape[0], 1))
