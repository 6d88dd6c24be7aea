"""Sec. 4.1: energy (eq. 15, 17), gradient (eq. 16) and stiffness against finite differences,
and the invariants a central-force energy must keep."""

import numpy as np
import pytest

from lem.geometry.lattice import build_lattice
from lem.elements import SpringModel


def make_model(linear, alpha=0.3, beta=0.1, seed=2):
    lat = build_lattice(7, 6, 1.0, alpha, beta, (), seed)
    rng = np.random.default_rng(seed)
    k = rng.uniform(0.5, 2.0, lat.n_elements)
    return SpringModel(lat, k, np.full(lat.n_elements, np.inf), linear=linear)


@pytest.mark.parametrize("linear", [False, True])
def test_gradient_matches_central_differences(linear, rng):
    model = make_model(linear)
    u = 0.05 * rng.standard_normal(model.positions.shape)
    g = np.empty_like(u)
    model.energy_gradient(u, g)
    h = 1e-6
    fd = np.empty_like(u)
    for idx in np.ndindex(u.shape):
        up, um = u.copy(), u.copy()
        up[idx] += h
        um[idx] -= h
        fd[idx] = (model.energy_gradient(up, np.empty_like(u))
                   - model.energy_gradient(um, np.empty_like(u))) / (2 * h)
    assert np.allclose(g, fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("linear", [False, True])
def test_line_derivatives_match_energy_along_the_line(linear, rng):
    model = make_model(linear)
    u = 0.05 * rng.standard_normal(model.positions.shape)
    d = rng.standard_normal(u.shape)
    t, h = 0.03, 1e-5

    def phi(s):
        return model.energy_gradient(u + s * d, np.empty_like(u))

    d1, d2 = model.line_derivatives(u, d, t)
    assert np.isclose(d1, (phi(t + h) - phi(t - h)) / (2 * h), rtol=1e-6)
    assert np.isclose(d2, (phi(t + h) - 2 * phi(t) + phi(t - h)) / h**2, rtol=1e-4)


def test_stiffness_is_the_hessian_at_rest(rng):
    """K (all dofs free) equals the finite-difference Hessian of eq. 15 at u = 0, and of the
    linearised energy everywhere."""
    exact = make_model(False)
    linear = make_model(True)
    n = exact.n_dofs
    K, rhs = exact.stiffness_matrix(np.arange(n), np.zeros(n))
    assert np.allclose((K - K.T).toarray(), 0.0)
    h = 1e-6
    for model, u0 in ((exact, np.zeros(n)), (linear, 0.1 * rng.standard_normal(n))):
        H = np.empty((n, n))
        for q in range(n):
            up, um = u0.copy(), u0.copy()
            up[q] += h
            um[q] -= h
            gp, gm = np.empty((n // 2, 2)), np.empty((n // 2, 2))
            model.energy_gradient(up.reshape(-1, 2), gp)
            model.energy_gradient(um.reshape(-1, 2), gm)
            H[:, q] = (gp - gm).ravel() / (2 * h)
        assert np.allclose(K.toarray(), H, atol=1e-6)


def test_prescribed_dofs_enter_the_load_vector(rng):
    model = make_model(True)
    n = model.n_dofs
    fixed = rng.random(n) < 0.3
    values = np.where(fixed, rng.standard_normal(n), 0.0)
    free_index = np.full(n, -1)
    free_index[~fixed] = np.arange((~fixed).sum())
    Kff, rhs = model.stiffness_matrix(free_index, values)
    K, _ = model.stiffness_matrix(np.arange(n), np.zeros(n))
    K = K.toarray()
    assert np.allclose(Kff.toarray(), K[np.ix_(~fixed, ~fixed)])
    assert np.allclose(rhs, -K[np.ix_(~fixed, fixed)] @ values[fixed])


def test_rigid_motion_costs_nothing_and_forces_balance(rng):
    """Frame indifference of eq. 15: a finite rotation and translation store no energy; the
    internal forces of any state sum to zero force and zero moment."""
    model = make_model(False)
    X = model.positions
    th = 0.7
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    u = X @ R.T + np.array([3.0, -2.0]) - X
    g = np.empty_like(u)
    assert model.energy_gradient(u, g) < 1e-20
    assert np.abs(g).max() < 1e-10
    u = 0.1 * rng.standard_normal(X.shape)
    model.energy_gradient(u, g)
    r = X + u
    assert np.allclose(g.sum(axis=0), 0.0, atol=1e-12)
    assert abs(np.sum(r[:, 0] * g[:, 1] - r[:, 1] * g[:, 0])) < 1e-11


def test_element_forces_are_eq4(rng):
    model = make_model(False, beta=0.0)
    u = 0.02 * rng.standard_normal(model.positions.shape)
    f = model.forces(u)[:, 0]
    i, j = model.node_i, model.node_j
    X = model.positions
    l0 = np.linalg.norm(X[j] - X[i], axis=1)
    length = np.linalg.norm(X[j] + u[j] - X[i] - u[i], axis=1)
    assert np.allclose(f, model.stiffness * (length - l0))
