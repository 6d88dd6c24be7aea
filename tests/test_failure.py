"""Sec. 4.3 failure rules on a case solved by hand.

Three rows, clamped grips, regular lattice: the middle row sits exactly half way
(mirror symmetry of each node's stencil), every inclined element has the same extension
``e(d) = sqrt(a^2/4 + (h + d/2)^2) - a`` for a grip displacement ``d`` (exact; ``sqrt(3)/4 d``
linearised) and every horizontal element none. So all inclined elements reach f_c together at
``k e(d*) = f_c``.
"""

import numpy as np
import pytest

from lem import run_scene, simulate

A, K, FC, NX = 1.0, 2.0, 0.01, 6
H = np.sqrt(3) / 2 * A
LY = np.sqrt(3) / 2 * 3 * A


def critical_displacement(linear):
    if linear:
        return 4 * FC / (np.sqrt(3) * K)
    return 2 * (np.sqrt((A + FC / K) ** 2 - A**2 / 4) - H)


def hand_run(scene, rule, method, steps=40):
    d_star = critical_displacement(method == "linear")
    max_strain = 1.5 * d_star / LY
    sc = scene(f"lattice.nx={NX}", "lattice.ny=3", f"element.stiffness={K}",
               f"element.threshold={FC}", "loading.grips=clamped", f"loading.steps={steps}",
               f"loading.max_strain={max_strain}", f"failure.rule={rule}",
               f"solver.method={method}", "solver.tol=1.0e-10", "failure.stop_stress_ratio=0")
    return simulate(sc), d_star


@pytest.mark.parametrize("method", ["linear", "cg"])
def test_all_above_breaks_every_inclined_element_at_the_predicted_step(scene, method):
    run, d_star = hand_run(scene, "all-above", method)
    strain = np.array(run.history.strain)
    step = int(np.argmax(strain * LY > d_star))  # first step past the critical displacement
    n_inclined = 4 * (NX - 1)
    broken = run.broken_step[run.broken_step >= 0]
    assert broken.size == n_inclined and np.all(broken == step)
    assert run.history.cycles[step] == 1  # one relaxation cycle: all broke at once
    # horizontal elements never break: they carry no force
    assert np.all(run.broken_step[run.network.labels["axis"] == 0] == -1)
    # sigma_Y is the stress carried just before the breaks: the elastic state of the break
    # step (every inclined element at f = k e(d) > f_c); its stress by hand
    d = strain[step] * LY
    if method == "linear":
        f = K * np.sqrt(3) / 4 * d
        fy = f * np.sqrt(3) / 2
    else:
        length = np.sqrt(A**2 / 4 + (H + d / 2) ** 2)
        f = K * (length - A)
        fy = f * (H + d / 2) / length
    sigma = 2 * (NX - 1) * fy / (NX * A)
    ds = run_scene(run.scene)
    assert float(ds.failure_stress) == pytest.approx(sigma, rel=1e-9)
    assert float(ds.failure_strain) == pytest.approx(strain[step])
    assert abs(run.history.stress[step]) < 1e-9  # nothing left to carry load


def test_most_critical_breaks_one_element_per_cycle(scene):
    run, d_star = hand_run(scene, "most-critical", "linear")
    strain = np.array(run.history.strain)
    step = int(np.argmax(strain * LY > d_star))
    n_step = run.history.n_broken[step] - run.history.n_broken[step - 1]
    assert n_step == run.history.cycles[step] >= 1
    assert run.history.n_broken[step - 1] == 0
    assert np.all(run.broken_step[run.broken_step >= 0] >= step)
    # no intact element is left above its threshold at the end of any step
    f = run.forces[:, 0]
    assert np.all(f[run.broken_step < 0] <= FC * (1 + 1e-12))


def test_rules_agree_on_the_peak_and_differ_in_order(scene):
    """Before the first break both rules see the same elastic path."""
    a, _ = hand_run(scene, "all-above", "linear")
    m, _ = hand_run(scene, "most-critical", "linear")
    k = int(np.argmax(a.history.n_broken > 0))  # the first row with a break
    assert np.allclose(a.history.stress[:k], m.history.stress[:k], rtol=1e-12)
    assert a.history.cycles[k] == 1 and m.history.cycles[k] > 1


def test_unbreakable_elements_never_break(scene):
    run = simulate(scene("lattice.nx=10", "lattice.ny=10", "element.threshold=.inf",
                         "loading.steps=4", "loading.max_strain=0.2"))
    assert run.history.n_broken[-1] == 0 and np.all(run.broken_step == -1)


def test_regular_lattice_fails_in_tension_and_records_the_crack(scene):
    """Bounds reasoned by hand for a regular N x N lattice (k = a = 1, f_c = 0.01, frictionless
    grips). E <= 2k/sqrt(3): the affine field (eps_xx = -eps/3) meets the grip conditions, so by
    minimum potential energy the true energy, E eps^2 / 2 per area, is at most its. sigma_Y <=
    sqrt(3) f_c (N - 1) / (N a) (1 + step / eps_Y): a cut between two rows crosses 2(N - 1)
    inclined elements, each carrying sqrt(3)/2 f along y, so sigma W <= sqrt(3)(N - 1) max f,
    and max f <= f_c up to the step before the first break. Below the first break the linear
    model is linear: sigma_Y = E eps_Y. At the end the crack has cut every load path: the stress
    is gone (a floppy chain of intact elements may still join the grips, carrying nothing)."""
    n, steps, max_strain = 20, 60, 0.03
    run = simulate(scene(f"lattice.nx={n}", f"lattice.ny={n}", f"loading.steps={steps}",
                         f"loading.max_strain={max_strain}"))
    ds = run_scene(run.scene)
    E, sigma_y, eps_y = (float(ds[v]) for v in ("young_modulus", "failure_stress",
                                                "failure_strain"))
    assert 0.98 * 2 / np.sqrt(3) < E <= 2 / np.sqrt(3)
    assert sigma_y <= np.sqrt(3) * FC * (n - 1) / n * (1 + max_strain / steps / eps_y)
    assert sigma_y == pytest.approx(E * eps_y, rel=1e-9)
    assert sigma_y == pytest.approx(0.01323, rel=1e-3)  # docs/derivations.md quotes it
    first = int(np.argmax(ds.n_broken.values > 0))
    assert eps_y == pytest.approx(float(ds.strain[first]))  # the peak is the first break
    assert ds.attrs["status"].startswith("sample failed")
    assert abs(float(ds.stress[-1])) < 0.01 * sigma_y
    assert np.all(ds.n_broken.diff("step") >= 0) and int(ds.n_broken[-1]) >= n - 1
