"""Beams (sec. 3.2, 4.2) against independent values: the cantilever's closed forms (Euler-
Bernoulli and Timoshenko), frame indifference of the co-rotational energy, gradients and
tangents against finite differences, the lattice's E and nu against eq. 10 and the corrected
eq. 11, and the printed eq. 8-9, 11, 22-23 against the frame element (docs/paper-notes.md)."""

import numpy as np
import pytest

from lem import run_scene, simulate
from lem.elements.beam import BeamModel, cowper, shear_parameter
from lem.geometry.lattice import build_lattice
from lem.geometry.network import Network

E_B, NU = 2.5, 0.2


def two_nodes(length=1.7, angle=0.0):
    pos = np.array([[0.0, 0.0], [length * np.cos(angle), length * np.sin(angle)]])
    one = np.array([0])
    return Network(pos, one, one + 1, one.copy(), 1, (length, length), length,
                   {"x": (one, one + 1), "y": (one, one + 1)})


def beam(net, ratio, theory, linear=True, bending=None, threshold=None):
    phi = shear_parameter(ratio, NU, theory)
    t = np.full(net.n_elements, np.inf if threshold is None else threshold)
    if bending is None:
        return BeamModel(net, E_B, ratio, phi, t, linear)
    return BeamModel(net, E_B, ratio, phi, t, linear, criterion="combined",
                     bending_factor=bending)


def cantilever(model, load):
    """Node 0 clamped; ``load`` (F_x, F_y, M) at node 1: its displacement and rotation."""
    K = model.full_stiffness().toarray()
    free = np.arange(3, 6)
    return np.linalg.solve(K[np.ix_(free, free)], load)


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("ratio", [0.1, 0.5])
def test_cantilever_against_closed_forms(theory, ratio):
    length, P, M = 1.7, 0.3, 0.2
    model = beam(two_nodes(length), ratio, theory)
    b = ratio * length
    A, I = b * b, b ** 4 / 12
    G = E_B / (2 * (1 + NU))
    shear = P * length / (cowper(NU) * G * A) if theory == "timoshenko" else 0.0
    ux, uy, rot = cantilever(model, [0.0, P, 0.0])
    assert uy == pytest.approx(P * length ** 3 / (3 * E_B * I) + shear, rel=1e-12)
    assert rot == pytest.approx(P * length ** 2 / (2 * E_B * I), rel=1e-12)  # shear adds none
    assert ux == pytest.approx(0.0, abs=1e-15)
    ux, uy, rot = cantilever(model, [P, 0.0, M])
    assert ux == pytest.approx(P * length / (E_B * A), rel=1e-12)
    assert rot == pytest.approx(M * length / (E_B * I), rel=1e-12)
    assert uy == pytest.approx(M * length ** 2 / (2 * E_B * I), rel=1e-12)


def test_cowper_and_shear_parameter():
    assert cowper(0.0) == pytest.approx(10 / 12)
    assert cowper(0.5) == pytest.approx(15 / 17.5)
    # Phi = 12 E I / (k_c G A l^2) with b = C_r l
    b, length = 0.3 * 2.0, 2.0
    A, I, G = b * b, b ** 4 / 12, E_B / (2 * (1 + NU))
    assert shear_parameter(0.3, NU, "timoshenko") == pytest.approx(
        12 * E_B * I / (cowper(NU) * G * A * length ** 2))
    assert shear_parameter(0.3, NU, "euler-bernoulli") == 0.0


def rigid(pos, theta, shift):
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s], [s, c]])
    u = np.zeros((pos.shape[0], 3))
    u[:, :2] = pos @ R.T + shift - pos
    u[:, 2] = theta
    return u


def disordered(linear, theory="timoshenko"):
    net = build_lattice(6, 5, 1.0, 0.3, 0.1, (), 4)
    return beam(net, 0.3, theory, linear)


