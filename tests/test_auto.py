"""solver.method: auto picks the cheapest method expected within solver.accuracy, says why,
and its error model (GEOMETRIC_ERROR, PEAK_STRAIN in lem.drive.auto) is re-measured here: the test
fails when the code's measured values move away from the constants."""

import numpy as np
import pytest

from lem import run_scene
from lem.drive.auto import GEOMETRIC_ERROR, PEAK_STRAIN, choose_method


@pytest.mark.parametrize("overrides, method, words", [
    ([], "linear", "all-above"),
    (["failure.rule=most-critical"], "event", "event-driven"),
    (["loading.mode=compression"], "newton", "buckle"),
    (["element.threshold=0.05"], "cg", "exceeds solver.accuracy"),
    (["element.threshold=0.05", "solver.accuracy=0.05"], "linear", "within"),
    (["element.threshold=.inf", "loading.max_strain=0.002"], "linear", "within"),
    (["solver.method=dynamic"], "dynamic", "requested"),
])
def test_auto_choice_and_reason(scene, overrides, method, words):
    chosen, reason = choose_method(scene(*overrides))
    assert chosen == method and words in reason


def test_the_choice_and_reason_are_in_the_result(scene):
    ds = run_scene(scene("lattice.nx=8", "lattice.ny=8", "failure.rule=most-critical"))
    assert ds.attrs["solver_method"] == "event"
    assert "most-critical" in ds.attrs["solver_method_reason"]


SEEDS = range(11, 19)  # the 8 samples of lem.drive.auto's comment and docs/solvers.md


@pytest.mark.slow
def test_error_model_constants_are_what_the_code_measures(scene):
    """The model error of the small-displacement methods in sigma_Y, per unit peak strain, and
    the peak strain over f_c / (k a): event (the linear model, exact break strains) against the
    geometrically exact model (cg, strain steps of 1e-5: its sigma_Y carries at most one step
    of overshoot, about 0.1 %) on 8 samples 16 x 16, alpha = 0.3. The constants must lie within
    two standard errors of the means (docs/solvers.md quotes these numbers)."""
    ratios, peaks = [], []
    for seed in SEEDS:
        args = ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", f"lattice.seed={seed}",
                "loading.max_strain=0.012", "failure.rule=most-critical"]
        event = run_scene(scene(*args, "solver.method=event"))
        exact = run_scene(scene(*args, "solver.method=cg", "loading.steps=1200",
                                "solver.tol=1e-8", "solver.max_iter=200000"))
        assert exact.attrs["converged"] == 1
        eps = float(exact.failure_strain)
        assert eps < 0.011  # the peak lies well inside the capped load path
        gap = float(event.failure_stress) / float(exact.failure_stress) - 1
        assert gap < 0  # the small-displacement model always fails early here
        ratios.append(-gap / eps)
        peaks.append(eps / 0.01)
    ratios, peaks = np.array(ratios), np.array(peaks)
    se_r = ratios.std(ddof=1) / np.sqrt(ratios.size)
    se_p = peaks.std(ddof=1) / np.sqrt(peaks.size)
    print(f"model error per unit peak strain {ratios.mean():.3f} +- {se_r:.3f} (SE), "
          f"peak strain over f_c/(k a) {peaks.mean():.3f} +- {se_p:.3f}")
    assert GEOMETRIC_ERROR == pytest.approx(ratios.mean(), abs=2 * se_r)
    assert PEAK_STRAIN == pytest.approx(peaks.mean(), abs=max(2 * se_p, 0.01))
