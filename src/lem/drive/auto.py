"""``solver.method: auto``: the cheapest method expected within ``solver.accuracy``
(docs/solvers.md; the speed_accuracy chart)."""

from __future__ import annotations

from ..elements import FAMILIES
from ..scene import MODEL_TYPES, Scene

# The small-displacement model's error in sigma_Y grows with the strain at the peak, on average
# GEOMETRIC_ERROR * eps_peak (always an underestimate), and the peak strain is on average
# PEAK_STRAIN * f_c / (k a): the means over 8 samples (16^2, alpha = 0.3, seeds 11-18; event
# against the exact model at strain steps of 1e-5), 1.10 +- 0.10 and 0.879 +- 0.005 (SE). Single
# samples scatter (0.83 to 1.74 there). tests/test_auto.py re-measures both and fails when they
# move (docs/solvers.md). Measured on springs; other families use the same model with their
# axial stiffness (beams: k = E_b A / l), which the docs state as unmeasured.
GEOMETRIC_ERROR = 1.1
PEAK_STRAIN = 0.88


def expected_linear_error(scene: Scene) -> float:
    """Relative error in sigma_Y the small-displacement model is expected to make (0 for a
    linear family: there is no other model)."""
    a = scene.lattice.spacing
    k = FAMILIES[scene.element.type].scene_stiffness(scene.element, a)
    if k is None:
        return 0.0
    peak = PEAK_STRAIN * scene.element.threshold / (k * a)
    return GEOMETRIC_ERROR * min(scene.loading.max_strain, peak)


def choose_method(scene: Scene) -> tuple[str, str]:
    """The solver for ``method: auto`` and why."""
    model = MODEL_TYPES[scene.model.type]
    if model.method:
        return model.method, f"model.type {scene.model.type}: {model.help}"
    if scene.solver.method != "auto":
        return scene.solver.method, "requested in the scene"
    linear_family = FAMILIES[scene.element.type].scene_stiffness(scene.element, 1.0) is None
    if scene.mode.exact_auto and not linear_family:
        return "newton", f"auto: {scene.mode.name}; {scene.mode.exact_auto}"
    err = expected_linear_error(scene)
    if err > scene.solver.accuracy:
        return "cg", (f"auto: the small-displacement model's expected sigma_Y error "
                      f"{err:.2g} (peak strain of f_c / (k a)) exceeds solver.accuracy "
                      f"{scene.solver.accuracy:g}: geometrically exact cg")
    within = (f"{scene.element.type} elements are linear: no model error" if linear_family
              else f"the small-displacement model's expected sigma_Y error {err:.2g} is "
              f"within solver.accuracy {scene.solver.accuracy:g}")
    if scene.failure.rule == "most-critical" and not scene.loading.confinement:
        return "event", (f"auto: {within}; most-critical rule with linear elements: "
                         "event-driven, exact break loads and no load-step error")
    return "linear", (f"auto: {within}; all-above rule: small-displacement solve at each "
                      "load step")


def choose_ordering(scene: Scene) -> str:
    """The factor's elimination order for ``solver.ordering: auto``: the geometric one saves
    0.4 s of PARDISO's analysis and 0.05 s of its factorisation at 580^2 and costs 0.06 s more
    per solve, so it pays below ~7 solves: where nothing can break (every threshold infinite),
    one factorisation serves the run and no event solves anything (docs/throughput.md)."""
    if scene.solver.ordering != "auto":
        return scene.solver.ordering
    thresholds = [scene.element.threshold] + [keys.get("threshold", scene.element.threshold)
                                              for keys in scene.phases.given().values()]
    return "geometric" if all(t == float("inf") for t in thresholds) else "metis"
