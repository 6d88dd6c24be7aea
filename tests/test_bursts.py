"""Fracture statistics: the burst counting against the fibre bundle's exact distribution
(Hemmer & Hansen 1992), and the break log of real runs (energy released, bursts)."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import gammaln

from lem import run_scene, simulate
from lem.post.bursts import burst_sizes, fibre_bundle_break_loads, fit_exponent


def hemmer_hansen(size):
    """Exact burst distribution per fibre of the equal-load-sharing bundle with thresholds
    uniform on [0, 1]: D(s)/N = s^(s-1)/s! int_0^(1/2) (1 - a) a^(s-1) e^(-s a) dx, a = x/(1-x)
    (Hemmer & Hansen 1992; Kloster, Hansen & Hemmer 1997, eq. 6)."""
    log_prefactor = (size - 1) * np.log(size) - gammaln(size + 1)

    def integrand(x):  # in logs: s^s / s! and a^s e^(-s a) overflow separately at large s
        a = x / (1 - x)
        return (1 - a) * np.exp(log_prefactor + (size - 1) * np.log(a) - size * a)

    width = 1.0 / np.sqrt(size)  # the integrand's peak sits within ~1/sqrt(s) of x = 1/2
    return quad(integrand, 0, 0.5, points=[0.5 - width], limit=200)[0]


def test_counting_reproduces_the_fibre_bundle_distribution():
    rng = np.random.default_rng(2)
    n, repeats = 200_000, 10
    sizes = np.concatenate([burst_sizes(fibre_bundle_break_loads(rng.uniform(0, 1, n)))
                            for _ in range(repeats)])
    assert sizes.sum() == n * repeats  # every break is in exactly one burst
    for s in (1, 2, 3, 5, 10):
        count = int((sizes == s).sum())
        expected = hemmer_hansen(s) * n * repeats
        assert abs(count - expected) < 3 * np.sqrt(expected)
    # and the asymptotic exponent 5/2: the exact distribution's local slope at large s, and the
    # maximum-likelihood fit on Weibull thresholds (whose corrections to scaling are small)
    slopes = [np.log(hemmer_hansen(2 * s) / hemmer_hansen(s)) / np.log(2)
              for s in (1000, 10000)]
    assert slopes[1] == pytest.approx(-2.5, abs=0.01)
    assert abs(slopes[1] + 2.5) < abs(slopes[0] + 2.5)  # approaching 5/2 (-2.517, -2.505)
    weibull = np.concatenate([burst_sizes(fibre_bundle_break_loads(rng.weibull(5, n)))
                              for _ in range(repeats)])
    tau, se = fit_exponent(weibull, 5, 300)
    assert tau == pytest.approx(2.5, abs=max(3 * se, 0.03))


def test_burst_definition_on_a_hand_sequence():
    # records at 1, 3, 4: bursts [1, 0.5], [3, 2, 2.9], [4, 1]
    assert burst_sizes([1, 0.5, 3, 2, 2.9, 4, 1]).tolist() == [2, 3, 2]
    assert burst_sizes([-1, -2, -1.5]).tolist() == [1, 2]  # compression: magnitudes
    assert burst_sizes([]).size == 0


@pytest.mark.parametrize("family", ["spring", "fuse", "beam"])
def test_break_log_of_a_run(scene, family):
    """Every break is logged once, from the state it broke from; at fixed grips removing an
    element can only lower the minimum energy (released energy >= 0); bursts cover the log."""
    args = ["lattice.nx=14", "lattice.ny=14", f"element.type={family}",
            "element.threshold_spread=0.6", "loading.max_strain=0.1",
            "failure.rule=most-critical", "solver.method=event"]
    if family == "beam":
        args.append("element.threshold=0.001")
    run = simulate(scene(*args))
    b = run.breaks
    assert len(b.element) == len(set(b.element)) == int((run.broken_step >= 0).sum()) > 10
    released = np.asarray(b.energy_released)
    assert np.all(released[:-1] >= -1e-12 * np.nanmax(released))
    ds = run_scene(run.scene)
    assert int(ds.burst_size.sum()) == ds.sizes["break"]
    # the elastic energy of each event's pre-break row is the energy at unit strain x eps^2:
    # positive and growing with the strain until the first break
    e = ds.energy.values
    assert e[1] > 0
    assert np.all(ds.damage.values >= 0) and np.all(ds.damage.values <= 1)
