"""solver.method: auto picks the cheapest method expected within solver.accuracy, says why,
and its error model (the speed_accuracy chart's measurement) holds on a fresh sample."""

import pytest

from lem import run_scene
from lem.loading import choose_method, expected_linear_error


@pytest.mark.parametrize("overrides, method, words", [
    ([], "linear", "all-above"),
    (["failure.rule=most-critical"], "event", "event-driven"),
    (["loading.mode=compression"], "cg", "buckle"),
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


def test_expected_linear_error_matches_a_fresh_measurement(scene):
    """The model error of the small-displacement methods in sigma_Y, predicted from the scene,
    against the measured gap between the exact event-driven run and the geometrically exact
    reference (fine steps) on a sample and seed the chart did not use."""
    args = ["lattice.nx=20", "lattice.ny=20", "lattice.alpha=0.3", "lattice.seed=11",
            "loading.max_strain=0.03", "failure.rule=most-critical"]
    event = run_scene(scene(*args, "solver.method=event"))
    exact = run_scene(scene(*args, "solver.method=cg", "loading.steps=3000",
                            "solver.max_iter=200000"))
    measured = abs(float(event.failure_stress) / float(exact.failure_stress) - 1)
    predicted = expected_linear_error(scene(*args))
    assert predicted / 2 < measured < 2 * predicted
