"""Beams: elements carrying an axial force, a shear force and end moments (sec. 3.2, 4.2).

Built from the frame element, ``U = 1/2 d^T K d`` in the element's frame, not from the printed
eq. 7-9 and 21-23, which carry errors (docs/paper-notes.md derives and tests each). With the
chord of the element as its frame, the energy depends on three deformations only: the
extension ``e``, and the end rotations relative to the chord, ``psi_i = phi_i - beta`` and
``psi_j = phi_j - beta`` (``beta`` the chord's rotation):

    U = 1/2 k_a e^2 + 1/2 [c4 (psi_i^2 + psi_j^2) + 2 c2 psi_i psi_j],
    k_a = E A / l,  c4 = E I (4 + Phi) / (l (1 + Phi)),  c2 = E I (2 - Phi) / (l (1 + Phi)),

``Phi = 12 E I / (k_c G A l^2)`` for Timoshenko (0 for Euler-Bernoulli), Cowper's
``k_c = (10 + 10 nu) / (12 + 11 nu)``, ``G = E / (2 (1 + nu))``; square section ``b = C_r l``,
``A = b^2``, ``I = b^4 / 12`` (eq. 20). Written in the chord's frame this is exactly the
Timoshenko frame stiffness (tests/test_beam.py). End moments ``M_i = dU/dphi_i``, shear
``V = (M_i + M_j) / l``, axial force ``N = k_a e``.

``theory: pair`` keeps the shear and drops the bending: a normal spring ``k_a`` and a tangential
spring ``k_t = k_c G A / l`` (the bond's shear stiffness alone, no bending in series with it)
on the relative tangential displacement at the bond's midpoint, ``delta_t = l beta - (phi_i +
phi_j) l / 2``, and no moment for a relative rotation: ``U_t = 1/2 k_t delta_t^2`` is the energy
above with ``c4 = c2 = k_t l^2 / 4`` (``psi_i + psi_j = -2 delta_t / l``). It is the pair-wise
contact of a cohesive DEM (docs/beam-particle.md, "Pair-wise bonds").

``linear=True`` takes the chord at its reference direction (``e = n . u_ij``,
``beta = m . u_ij / l``): the small-displacement frame element. ``linear=False`` is the
co-rotational (geometrically exact) energy: ``e = |x_ij| - l``, ``beta`` the exact angle of the
chord, so a rigid motion of any size stores nothing.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..errors import SceneError
from ..keys import Key
from .assembly import scatter
from .base import MECHANICAL, STIFFNESS_SCALING, ElementModel, scaled


def cowper(poisson: float) -> float:
    """Shear coefficient of a rectangular section (Cowper 1966)."""
    return (10.0 + 10.0 * poisson) / (12.0 + 11.0 * poisson)


def shear_parameter(ratio: float, poisson: float, theory: str) -> float:
    """``Phi = 12 E I / (k_c G A l^2) = 2 (1 + nu) C_r^2 / k_c`` (0 for Euler-Bernoulli and
    for pair bonds, which have no bending to compare the shear with)."""
    if theory in ("euler-bernoulli", "pair"):
        return 0.0
    return 2.0 * (1.0 + poisson) * ratio * ratio / cowper(poisson)


@njit(cache=True, inline="always")
def _wrap(a):
    return a - 2.0 * np.pi * np.floor((a + np.pi) / (2.0 * np.pi))


@njit(cache=True)
def _local(X, Y, q, ka, c4, c2, ecc, linear, g):
    """Energy of one beam and its gradient ``g`` (6: u_i, v_i, phi_i, u_j, v_j, phi_j) for
    the reference chord ``(X, Y)`` and the end dofs ``q``. Returns (energy, N, M_i, M_j, l).
    ``ecc``: the axial spring's offset from the chord (a facet's midpoint, lem.elements.facet;
    0 for a beam): its extension is ``e - ecc (phi_j - phi_i)``."""
    l0 = np.sqrt(X * X + Y * Y)
    dx = q[3] - q[0]
    dy = q[4] - q[1]
    if linear:
        length = l0
        nx = X / l0
        ny = Y / l0
        ext = nx * dx + ny * dy
        beta = (-ny * dx + nx * dy) / l0
    else:
        rx = X + dx
        ry = Y + dy
        length = np.sqrt(rx * rx + ry * ry)
        nx = rx / length
        ny = ry / length
        ext = length - l0
        beta = math.atan2(X * ry - Y * rx, X * rx + Y * ry)
    psi_i = q[2] - beta
    psi_j = q[5] - beta
    if not linear:  # the chord's angle is known modulo 2 pi; the linear model is linear
        psi_i = _wrap(psi_i)
        psi_j = _wrap(psi_j)
    if ecc != 0.0:
        ext = ext - ecc * (q[5] - q[2])
    axial = ka * ext
    m_i = c4 * psi_i + c2 * psi_j
    m_j = c2 * psi_i + c4 * psi_j
    if ecc != 0.0:  # the offset axial force's couple
        m_i += axial * ecc
        m_j -= axial * ecc
    shear = (m_i + m_j) / length
    # d beta / d x_j = m / l with m = (-ny, nx) (exact); the same at the reference (linear)
    gx = axial * nx + shear * ny
    gy = axial * ny - shear * nx
    g[0] = -gx
    g[1] = -gy
    g[2] = m_i
    g[3] = gx
    g[4] = gy
    g[5] = m_j
    energy = 0.5 * ka * ext * ext + 0.5 * (c4 * (psi_i * psi_i + psi_j * psi_j)
                                           + 2.0 * c2 * psi_i * psi_j)
    return energy, axial, m_i, m_j, length


@njit(cache=True)
def energy_gradient(pos, u, node_i, node_j, ka, c4, c2, ecc, linear, grad):
    grad[:, :] = 0.0
    q = np.empty(6)
    g = np.empty(6)
    energy = 0.0
    for e in range(node_i.size):
        if ka[e] == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        for c in range(3):
            q[c] = u[i, c]
            q[3 + c] = u[j, c]
        en, _, _, _, _ = _local(pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1], q, ka[e], c4[e],
                                c2[e], ecc[e], linear, g)
        energy += en
        for c in range(3):
            grad[i, c] += g[c]
            grad[j, c] += g[3 + c]
    return energy


@njit(cache=True)
def element_forces(pos, u, node_i, node_j, ka, c4, c2, ecc, linear, out):
    """Axial force (tension positive), shear force ``(M_i + M_j) / l``, end moments."""
    q = np.empty(6)
    g = np.empty(6)
    for e in range(node_i.size):
        for c in range(4):
            out[e, c] = 0.0
        if ka[e] == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        for c in range(3):
            q[c] = u[i, c]
            q[3 + c] = u[j, c]
        _, axial, m_i, m_j, length = _local(pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1], q,
                                            ka[e], c4[e], c2[e], ecc[e], linear, g)
        out[e, 0] = axial
        out[e, 1] = (m_i + m_j) / length
        out[e, 2] = m_i
        out[e, 3] = m_j


@njit(cache=True)
def assemble(pos, u, node_i, node_j, ka, c4, c2, ecc, linear, tangent, spacing, node_ptr,
             s_ii, s_ij, s_ji, s_jj, data):
    """Element blocks into the full CSR ``data``. Small-displacement stiffness in closed form
    (``K = k_a de de^T + c4 (dpi dpi^T + dpj dpj^T) + c2 (dpi dpj^T + dpj dpi^T)`` with the
    gradients of e, psi_i, psi_j); with ``tangent``, the Hessian of the energy at ``u`` by
    central differences of the exact gradient (step 1e-6 a; error ~1e-10 of k_a)."""
    block = np.empty((6, 6))
    q = np.empty(6)
    gp = np.empty(6)
    gm = np.empty(6)
    de = np.empty(6)
    dpi = np.empty(6)
    dpj = np.empty(6)
    for e in range(node_i.size):
        if ka[e] == 0.0:
            continue
        i = node_i[e]
        j = node_j[e]
        X = pos[j, 0] - pos[i, 0]
        Y = pos[j, 1] - pos[i, 1]
        if tangent:
            for c in range(3):
                q[c] = u[i, c]
                q[3 + c] = u[j, c]
            for b in range(6):
                h = 1e-6 * (spacing if b % 3 != 2 else 1.0)
                keep = q[b]
                q[b] = keep + h
                _local(X, Y, q, ka[e], c4[e], c2[e], ecc[e], linear, gp)
                q[b] = keep - h
                _local(X, Y, q, ka[e], c4[e], c2[e], ecc[e], linear, gm)
                q[b] = keep
                for a in range(6):
                    block[a, b] = (gp[a] - gm[a]) / (2.0 * h)
            for a in range(6):  # symmetrise the round-off
                for b in range(a + 1, 6):
                    s = 0.5 * (block[a, b] + block[b, a])
                    block[a, b] = s
                    block[b, a] = s
        else:
            l0 = np.sqrt(X * X + Y * Y)
            nx = X / l0
            ny = Y / l0
            mx = -ny / l0
            my = nx / l0
            de[:] = (-nx, -ny, ecc[e], nx, ny, -ecc[e])  # the offset spring's extension
            dpi[:] = (mx, my, 1.0, -mx, -my, 0.0)
            dpj[:] = (mx, my, 0.0, -mx, -my, 1.0)
            for a in range(6):
                for b in range(6):
                    block[a, b] = (ka[e] * de[a] * de[b]
                                   + c4[e] * (dpi[a] * dpi[b] + dpj[a] * dpj[b])
                                   + c2[e] * (dpi[a] * dpj[b] + dpj[a] * dpi[b]))
        scatter(data, node_ptr, 3, i, j, s_ii[e], s_ij[e], s_ji[e], s_jj[e], block)


# Rotational inertia per node for the dynamic method: that of a uniform disc of the area of a
# lattice node's cell (sqrt(3)/2 a^2), unit mass: J = R^2 / 2 = sqrt(3) a^2 / (4 pi). It sets
# the rotations' time scale only; the state at rest does not depend on it.
ROTATIONAL_INERTIA = np.sqrt(3.0) / (4.0 * np.pi)


class BeamModel(ElementModel):
    """Elastic-brittle beams of modulus E_b and section ratio C_r (eq. 20)."""

    family = "beam"
    help = "beam (sec. 3.2, 3 dofs: u_x, u_y, rotation)"
    dofs = 3
    length_dofs = 2
    keys = {
        "modulus": Key("float", 1.0, "beam Young modulus E_b (force/length^2), eq. 7-9", low=0,
                       low_open=True, unit="force / length^2", per_phase=True),
        "ratio": Key("float", 0.3, "beam section ratio C_r = b / l (square section b = C_r l, "
                     "A = b^2, I = b^4 / 12), eq. 20", low=0, high=1, low_open=True),
        "theory": Key("choice", "timoshenko", "beam theory: euler-bernoulli, or timoshenko "
                      "(shear deformation, Cowper's k_c = (10 + 10 nu) / (12 + 11 nu)), eq. 18; "
                      "pair: no bending, a normal spring E_b A / l and a tangential spring "
                      "k_c G_b A / l at the midpoint (a cohesive DEM contact)",
                      choices=("euler-bernoulli", "timoshenko", "pair")),
        "poisson": Key("float", 0.2, "beam material Poisson ratio nu_b (G = E_b / (2 (1 + "
                       "nu_b)), Timoshenko only)", low=0, high=0.5),
        # one definition for both families (the union table takes one): springs' stiffness,
        # beams' modulus E_b
        "stiffness_scaling": STIFFNESS_SCALING,
    }
    property_key = "modulus"
    threshold_units = "force"
    default_criterion = "axial"
    quantities = MECHANICAL
    node_variables = (("ux", "length", "x displacement at the last step"),
                      ("uy", "length", "y displacement at the last step"),
                      ("rotation", "rad", "node rotation at the last step (counter-clockwise)"))
    force_variables = (
        ("axial_force", "force", "beam axial force N at the last step (tension positive)"),
        ("shear_force", "force", "beam shear force V = (M_i + M_j) / l at the last step"),
        ("moment_i", "force length", "moment dU/dphi_i the node_i end carries (ccw positive)"),
        ("moment_j", "force length", "moment dU/dphi_j the node_j end carries (ccw positive)"))

    def __init__(self, network, modulus: np.ndarray, ratio: float, shear: float,
                 threshold: np.ndarray, linear: bool, residual: float = 0.0,
                 criterion: str | None = None, tangential: float | None = None,
                 **criterion_keys):
        """``shear`` is Phi (shear_parameter); ``tangential`` (pair bonds) is k_t / k_a =
        k_c G / E: no bending, c4 = c2 = k_t l^2 / 4 (module docstring)."""
        length = network.lengths
        b = ratio * length
        area = b * b
        inertia = b ** 4 / 12.0
        self.modulus = np.asarray(modulus, dtype=float) * np.ones(length.size)
        self.axial_stiffness = self.modulus * area / length
        if tangential is None:
            bend = self.modulus * inertia / (length * (1.0 + shear))
            # full-strength bending blocks M = [[c4, c2], [c2, c4]] psi (module docstring)
            self.c4 = bend * (4.0 + shear)
            self.c2 = bend * (2.0 - shear)
        else:
            self.c4 = self.c2 = tangential * self.axial_stiffness * length ** 2 / 4.0
        self.ratio = ratio
        self.shear = shear
        self.eccentricity = np.zeros(length.size)  # the axial spring on the chord
        super().__init__(network, threshold, linear, residual, criterion, **criterion_keys)

    @classmethod
    def check_scene(cls, element) -> None:
        if element.theory == "pair" and element.criterion == "beam-particle":
            raise SceneError("scene key 'element.criterion': beam-particle with element.theory "
                             "pair; allowed: axial, absolute, combined (eq. 30 reads end "
                             "rotations from moments, and a pair bond carries none)")

    @classmethod
    def scene_arguments(cls, element, network, value):
        value = scaled(element.stiffness_scaling, network, value, section=True)
        pair = element.theory == "pair"  # k_t / k_a = k_c G / E
        return {"modulus": value, "ratio": element.ratio,
                "shear": shear_parameter(element.ratio, element.poisson, element.theory),
                "tangential": (cowper(element.poisson) / (2.0 * (1.0 + element.poisson))
                               if pair else None)}

    @classmethod
    def scene_stiffness(cls, element, spacing):
        """``E_b A / l = E_b C_r^2 a`` at ``l = a`` (eq. 20-21)."""
        return element.modulus * element.ratio ** 2 * spacing

    @property
    def property_values(self):
        return self.modulus

    @property
    def axial(self):
        return self.axial_stiffness

    def section_width(self):
        return self.ratio * self.network.lengths

    def _update(self, elements=None):
        w = self.weights
        if elements is None:
            self._ka = w * self.axial_stiffness
            self._c4 = w * self.c4
            self._c2 = w * self.c2
        else:
            self._ka[elements] = w[elements] * self.axial_stiffness[elements]
            self._c4[elements] = w[elements] * self.c4[elements]
            self._c2[elements] = w[elements] * self.c2[elements]

    def element_stiffness(self, elements):
        """The closed form of :func:`assemble`: ``k_a de de^T + c4 (dpi dpi^T + dpj dpj^T)
        + c2 (dpi dpj^T + dpj dpi^T)`` (eq. 20)."""
        X, Y = (self.positions[self.node_j[elements]] - self.positions[self.node_i[elements]]).T
        l0 = np.hypot(X, Y)
        nx, ny = X / l0, Y / l0
        mx, my = -ny / l0, nx / l0
        zero, one = np.zeros_like(l0), np.ones_like(l0)
        ecc = self.eccentricity[elements]  # the offset spring's extension (facets)
        de = np.stack([-nx, -ny, ecc, nx, ny, -ecc], axis=1)
        dpi = np.stack([mx, my, one, -mx, -my, zero], axis=1)
        dpj = np.stack([mx, my, zero, -mx, -my, one], axis=1)

        def outer(a, b):
            return a[:, :, None] * b[:, None, :]

        ka = self.axial_stiffness[elements, None, None]
        c4 = self.c4[elements, None, None]
        c2 = self.c2[elements, None, None]
        return (ka * outer(de, de) + c4 * (outer(dpi, dpi) + outer(dpj, dpj))
                + c2 * (outer(dpi, dpj) + outer(dpj, dpi)))

    def energy_gradient(self, u, grad):
        return energy_gradient(self.positions, u, self.node_i, self.node_j, self._ka, self._c4,
                               self._c2, self.eccentricity, self.linear, grad)

    def line_derivatives(self, u, direction, t):
        """phi'(t) = grad . d exactly; phi''(t) by a central difference of it (exact for the
        linear model up to round-off)."""
        h = 1e-6 * (1.0 + abs(t))
        g = np.empty_like(u)

        def slope(s):
            self.energy_gradient(u + s * direction, g)
            return float(np.vdot(g, direction))

        d1 = slope(t)
        d2 = (slope(t + h) - slope(t - h)) / (2.0 * h)
        return d1, d2

    def forces(self, u):
        out = np.empty((self.node_i.size, 4))
        element_forces(self.positions, u, self.node_i, self.node_j, self._ka, self._c4, self._c2,
                       self.eccentricity, self.linear, out)
        return out

    def assemble(self, data):
        p = self.pattern
        assemble(self.positions, np.zeros((self.n_nodes, 3)), self.node_i, self.node_j,
                 self._ka, self._c4, self._c2, self.eccentricity, True, False,
                 self.network.spacing, p.node_ptr, p.slot_ii, p.slot_ij, p.slot_ji, p.slot_jj,
                 data)

    def assemble_tangent(self, u, data):
        p = self.pattern
        assemble(self.positions, u, self.node_i, self.node_j, self._ka, self._c4, self._c2,
                 self.eccentricity, self.linear, True, self.network.spacing, p.node_ptr,
                 p.slot_ii, p.slot_ij, p.slot_ji, p.slot_jj, data)

    def load_measure(self, u):
        f = self.forces(u)
        return (np.abs(f[:, 0]) + np.abs(f[:, 1])
                + (np.abs(f[:, 2]) + np.abs(f[:, 3])) / self.network.lengths)

    def residual_weights(self):
        w = np.ones((self.n_nodes, 3))
        w[:, 2] = 1.0 / self.network.spacing  # a moment over a length is a force
        return w.reshape(-1)

    def masses(self):
        m = np.ones((self.n_nodes, 3))
        m[:, 2] = ROTATIONAL_INERTIA * self.network.spacing ** 2
        return m.reshape(-1)
