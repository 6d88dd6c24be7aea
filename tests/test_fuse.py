"""Fuses (sec. 3; the random fuse model): conductivity of the regular lattice, effective-medium
theory under removal, the bond-percolation threshold, event against fine steps, and a scene
layout shared with springs."""

import numpy as np
import pytest

from lem import SceneError, run_scene, simulate

BASE = ["element.type=fuse", "element.threshold=.inf", "loading.steps=1",
        "loading.max_strain=1e-3", "solver.method=linear"]
P_C = 2 * np.sin(np.pi / 18)  # bond percolation threshold of the triangular lattice (Sykes-Essam)


@pytest.mark.parametrize("n", [10, 31])
def test_regular_lattice_conductivity_is_sqrt3_g(scene, n):
    """sigma = sqrt(3) g: energy density 1/2 g a^2 sum_3 (E.n)^2 per cell sqrt(3)/2 a^2 (the
    fuse analogue of eq. 5). The uniform field is the exact solution and, on a square sample,
    the grip current over the eq.-2 width and field gives it with no edge correction at all:
    (n - 1)/n inclined bonds per unit width times n/(n - 1) rows per unit height."""
    ds = run_scene(scene(f"lattice.nx={n}", f"lattice.ny={n}", "element.conductance=2.5",
                         *BASE))
    assert float(ds.conductivity) == pytest.approx(np.sqrt(3) * 2.5, rel=1e-12)
    assert "poisson_ratio" not in ds and "potential" in ds and "current" in ds


def test_removal_follows_effective_medium_theory_until_percolation(scene):
    """EMT for bond dilution, sigma/sigma0 = (p - 2/z)/(1 - 2/z) = 1 - 3 beta/2 (z = 6), within
    0.015 up to beta = 0.3 (N = 40, 6 seeds; measured 0.849, 0.697, 0.540); past the bond
    percolation threshold beta_c = 1 - 2 sin(pi/18) = 0.653 almost no sample conducts."""
    def runs(beta):
        return [run_scene(scene("lattice.nx=40", "lattice.ny=40", f"lattice.beta={beta}",
                                f"lattice.seed={s}", *BASE)) for s in range(6)]

    def mean_sigma(beta):
        return np.mean([float(ds.conductivity) for ds in runs(beta)]) / np.sqrt(3)

    for beta in (0.1, 0.2, 0.3):
        assert mean_sigma(beta) == pytest.approx(1 - 1.5 * beta, abs=0.015)
    assert 1 - P_C == pytest.approx(0.6527, abs=1e-4)
    assert mean_sigma(0.5) > 0.15  # EMT's 0.25, lowered near the threshold
    # no spanning cluster left: every sample says so, none reports a conductivity
    assert all(ds.attrs["reason"] == "no_load_path" and np.isnan(float(ds.conductivity))
               for ds in runs(0.75))


def test_event_and_fine_steps_burn_the_same_fuses(scene):
    args = ["lattice.nx=16", "lattice.ny=16", "element.type=fuse", "element.threshold=0.01",
            "element.threshold_spread=0.5", "loading.max_strain=0.05",
            "failure.rule=most-critical", "solver.tol=1e-10"]
    ev = simulate(scene(*args, "solver.method=event"))
    st = simulate(scene(*args, "solver.method=linear", "loading.steps=5000"))
    assert ev.status.startswith("sample failed") and st.status.startswith("sample failed")
    peak_ev = np.nanmax(ev.history.elastic_stress)
    assert np.nanmax(st.history.elastic_stress) == pytest.approx(peak_ev, rel=2e-3)
    assert np.array_equal(ev.breaks.element[:20], st.breaks.element[:20])
    ds = run_scene(ev.scene)
    assert float(ds.failure_current) == pytest.approx(peak_ev, rel=1e-12)
    # a fuse burns in either direction: the final state holds no current over threshold
    i = np.abs(ev.forces[:, 0])
    intact = ev.broken_step < 0
    assert np.all(i[intact] <= ev.threshold[intact] * (1 + 1e-9))


def test_keys_of_another_family_are_refused(scene):
    with pytest.raises(SceneError, match="element.stiffness.*spring"):
        scene("element.type=fuse", "element.stiffness=2")
    with pytest.raises(SceneError, match="element.conductance.*fuse"):
        scene("element.conductance=2")