def test_rigid_motions_store_nothing():
    """The co-rotational energy is frame indifferent at any rotation (here 1.2 rad and a
    full turn past pi); the linear energy at first order (an infinitesimal rotation)."""
    exact = disordered(False)
    g = np.empty((exact.n_nodes, 3))
    for theta in (1.2, -2.9, 3.1):
        u = rigid(exact.positions, theta, np.array([0.4, -1.1]))
        assert exact.energy_gradient(u, g) < 1e-24
        assert np.abs(g).max() < 1e-12
    lin = disordered(True)
    pos = lin.positions
    u = np.zeros((pos.shape[0], 3))
    u[:, 0], u[:, 1], u[:, 2] = -1e-3 * pos[:, 1] + 0.2, 1e-3 * pos[:, 0], 1e-3
    assert lin.energy_gradient(u, g) < 1e-24 and np.abs(g).max() < 1e-12


@pytest.mark.parametrize("linear", [False, True])
def test_gradient_and_tangent_match_finite_differences(linear, rng):
    model = disordered(linear)
    u = 0.05 * rng.standard_normal((model.n_nodes, 3))
    g = np.empty_like(u)
    model.energy_gradient(u, g)
    n = model.n_dofs
    h = 1e-6
    fd = np.empty(n)
    H = np.empty((n, n))
    gp, gm = np.empty_like(u), np.empty_like(u)
    for q in range(n):
        e = np.zeros(n)
        e[q] = h
        up, um = u + e.reshape(u.shape), u - e.reshape(u.shape)
        fd[q] = (model.energy_gradient(up, gp) - model.energy_gradient(um, gm)) / (2 * h)
        H[:, q] = (gp - gm).reshape(-1) / (2 * h)
    assert np.allclose(g.reshape(-1), fd, rtol=1e-6, atol=1e-9)
    T = model.tangent_matrix(u, np.arange(n)).toarray()
    assert np.allclose(T, T.T)
    assert np.abs(T - H).max() < 1e-6 * np.abs(H).max()
    K = model.full_stiffness().toarray()
    if linear:
        assert np.allclose(K, H, atol=1e-6 * np.abs(K).max())
    else:  # the small-displacement stiffness is the exact tangent at rest
        T0 = model.tangent_matrix(np.zeros_like(u), np.arange(n)).toarray()
        assert np.allclose(K, T0, atol=1e-6 * np.abs(K).max())
    d = rng.standard_normal(u.shape)
    t, hh = 0.02, 1e-5
    d1, d2 = model.line_derivatives(u, d, t)

    def phi(s):
        return model.energy_gradient(u + s * d, np.empty_like(u))

    assert d1 == pytest.approx((phi(t + hh) - phi(t - hh)) / (2 * hh), rel=1e-6)
    assert d2 == pytest.approx((phi(t + hh) - 2 * phi(t) + phi(t - hh)) / hh ** 2, rel=1e-4)


def test_forces_are_the_end_actions():
    """Axial force, shear (M_i + M_j) / l and end moments of one beam, against the frame
    element's end forces K d (small-displacement model)."""
    model = beam(two_nodes(1.3, 0.4), 0.3, "timoshenko")
    u = np.array([[0.01, -0.02, 0.03], [0.015, 0.01, -0.02]])
    K = model.full_stiffness().toarray()
    end = K @ u.reshape(-1)  # force and moment the beam needs at each end
    n = np.array([np.cos(0.4), np.sin(0.4)])
    m = np.array([-n[1], n[0]])
    N, V, Mi, Mj = model.forces(u)[0]
    assert end[3:5] @ n == pytest.approx(N, rel=1e-12)
    assert end[2] == pytest.approx(Mi, rel=1e-12) and end[5] == pytest.approx(Mj, rel=1e-12)
    assert -end[3:5] @ m == pytest.approx(V, rel=1e-12)
    assert V == pytest.approx((Mi + Mj) / 1.3, rel=1e-12)


