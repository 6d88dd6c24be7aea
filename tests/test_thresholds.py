"""Threshold disorder (element.threshold_spread, element.weibull_modulus): the drawn rupture
forces follow their law, come from a stream of their own, and the failure rules use them."""

import numpy as np
import pytest
import scipy.stats as st

from lem import SceneError, run_scene, simulate
from test_failure import FC, K, LY, NX

BASE = ["lattice.nx=30", "lattice.ny=30", "element.threshold=0.01", "loading.steps=2",
        "loading.max_strain=1e-4"]


def thresholds(scene, *overrides):
    ds = run_scene(scene(*BASE, *overrides))
    return ds.threshold.values


def test_uniform_spread_is_uniform_on_its_interval(scene):
    f = thresholds(scene, "element.threshold_spread=0.4")
    assert f.min() >= 0.006 and f.max() <= 0.014
    assert st.kstest(f, st.uniform(loc=0.006, scale=0.008).cdf).pvalue > 0.01
    assert np.all(thresholds(scene) == 0.01)  # the default draws nothing


def test_weibull_thresholds_follow_weibull(scene):
    f = thresholds(scene, "element.weibull_modulus=3")
    assert st.kstest(f, st.weibull_min(3, scale=0.01).cdf).pvalue > 0.01
    assert st.kstest(f, st.weibull_min(5, scale=0.01).cdf).pvalue < 1e-6  # the test can tell


def test_thresholds_are_a_stream_of_their_own(scene):
    """Changing alpha, beta or a notch changes no element's threshold; another seed does, and
    the thresholds change neither the geometry nor the removed set."""
    spread = "element.threshold_spread=0.5"
    base = run_scene(scene(*BASE, spread))
    key = lambda ds: dict(zip(zip(ds.node_i.values, ds.node_j.values), ds.threshold.values))
    ref = key(base)
    for other in (["lattice.alpha=0.3"], ["lattice.beta=0.2"],
                  ["lattice.notch=[0.0, 0.5, 0.3, 0.5]"]):
        got = key(run_scene(scene(*BASE, spread, *other)))
        assert got and all(ref[e] == f for e, f in got.items())
    assert not np.allclose(thresholds(scene, spread, "lattice.seed=2"), base.threshold.values)
    plain = run_scene(scene(*BASE, "lattice.alpha=0.3", "lattice.beta=0.2"))
    drawn = run_scene(scene(*BASE, "lattice.alpha=0.3", "lattice.beta=0.2", spread))
    assert np.array_equal(plain.x, drawn.x) and np.array_equal(plain.node_i, drawn.node_i)


def test_first_break_is_the_weakest_equally_loaded_element(scene):
    """The 3-row clamped hand case (test_failure.py): every inclined element carries
    sqrt(3)/4 k d at grip displacement d, horizontal ones nothing. With disordered thresholds
    the first event breaks the inclined element of smallest f_c, at d* = 4 min f_c/(sqrt(3) k)."""
    sc = scene(f"lattice.nx={NX}", "lattice.ny=3", f"element.stiffness={K}",
               f"element.threshold={FC}", "element.threshold_spread=0.5",
               "loading.grips=clamped", f"loading.max_strain={0.05 / LY}",
               "failure.rule=most-critical", "solver.method=event", "solver.tol=1e-10",
               "failure.stop_stress_ratio=0")
    run = simulate(sc)
    inclined = run.network.labels["axis"] != 0  # axis 0 is horizontal
    f_c = run.threshold
    weakest = np.flatnonzero(np.where(inclined, f_c, np.inf) == f_c[inclined].min())
    assert run.history.strain[1] * LY == pytest.approx(4 * f_c[inclined].min() / (np.sqrt(3) * K),
                                                       rel=1e-10)
    first = np.flatnonzero(run.broken_step == 1)
    assert np.array_equal(first, weakest)


def test_two_threshold_laws_at_once_are_refused(scene):
    with pytest.raises(SceneError, match="threshold_spread.*weibull_modulus"):
        scene("element.threshold_spread=0.2", "element.weibull_modulus=3")


@pytest.mark.parametrize("family, key", [("spring", "stiffness"), ("beam", "modulus"),
                                         ("fuse", "conductance")])
def test_stiffness_spread_draws_each_family_property_on_its_own_stream(scene, family, key):
    """element.stiffness_spread: each element's k (E_b, g) times a factor uniform in
    [1 - w, 1 + w], on a stream independent of the thresholds'; the regular lattice's modulus
    then falls below the uniform one (a weakest-path effect)."""
    from lem.drive.sample import build_sample

    args = [*BASE, f"element.type={family}", "element.threshold_spread=0.3"]
    plain, _ = build_sample(scene(*args), linear=True)
    drawn, _ = build_sample(scene(*args, "element.stiffness_spread=0.5"), linear=True)
    prop = {"spring": "stiffness", "beam": "modulus", "fuse": "conductance"}[family]
    factor = getattr(drawn, prop) / getattr(plain, prop)
    assert factor.min() >= 0.5 and factor.max() <= 1.5
    assert st.kstest(factor, st.uniform(loc=0.5, scale=1.0).cdf).pvalue > 0.01
    assert np.array_equal(drawn.threshold, plain.threshold)  # thresholds untouched
    name = "conductivity" if family == "fuse" else "young_modulus"
    uniform = float(run_scene(scene(*args))[name])
    disordered = float(run_scene(scene(*args, "element.stiffness_spread=0.5"))[name])
    assert disordered < uniform
