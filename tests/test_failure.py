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
    assert np.all(run.broken_step[0][run.lattice.present[0]] == -1)
    # the peak is the step before; its stress by hand
    d = strain[step - 1] * LY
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
    assert float(ds.failure_strain) == pytest.approx(strain[step - 1])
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
    f = run.model.forces(run.u_final)
    assert np.all(f[run.model.intact()] <= FC * (1 + 1e-12))


def test_rules_agree_on_the_peak_and_differ_in_order(scene):
    """Before the first break both rules see the same elastic path."""
    a, _ = hand_run(scene, "all-above", "linear")
    m, _ = hand_run(scene, "most-critical", "linear")
    k = a.history.n_broken.index(next(n for n in a.history.n_broken if n > 0))
    assert np.allclose(a.history.stress[:k], m.history.stress[:k], rtol=1e-12)
    assert a.history.cycles[k] == 1 and m.history.cycles[k] > 1


def test_unbreakable_elements_never_break(scene):
    run = simulate(scene("lattice.nx=10", "lattice.ny=10", "element.threshold=.inf",
                         "loading.steps=4", "loading.max_strain=0.2"))
    assert run.history.n_broken[-1] == 0 and np.all(run.broken_step == -1)


def test_regular_lattice_fails_in_tension_and_records_the_crack(scene):
    ds = run_scene(scene("lattice.nx=20", "lattice.ny=20", "loading.steps=60",
                         "loading.max_strain=0.03"))
    broken = ds.broken_step.values
    assert (broken >= 0).sum() > 0
    assert ds.attrs["status"].startswith("sample failed")
    peak = int(np.argmax(ds.stress.values))
    assert ds.n_broken.values[peak] == ds.n_broken.values[0] == 0 or peak > 0
    assert float(ds.failure_stress) == pytest.approx(ds.stress.values.max())
    assert np.all(ds.n_broken.diff("step") >= 0)
