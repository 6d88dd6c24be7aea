"""lem.studies.speed: case scenes, the crack overlap, the Pareto front (the chart's own logic)."""

import numpy as np
import pytest
import xarray as xr

from lem.post.measure import crack_overlap
from lem.studies.speed import case_label, case_scene, cases, pareto_front

SECTION = {"nx": [8], "seeds": [1], "scene": {"lattice": {"alpha": 0.3}},
           "reference": {"method": "cg", "steps": 800, "tol": 1e-10},
           "cases": [{"method": "linear", "steps": 25}, {"method": "dynamic", "tol": 1e-3,
                                                         "time_step": 0.5}]}


def test_case_scene_applies_the_knobs_over_the_defaults():
    table = cases(SECTION)
    assert list(table) == ["linear-steps25", "dynamic-tol0.001-time_step0.5", "reference"]
    s = case_scene({"loading": {"steps": 200, "max_strain": 0.03}}, SECTION,
                   table["dynamic-tol0.001-time_step0.5"], 12, 7)
    assert (s.lattice.nx, s.lattice.ny, s.lattice.seed, s.lattice.alpha) == (12, 12, 7, 0.3)
    assert (s.solver.method, s.solver.tol, s.solver.time_step) == ("dynamic", 1e-3, 0.5)
    assert (s.loading.steps, s.loading.max_strain) == (200, 0.03)
    assert case_label({"method": "cg", "tol": 1e-10}) == "cg-tol1e-10"


def test_duplicate_cases_are_refused():
    bad = dict(SECTION, cases=[{"method": "linear", "steps": 25}] * 2)
    with pytest.raises(ValueError, match="same method and knobs"):
        cases(bad)


def test_crack_overlap_is_the_jaccard_index():
    a = np.array([1, 1, 1, 0, 0], bool)
    b = np.array([0, 1, 1, 1, 0], bool)
    assert crack_overlap(a, b) == pytest.approx(2 / 4)
    assert crack_overlap(a, a) == 1.0
    assert crack_overlap(a, ~a) == 0.0
    assert crack_overlap(np.zeros(3, bool), np.zeros(3, bool)) == 1.0


def test_crack_gap_of_empty_cracks():
    """No crack in either run: distance 0 (the same outcome); a crack in one only: inf (the
    case did not place it); else the runs' mean and Hausdorff distance in spacings."""
    from lem.studies.speed import crack_gap

    def run(broken):
        n = len(broken)
        return xr.Dataset({"x": ("node", np.r_[np.arange(n), np.arange(n)].astype(float)),
                           "y": ("node", np.r_[np.zeros(n), np.ones(n)]),
                           "node_i": ("element", np.arange(n)),
                           "node_j": ("element", np.arange(n) + n),
                           "broken_step": ("element", np.where(broken, 3, -1))},
                          attrs={"scene": '{"lattice": {"spacing": 1.0}}'})

    none, first, last = run([0, 0, 0, 0]), run([1, 0, 0, 0]), run([0, 0, 0, 1])
    assert crack_gap(none, none) == (0.0, 0.0)
    assert crack_gap(first, none) == (np.inf, np.inf) == crack_gap(none, first)
    assert crack_gap(first, last) == pytest.approx((3.0, 3.0))


def test_pareto_front_keeps_only_undominated_and_converged_cases():
    # times and errors: c is dominated by b; d is fastest but did not converge
    t = np.array([1.0, 2.0, 3.0, 0.5, 10.0])
    e = np.array([1e-1, 1e-3, 1e-2, 1e-9, 1e-6])
    ok = np.array([1, 1, 1, 0, 1])
    sh = (5, 1, 1)
    ds = xr.Dataset({"wall_time": (("case", "nx", "seed"), t.reshape(sh)),
                     "young_modulus_error": (("case", "nx", "seed"), e.reshape(sh)),
                     "failure_stress_error": (("case", "nx", "seed"), e.reshape(sh)),
                     "crack_overlap": (("case", "nx", "seed"), (1 - e).reshape(sh)),
                     "crack_distance": (("case", "nx", "seed"), e.reshape(sh)),
                     "converged": (("case", "nx", "seed"), ok.reshape(sh)),
                     "method": ("case", ["m"] * 5)},
                    coords={"case": list("abcde"), "nx": [8], "seed": [1]})
    assert pareto_front(ds, 8, "failure_stress_error") == ["a", "b", "e"]
