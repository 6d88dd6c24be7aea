"""Springs: central-force elastic-brittle elements (paper sec. 3.1, 4.1).

``linear=False`` is the geometrically exact energy of eq. 15, ``U = k/2 (|X_ij + u_ij| - l0)^2``;
``linear=True`` its small-displacement limit ``U = k/2 (n . u_ij)^2`` with ``n = X_ij / l0``.
Rest lengths are the reference lengths ``|X_j - X_i|``: the sample is stress-free at ``u = 0``
(sec. 5.2). The kernels sweep the element list in the generator's order (on the lattice: axis
by axis, node by node, sec. 4 and Fig. 2b); ``k == 0`` marks an element left out.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..keys import Key
from .assembly import scatter
from .base import MECHANICAL, STIFFNESS_SCALING, ElementModel, scaled


@njit(cache=True)
def energy_gradient(ref, u, node_i, node_j, stiffness, linear, grad):
    """Total energy (eq. 17) and its gradient (eq. 16) into ``grad`` (N, 2); returns energy.
    ``ref[e] = (X, Y, l0)``: the reference vector and length of element e (read, not
    recomputed: 20 % faster than gathering positions). One loop per model, the branch outside."""
    grad[:, :] = 0.0
    energy = 0.0
    if linear:
        for e in range(node_i.size):
            k = stiffness[e]
            if k == 0.0:
                continue
            i = node_i[e]
            j = node_j[e]
            nx = ref[e, 0] / ref[e, 2]
            ny = ref[e, 1] / ref[e, 2]
            ext = nx * (u[j, 0] - u[i, 0]) + ny * (u[j, 1] - u[i, 1])
            fx = k * ext * nx
            fy = k * ext * ny
            energy += 0.5 * k * ext * ext
            grad[j, 0] += fx
            grad[j, 1] += fy
            grad[i, 0] -= fx
            grad[i, 1] -= fy
        return energy
    for e in range(node_i.size):
        k = stiffness[e]
        if k == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        rx = ref[e, 0] + u[j, 0] - u[i, 0]
        ry = ref[e, 1] + u[j, 1] - u[i, 1]
        length = np.sqrt(rx * rx + ry * ry)
        ext = length - ref[e, 2]
        s = k * ext / length
        fx = s * rx
        fy = s * ry
        energy += 0.5 * k * ext * ext
        grad[j, 0] += fx
        grad[j, 1] += fy
        grad[i, 0] -= fx
        grad[i, 1] -= fy
    return energy


@njit(cache=True)
def line_derivatives(ref, u, direction, t, node_i, node_j, stiffness, linear):
    """First and second derivative of ``phi(t) = U(u + t direction)`` (for the line search)."""
    d1 = 0.0
    d2 = 0.0
    for e in range(node_i.size):
        k = stiffness[e]
        if k == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        X = ref[e, 0]
        Y = ref[e, 1]
        l0 = ref[e, 2]
        px = direction[j, 0] - direction[i, 0]
        py = direction[j, 1] - direction[i, 1]
        rx = X + u[j, 0] - u[i, 0] + t * px
        ry = Y + u[j, 1] - u[i, 1] + t * py
        if linear:
            dn = (X * px + Y * py) / l0
            ext = (X * (rx - X) + Y * (ry - Y)) / l0
            d1 += k * ext * dn
            d2 += k * dn * dn
        else:
            length = np.sqrt(rx * rx + ry * ry)
            rp = (rx * px + ry * py) / length  # d length / dt
            ext = length - l0
            d1 += k * ext * rp
            d2 += k * rp * rp + k * ext * (px * px + py * py - rp * rp) / length
    return d1, d2


@njit(cache=True)
def element_forces(ref, u, node_i, node_j, stiffness, linear, out):
    """Radial force ``f = k (l - l0)`` of every element (eq. 4; tension positive)."""
    for e in range(node_i.size):
        k = stiffness[e]
        out[e] = 0.0
        if k == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        X = ref[e, 0]
        Y = ref[e, 1]
        dux = u[j, 0] - u[i, 0]
        duy = u[j, 1] - u[i, 1]
        if linear:
            out[e] = k * (X * dux + Y * duy) / ref[e, 2]
        else:
            rx = X + dux
            ry = Y + duy
            out[e] = k * (np.sqrt(rx * rx + ry * ry) - ref[e, 2])


@njit(cache=True)
def assemble(ref, u, node_i, node_j, stiffness, tangent, node_ptr, s_ii, s_ij, s_ji, s_jj,
             data):
    """Element blocks ``[[B, -B], [-B, B]]`` into the full CSR ``data``: ``B = k n n^T``
    (small-displacement stiffness) or, with ``tangent``, the Hessian of eq. 15 at ``u``,
    ``B = k n n^T + k (l - l0) / l (I - n n^T)`` (derivations.md): the second term, negative
    in compression, is what lets a column buckle."""
    block = np.empty((4, 4))
    for e in range(node_i.size):
        k = stiffness[e]
        if k == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        X = ref[e, 0]
        Y = ref[e, 1]
        l0 = ref[e, 2]
        geo = 0.0
        if tangent:
            X += u[j, 0] - u[i, 0]
            Y += u[j, 1] - u[i, 1]
            length = np.sqrt(X * X + Y * Y)
            geo = 1.0 - l0 / length
        else:
            length = l0
        nx = X / length
        ny = Y / length
        b00 = k * (nx * nx + geo * (1.0 - nx * nx))
        b01 = k * (nx * ny - geo * nx * ny)
        b11 = k * (ny * ny + geo * (1.0 - ny * ny))
        for a in range(2):
            for b in range(2):
                sgn = 1.0 if a == b else -1.0
                block[2 * a, 2 * b] = sgn * b00
                block[2 * a, 2 * b + 1] = sgn * b01
                block[2 * a + 1, 2 * b] = sgn * b01
                block[2 * a + 1, 2 * b + 1] = sgn * b11
        scatter(data, node_ptr, 2, i, j, s_ii[e], s_ij[e], s_ji[e], s_jj[e], block)


class SpringModel(ElementModel):
    """Elastic-brittle springs of stiffness k and rupture force f_c (eq. 4)."""

    family = "spring"
    help = "spring (sec. 3.1, 2 dofs per node)"
    dofs = 2
    length_dofs = 2
    keys = {
        "stiffness": Key("float", 1.0, "spring stiffness k (force/length), eq. 4", low=0,
                         low_open=True, unit="force / length", per_phase=True),
        "stiffness_scaling": STIFFNESS_SCALING,
    }
    property_key = "stiffness"
    threshold_units = "force"
    default_criterion = "axial"
    quantities = MECHANICAL
    node_variables = (("ux", "length", "x displacement at the last step"),
                      ("uy", "length", "y displacement at the last step"))
    force_variables = (("force", "force", "radial force at the last step (tension positive, "
                        "eq. 4)"),)

    def __init__(self, network, stiffness: np.ndarray, threshold: np.ndarray, linear: bool,
                 residual: float = 0.0, criterion: str | None = None, **criterion_keys):
        if stiffness.shape != (network.n_elements,):
            raise ValueError("stiffness must hold one value per element")
        self.stiffness = np.asarray(stiffness, dtype=float)
        self.reference = network.vectors  # (X, Y, l0) per element
        super().__init__(network, threshold, linear, residual, criterion, **criterion_keys)

    @classmethod
    def scene_arguments(cls, element, network, value):
        return {"stiffness": scaled(element.stiffness_scaling, network, value)}

    @classmethod
    def scene_stiffness(cls, element, spacing):
        return element.stiffness

    @property
    def axial(self):
        return self.stiffness

    def _update(self, elements=None):
        if elements is None:
            self._k = self.weights * self.stiffness
        else:
            self._k[elements] = self.weights[elements] * self.stiffness[elements]

    def element_stiffness(self, elements):
        """``k [[B, -B], [-B, B]]``, ``B = n n^T`` (eq. 4 linearised)."""
        ref = self.reference[elements]
        n = ref[:, :2] / ref[:, 2:3]
        b = np.concatenate([n, -n], axis=1)
        return self.stiffness[elements, None, None] * b[:, :, None] * b[:, None, :]

    def energy_gradient(self, u, grad):
        return energy_gradient(self.reference, u, self.node_i, self.node_j, self._k,
                               self.linear, grad)

    def line_derivatives(self, u, direction, t):
        return line_derivatives(self.reference, u, direction, t, self.node_i, self.node_j,
                                self._k, self.linear)

    def forces(self, u):
        """``(M, 1)``: the radial force of every element (0 where left out)."""
        out = np.empty(self.node_i.size)
        element_forces(self.reference, u, self.node_i, self.node_j, self._k, self.linear, out)
        return out[:, None]

    def assemble(self, data):
        p = self.pattern
        assemble(self.reference, self.positions, self.node_i, self.node_j, self._k, False,
                 p.node_ptr, p.slot_ii, p.slot_ij, p.slot_ji, p.slot_jj, data)

    def assemble_tangent(self, u, data):
        p = self.pattern
        assemble(self.reference, u, self.node_i, self.node_j, self._k, not self.linear,
                 p.node_ptr, p.slot_ii, p.slot_ij, p.slot_ji, p.slot_jj, data)
