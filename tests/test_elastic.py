"""Effective moduli of the regular lattice against the closed form (docs/derivations.md).

For springs k on a triangular lattice of spacing a: Lame lambda = mu = sqrt(3) k / 4, so the 2D
bulk modulus is K = sqrt(3)/2 k (the value of eq. 5), the Young modulus E = 2 k / sqrt(3) and
nu = 1/3. The free lateral edges make a boundary layer: E(N) -> E with an O(1/N) error.
"""

import numpy as np
import pytest

from lem import run_scene

E_EXACT = 2.0 / np.sqrt(3.0)


def elastic(scene, n, method, *more):
    return run_scene(scene(f"lattice.nx={n}", f"lattice.ny={n}", "element.threshold=.inf",
                           "loading.steps=1", "loading.max_strain=1.0e-6",
                           f"solver.method={method}", *more))


def test_young_modulus_converges_to_2k_over_sqrt3_not_sqrt3_over_2(scene):
    sizes = np.array([20, 40, 80, 160])
    E = np.array([float(elastic(scene, n, "linear").young_modulus) for n in sizes])
    err = E_EXACT - E
    assert np.all(err > 0) and np.all(np.diff(err) < 0)
    slope = np.polyfit(np.log(sizes), np.log(err), 1)[0]
    assert -1.15 < slope < -0.95  # first-order boundary layer
    # Richardson extrapolation of the O(1/N) error
    e_inf = 2 * E[-1] - E[-2]
    assert abs(e_inf - E_EXACT) < 2e-4 * E_EXACT
    assert abs(e_inf - np.sqrt(3) / 2) > 0.25  # eq. 5's value is the bulk modulus, not E


def test_poisson_ratio_tends_to_one_third(scene):
    nu = [float(elastic(scene, n, "linear").poisson_ratio) for n in (40, 80, 160)]
    err = np.abs(np.array(nu) - 1 / 3)
    assert np.all(np.diff(err) < 0)
    assert 2 * nu[-1] - nu[-2] == pytest.approx(1 / 3, abs=1e-3)


def test_bulk_and_shear_moduli_from_homogeneous_strains():
    """K = sqrt(3)/2 k and mu = sqrt(3)/4 k (eq. 5): energy density of affine strains (exact
    equilibria of the regular lattice), from the element forces the code computes: one bond per
    axis and node, one node per cell of area sqrt(3)/2 a^2."""
    from lem.geometry.lattice import build_lattice
    from lem.elements import SpringModel

    lat = build_lattice(12, 12, 1.0, 0.0, 0.0, (), 1)
    model = SpringModel(lat, np.ones(lat.n_elements), np.full(lat.n_elements, np.inf),
                        linear=True)
    eps = 1e-3
    cell = np.sqrt(3) / 2
    for strain, expected in ((np.diag([eps, eps]), np.sqrt(3) / 2),
                             (np.array([[0, eps], [eps, 0]]), np.sqrt(3) / 4)):
        f = model.forces(lat.positions @ strain.T)
        axis = lat.labels["axis"]
        W = sum(np.mean(f[axis == d, 0] ** 2 / 2) for d in range(3)) / cell
        # W = K/2 (tr e)^2 = 2 K eps^2 for e = eps I; W = mu e:e = 2 mu eps^2 for pure shear
        assert W / (2 * eps**2) == pytest.approx(expected, rel=1e-12)


def test_loading_along_x_gives_the_same_modulus(scene):
    """Isotropy of the triangular lattice: E along x converges to the same limit."""
    E = [float(elastic(scene, n, "linear", "loading.axis=x").young_modulus) for n in (80, 160)]
    assert 2 * E[1] - E[0] == pytest.approx(E_EXACT, rel=2e-3)


def test_compression_gives_the_same_small_strain_modulus(scene):
    t = elastic(scene, 30, "cg")
    c = elastic(scene, 30, "cg", "loading.mode=compression")
    assert float(c.young_modulus) == pytest.approx(float(t.young_modulus), rel=1e-5)
    assert float(c.stress[-1]) < 0 < float(t.stress[-1])


def test_poisson_fit_uses_only_nodes_that_carry_load(scene):
    """Near rigidity percolation many nodes carry nothing: dangling ones are held where they
    are (u = 0) and floppy pieces sit anywhere. ν is the homogeneous strain fitted over the
    nodes that carry load (an element with |f| > 1e-6 max |f|, found here from the forces by
    hand); fitted over every node it is biased towards the pinned zeros (by 3 % at beta = 0.3).
    With nothing removed every node carries load and the two fits are one."""
    from lem import simulate
    from lem.post.measure import fitted_strain

    def nus(beta):
        run = simulate(scene("lattice.nx=30", "lattice.ny=30", f"lattice.beta={beta}",
                             "element.threshold=.inf", "loading.steps=2",
                             "loading.max_strain=0.002", "solver.method=linear"))
        # the forces at the last step: the first step's times two (linear, nothing breaks)
        f = np.abs(run.forces[:, 0])
        loaded = np.flatnonzero(f > 1e-6 * f.max())
        i, j = run.network.node_i[loaded], run.network.node_j[loaded]
        carry = np.zeros(run.network.n_nodes, dtype=bool)
        carry[i] = carry[j] = True
        pos, u = run.network.positions, run.u_elastic

        def nu(mask):
            e = fitted_strain(pos[mask], u[mask])
            return -e[0, 0] / e[1, 1]

        measured = float(run_scene(run.scene).poisson_ratio)
        return measured, nu(carry), nu(np.ones_like(carry)), int((~carry).sum())

    measured, carrying, every, idle = nus(0.3)
    assert idle > 0.1 * 30 * 30 - 30  # about a fifth of the nodes carry nothing
    assert measured == pytest.approx(carrying, rel=1e-12)
    assert 1 - every / carrying == pytest.approx(0.03, abs=0.003)  # docs/running.md: biased by 3 %
    measured, carrying, every, idle = nus(0.0)
    assert idle == 0 and measured == pytest.approx(every, rel=1e-12)