def expected_moduli(ratio, theory):
    """Eq. 10 (k_eff, mu_eff) with 12 I / (A l^2) = C_r^2, divided by 1 + Phi for Timoshenko,
    and the corrected eq. 11 (no trailing - 1); 2D Young modulus 4 k mu / (k + mu)."""
    r = ratio ** 2 / (1 + shear_parameter(ratio, NU, theory))
    ka = E_B * ratio ** 2  # E A / l with A = C_r^2 l^2
    k, mu = np.sqrt(3) / 2 * ka, np.sqrt(3) / 4 * ka * (1 + r)
    return 4 * k * mu / (k + mu), (1 - r) / (3 + r)


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("ratio", [0.1, 0.3, 0.5])
def test_lattice_moduli_follow_eq10_and_corrected_eq11(scene, ratio, theory):
    """Richardson extrapolation of N = 20 and 40 (the edge effect is O(1/N)) within 1 %."""
    E, nu = [], []
    for n in (20, 40):
        ds = run_scene(scene(f"lattice.nx={n}", f"lattice.ny={n}", "element.type=beam",
                             f"element.modulus={E_B}", f"element.ratio={ratio}",
                             f"element.theory={theory}", f"element.poisson={NU}",
                             "element.threshold=.inf", "loading.steps=1",
                             "loading.max_strain=1e-4", "solver.method=linear"))
        E.append(float(ds.young_modulus))
        nu.append(float(ds.poisson_ratio))
    E_exp, nu_exp = expected_moduli(ratio, theory)
    assert 2 * E[1] - E[0] == pytest.approx(E_exp, rel=0.01)
    assert 2 * nu[1] - nu[0] == pytest.approx(nu_exp, rel=0.01)
    # the printed eq. 11, with its trailing - 1, is negative: far from what the lattice does
    assert nu_exp - 1 < 0 < nu[1]


def test_exact_and_linear_beams_agree_at_small_strain(scene):
    args = ["lattice.nx=12", "lattice.ny=12", "lattice.alpha=0.3", "element.type=beam",
            "element.threshold=.inf", "loading.steps=2", "loading.max_strain=2e-5"]
    lin = run_scene(scene(*args, "solver.method=linear"))
    cg = run_scene(scene(*args, "solver.method=cg", "solver.tol=1e-10"))
    dyn = run_scene(scene(*args, "solver.method=dynamic", "solver.tol=1e-8"))
    for ds in (cg, dyn):
        assert ds.attrs["converged"] == 1
        assert float(ds.young_modulus) == pytest.approx(float(lin.young_modulus), rel=1e-4)
        assert float(ds.poisson_ratio) == pytest.approx(float(lin.poisson_ratio), rel=1e-3)
        scale = np.abs(lin.rotation).max()
        assert np.abs(ds.rotation - lin.rotation).max() < 2e-3 * scale


@pytest.mark.parametrize("grips", ["frictionless", "clamped"])
def test_clamped_grips_fix_rotations_and_frictionless_leave_them(scene, grips):
    ds = run_scene(scene("lattice.nx=10", "lattice.ny=10", "lattice.alpha=0.3",
                         "element.type=beam", "element.threshold=.inf", "loading.steps=1",
                         "loading.max_strain=1e-3", "solver.method=linear",
                         f"loading.grips={grips}"))
    y = ds.y.values
    grip = (y < y.min() + 0.5) | (y > y.max() - 0.5)
    rot = np.abs(ds.rotation.values[grip])
    if grips == "clamped":
        assert rot.max() == 0.0
    else:
        assert rot.max() > 1e-3 * 1e-3  # rotations of the order of the strain


