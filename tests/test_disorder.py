"""The paper's claims on disorder (sec. 5.2, Fig. 6 and 7) against this lattice.

Findings (docs/paper-notes.md, docs/findings.md; the numbers there are these tests' numbers, N = 30,
seeds 0-5, 150 strain steps to 0.02, all-above, linear solver): with one spring stiffness k for
all elements, alpha does lower E (E(0.5)/E(0) = 0.69), against the paper's 'no influence'; and
so it does with k scaled as 1/l (a fixed section EA/l), so the drop is the non-affine relaxation
of the irregular network, not its length distribution. sigma_Y does fall about linearly to
about half at alpha = 0.5 (0.47), as the paper says. Removing a fraction beta follows the
effective-medium line of Feng, Thorpe & Garboczi (the paper's Schwartz et al. 1985),
E / E0 = 1 - beta / beta*, beta* = 1/3, to within 0.04 at this size (the gap is finite size).
Each ratio is printed with its standard error (pytest -s shows them).
"""

import numpy as np
import pytest

from lem import run_scene

SEEDS = range(6)


def sweep(scene, *overrides):
    E, S = [], []
    for seed in SEEDS:
        ds = run_scene(scene("lattice.nx=30", "lattice.ny=30", *overrides,
                             f"lattice.seed={seed}", "loading.steps=150",
                             "loading.max_strain=0.02"))
        assert ds.attrs["converged"] == 1
        E.append(float(ds.young_modulus))
        S.append(float(ds.failure_stress))
    return np.array(E), np.array(S)


def ratio(a, b, label):
    """Ratio of the means and its standard error (first order), printed."""
    r = a.mean() / b.mean()
    se = r * np.hypot(a.std(ddof=1) / np.sqrt(a.size) / a.mean(),
                      b.std(ddof=1) / np.sqrt(b.size) / b.mean())
    print(f"{label}: {r:.4f} +- {se:.4f} (SE, {a.size} seeds)")
    return r, se


def separated(a, b, sigmas=5.0):
    """Means differ by more than `sigmas` standard errors of their difference."""
    se = np.hypot(a.std(ddof=1) / np.sqrt(a.size), b.std(ddof=1) / np.sqrt(b.size))
    return abs(a.mean() - b.mean()) > sigmas * max(se, 1e-15)


@pytest.fixture(scope="module")
def regular():
    from lem import load_scene

    return sweep(lambda *o: load_scene(None, list(o)), "lattice.alpha=0.0")


def test_alpha_halves_the_strength_and_also_lowers_E(scene, regular):
    E0, S0 = regular
    Em, Sm = sweep(scene, "lattice.alpha=0.25")
    E1, S1 = sweep(scene, "lattice.alpha=0.5")
    strength, _ = ratio(S1, S0, "sigma_Y(0.5)/sigma_Y(0)")
    assert strength == pytest.approx(0.47, abs=0.03)  # paper: 'divided by two'
    assert separated(S0, Sm) and separated(Sm, S1)
    assert Sm.mean() == pytest.approx(0.5 * (S0.mean() + S1.mean()), rel=0.05)  # ~linear
    # the paper says E is not affected; with uniform k it drops far beyond the seed noise
    stiffness, _ = ratio(E1, E0, "E(0.5)/E(0), uniform k")
    assert separated(E0, E1, sigmas=10)
    assert stiffness == pytest.approx(0.69, abs=0.02)


def test_geometry_scaled_stiffness_does_not_save_the_papers_claim(scene, regular):
    """k = k0 a / l0 (an element of fixed EA: stiffer when shorter) would restore the affine
    modulus of the regular lattice if the drop came from the longer elements of the disordered
    mesh. It does not: E falls as much, so the drop is the non-affine relaxation."""
    E0, _ = regular
    E1, _ = sweep(scene, "lattice.alpha=0.5", "element.stiffness_scaling=inverse_length")
    stiffness, _ = ratio(E1, E0, "E(0.5)/E(0), k = k0 a / l0")
    assert stiffness == pytest.approx(0.69, abs=0.02)


def test_beta_follows_effective_medium_theory(scene, regular):
    E0, S0 = regular
    prev = S0
    for beta in (0.1, 0.2):
        E, S = sweep(scene, f"lattice.beta={beta}")
        r, _ = ratio(E, E0, f"E({beta})/E(0) against 1 - 3 beta = {1 - 3 * beta:.2f}")
        assert r == pytest.approx(1 - 3 * beta, abs=0.04)
        assert separated(prev, S) and S.mean() < prev.mean()
        prev = S
