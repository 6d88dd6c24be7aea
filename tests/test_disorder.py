"""The paper's claims on disorder (sec. 5.2, Fig. 6 and 7) against this lattice.

Findings (docs/paper-notes.md): with one spring stiffness k for all elements, alpha does lower E
(by ~30 % at alpha = 0.5: non-affine relaxation of the irregular network), against the paper's
'no influence'; sigma_Y does fall about linearly to about half at alpha = 0.5, as the paper
says. Removing a fraction beta follows the effective-medium line of Feng, Thorpe & Garboczi
(the paper's Schwartz et al. 1985): E / E0 = 1 - beta / beta*, beta* = 1/3.
"""

import numpy as np
import pytest

from lem import run_scene

pytestmark = pytest.mark.slow
SEEDS = range(6)


def sweep(scene, key, value):
    E, S = [], []
    for seed in SEEDS:
        ds = run_scene(scene("lattice.nx=30", "lattice.ny=30", f"lattice.{key}={value}",
                             f"lattice.seed={seed}", "loading.steps=150",
                             "loading.max_strain=0.02"))
        assert ds.attrs["converged"] == 1
        E.append(float(ds.young_modulus))
        S.append(float(ds.failure_stress))
    return np.array(E), np.array(S)


def separated(a, b, sigmas=5.0):
    """Means differ by more than `sigmas` standard errors of their difference."""
    se = np.hypot(a.std(ddof=1) / np.sqrt(a.size), b.std(ddof=1) / np.sqrt(b.size))
    return abs(a.mean() - b.mean()) > sigmas * max(se, 1e-15)


def test_alpha_halves_the_strength_and_also_lowers_E(scene):
    E0, S0 = sweep(scene, "alpha", 0.0)
    Em, Sm = sweep(scene, "alpha", 0.25)
    E1, S1 = sweep(scene, "alpha", 0.5)
    strength = S1.mean() / S0.mean()
    assert 0.38 < strength < 0.6  # paper: 'divided by two'
    assert separated(S0, Sm) and separated(Sm, S1)
    assert Sm.mean() == pytest.approx(0.5 * (S0.mean() + S1.mean()), rel=0.1)  # ~linear
    # the paper says E is not affected; with uniform k it is, far beyond the seed noise
    assert separated(E0, E1, sigmas=10)
    assert 0.6 < E1.mean() / E0.mean() < 0.8


def test_beta_follows_effective_medium_theory(scene):
    E0, S0 = sweep(scene, "beta", 0.0)
    prev = S0
    for beta in (0.1, 0.2):
        E, S = sweep(scene, "beta", beta)
        assert E.mean() / E0.mean() == pytest.approx(1 - 3 * beta, abs=0.04)
        assert separated(prev, S) and S.mean() < prev.mean()
        prev = S