def test_combined_criterion_is_the_end_fibre_stress():
    """Index of the combined criterion: (N / A + alpha_b max|M| / W) / (F_c / A), W = b^3/6."""
    length, ratio, alpha_b, F_c = 1.3, 0.3, 0.7, 0.01
    model = beam(two_nodes(length), ratio, "euler-bernoulli", bending=alpha_b, threshold=F_c)
    u = np.array([[0.0, 0.0, 0.0], [0.002, 0.001, -0.004]])
    N, _, Mi, Mj = model.forces(u)[0]
    b = ratio * length
    A, W = b * b, b ** 3 / 6
    stress = N / A + alpha_b * max(abs(Mi), abs(Mj)) / W
    assert model.failure_index(u)[0] == pytest.approx(stress / (F_c / A), rel=1e-12)
    axial = beam(two_nodes(length), ratio, "euler-bernoulli", threshold=F_c)
    assert axial.failure_index(u)[0] == pytest.approx(N / F_c, rel=1e-12)
    # degree 1 in the load: the event method's load factor is 1 / index
    assert model.load_factors(u)[0] == pytest.approx(1 / model.failure_index(u)[0])
    assert model.failure_index(3 * u)[0] == pytest.approx(3 * model.failure_index(u)[0])


@pytest.mark.parametrize("criterion", ["axial", "combined"])
def test_event_and_fine_steps_break_beams_alike(scene, criterion):
    args = ["lattice.nx=12", "lattice.ny=12", "lattice.alpha=0.3", "element.type=beam",
            "element.ratio=0.3", "element.threshold=0.001", f"element.criterion={criterion}",
            "loading.max_strain=0.03", "failure.rule=most-critical", "solver.tol=1e-9"]
    ev = simulate(scene(*args, "solver.method=event"))
    st = simulate(scene(*args, "solver.method=linear", "loading.steps=3000"))
    assert all(ev.history.converged) and all(st.history.converged)
    assert len(ev.breaks.element) >= 10
    sig_ev = np.nanmax(np.abs(ev.history.elastic_stress))
    sig_st = np.nanmax(np.abs(st.history.elastic_stress))
    assert sig_st == pytest.approx(sig_ev, rel=2e-3)  # within a step of 1e-5 at eps_Y ~ 1e-2
    assert np.array_equal(st.breaks.element[:10], ev.breaks.element[:10])  # same breaks, in order


def frame_energy(model, d):
    return 0.5 * d @ model.full_stiffness().toarray() @ d


def test_printed_beam_equations_against_the_frame_element():
    """What docs/paper-notes.md says of eq. 8, 9, 22 and 23, checked on one beam along x
    (U = U_i - U_j etc. in the paper's notation; here d = [u_i, v_i, psi_i, u_j, v_j, psi_j])."""
    length, ratio = 1.0, 0.3
    model = beam(two_nodes(length), ratio, "euler-bernoulli")
    b = ratio * length
    I = b ** 4 / 12
    EI = E_B * I

    def printed_q(d):  # eq. 8 as printed
        return 12 * EI / length ** 3 * (d[1] - d[4]) - 6 * EI / length ** 2 * (d[2] - d[5])

    def printed_m(d):  # eq. 9 as printed
        return 6 * EI / length ** 2 * (d[1] - d[4]) - 4 * EI / length * (d[2] - d[5] / 2)

    # a rigid rotation by psi: v_j - v_i = l psi, both ends rotate by psi; it must load nothing
    psi = 1e-3
    rot = np.array([0, 0, psi, 0, length * psi, psi])
    assert frame_energy(model, rot) < 1e-20
    assert abs(printed_q(rot)) > 1e-3 * EI  # the printed eq. 8 loads a rigid rotation
    assert abs(printed_m(rot)) > 1e-3 * EI  # and so does eq. 9
    # corrected: Q = 12EI/l^3 (v_i - v_j) + 6EI/l^2 (psi_i + psi_j), M_i = 6EI/l^2 (v_i - v_j)
    # + EI/l (4 psi_i + 2 psi_j): the frame element's end actions (sign of a force on end i)
    K = model.full_stiffness().toarray()
    rng = np.random.default_rng(0)
    d = 1e-3 * rng.standard_normal(6)
    end = K @ d
    q = 12 * EI / length ** 3 * (d[1] - d[4]) + 6 * EI / length ** 2 * (d[2] + d[5])
    m_i = 6 * EI / length ** 2 * (d[1] - d[4]) + EI / length * (4 * d[2] + 2 * d[5])
    assert end[1] == pytest.approx(q, rel=1e-12)
    assert end[2] == pytest.approx(m_i, rel=1e-12)
    # the convention under which the printed eq. 8-9 are right: the two end rotations measured
    # in opposite senses (Psi_i clockwise, Psi_j counter-clockwise, as a figure with arrows at
    # both ends would draw them): with Psi_i = -psi_i, Psi_j = psi_j they are K d exactly
    opposite = d * np.array([1, 1, -1, 1, 1, 1])
    assert printed_q(opposite) == pytest.approx(end[1], rel=1e-12)
    assert printed_m(opposite) == pytest.approx(end[2], rel=1e-12)
    assert abs(printed_q(rot * np.array([1, 1, -1, 1, 1, 1]))) < 1e-15 * EI
    # eq. 23 as printed, U_M = E C_r^4 l^3 / 6 (3 dh / l - 2 dpsi_2)^2, is one square (rank
    # 1): it misses a bending mode the frame element resists, dh = 0 and psi_i = psi_j / 2:

    def printed_um(d):
        dh, dpsi2 = d[1] - d[4], d[2] - d[5] / 2
        return E_B * ratio ** 4 * length ** 3 / 6 * (3 * dh / length - 2 * dpsi2) ** 2

    def printed_uq(d):
        dh, dpsi = d[1] - d[4], d[2] - d[5]
        return (12 + 11 * NU) * E_B * ratio ** 6 * length ** 3 / 40 * (
            2 * dh / length - dpsi) ** 2

    free_mode = np.array([0, 0, 0.5e-3, 0, 0, 1e-3])
    assert printed_um(free_mode) == pytest.approx(0.0, abs=1e-30)
    assert frame_energy(model, free_mode) > 1e-8 * EI
    # eq. 22 adds stiffness: any bending energy plus U_Q >= 0 is stiffer than without it,
    # whereas shear deformation (Timoshenko) makes a beam softer. Tip load on a cantilever:
    # Euler-Bernoulli frame energy plus the printed U_Q deflects less than Euler-Bernoulli,
    # Timoshenko more (PL^3/3EI + PL/(k_c G A))
    timo = beam(two_nodes(length), ratio, "timoshenko")
    P = 1e-3
    eb_tip = cantilever(model, [0, P, 0])[1]
    timo_tip = cantilever(timo, [0, P, 0])[1]
    free = [4, 5]  # v_j, psi_j (node i clamped)
    H = model.full_stiffness().toarray()[np.ix_(free, free)]
    h = 1e-4
    for a in range(2):
        for c in range(2):
            def uq(x, y):
                d = np.zeros(6)
                d[4], d[5] = x, y
                return printed_uq(d)
            e_a, e_c = np.eye(2)[a] * h, np.eye(2)[c] * h
            H[a, c] += (uq(*(e_a + e_c)) - uq(*(e_a - e_c)) - uq(*(-e_a + e_c))
                        + uq(*(-e_a - e_c))) / (4 * h * h)
    with_uq = np.linalg.solve(H, [P, 0])[0]
    assert with_uq < eb_tip < timo_tip
    # and the printed pair eq. 22 + 23 alone, with eq. 23's free mode, is 4.7x too soft
    # (docs/paper-notes.md: 0.92 against 0.198 for these values)
    Hp = np.zeros((2, 2))
    for a in range(2):
        for c in range(2):
            def up(x, y):
                d = np.zeros(6)
                d[4], d[5] = x, y
                return printed_uq(d) + printed_um(d)
            e_a, e_c = np.eye(2)[a] * h, np.eye(2)[c] * h
            Hp[a, c] = (up(*(e_a + e_c)) - up(*(e_a - e_c)) - up(*(-e_a + e_c))
                        + up(*(-e_a - e_c))) / (4 * h * h)
    printed_tip = np.linalg.solve(Hp, [P, 0])[0]
    assert printed_tip / eb_tip == pytest.approx(4.66, rel=0.01)
