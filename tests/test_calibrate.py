"""Calibration (lem.studies.calibrate): the response-surface least squares recovers known
parameters and their covariance, flags a fit on the design's edge and refuses a design it
cannot fit; the default sweep's fit of Gregoire et al.'s beams, its check at the fitted values
and its prediction are the numbers docs/experiments.md quotes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from lem.reference.experiments import compare, experiment
from lem.studies.calibrate import OBSERVABLES, fit, quadratic, surface
from lem.studies.experiment import OPENINGS
from lem.studies.sweep import check_sweep, merge_nested

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())
GREGOIRE = experiment("gregoire2013_d50_a05")
GRID = np.array([[a, b] for a in (-0.6, -0.3, 0.0) for b in (-1.2, -0.6, 0.0)])
# five observables, each a known quadratic in (x1, x2): log loads of a peak and a softening
COEFS = np.array([[7.0, 0.8, 0.2, 0.1, 0.02, 0.05],
                  [6.6, 0.5, 0.5, 0.0, 0.05, -0.1],
                  [6.2, 0.3, 0.8, 0.05, 0.0, 0.0],
                  [5.9, 0.1, 1.0, 0.0, 0.1, 0.02],
                  [5.6, 0.0, 1.1, 0.0, 0.0, 0.1]])


def test_surface_is_exact_on_a_quadratic_and_its_leave_one_out_matches_refitting():
    y = quadratic(GRID) @ COEFS[0]
    coef, loo = surface(GRID, y)
    assert coef == pytest.approx(COEFS[0], abs=1e-10) and loo == pytest.approx(0, abs=1e-10)
    bumped = y + 0.01 * np.sin(7 * GRID[:, 0] + 3 * GRID[:, 1])  # off the quadratic
    _, loo = surface(GRID, bumped)
    held = []  # leave-one-out by refitting, not by the hat matrix
    for i in range(len(GRID)):
        keep = np.arange(len(GRID)) != i
        c, *_ = np.linalg.lstsq(quadratic(GRID[keep]), bumped[keep], rcond=None)
        held.append(bumped[i] - quadratic(GRID[i:i + 1])[0] @ c)
    assert loo == pytest.approx(np.sqrt(np.mean(np.square(held))), rel=1e-9)
    assert np.isnan(surface(GRID[:6], y[:6])[1])  # no residual left to judge it by


def test_fit_recovers_the_parameters_and_the_scatters_covariance():
    truth = np.array([-0.35, -0.5])
    y = quadratic(GRID) @ COEFS.T  # runs x observables
    target = quadratic(truth[None])[0] @ COEFS.T
    sigma = np.array([0.09, 0.17, 0.26, 0.36, 0.45])
    out = fit(GRID, y, target, sigma)
    assert out["x"] == pytest.approx(truth, abs=1e-8)
    assert out["chi2"] == pytest.approx(0, abs=1e-12) and out["dof"] == 3
    assert not out["at_edge"].any() and out["used"].all()
    # chi^2 below dof: the scatter's covariance unscaled, (J^T J)^-1 with J by hand
    a, b = truth
    grad = np.array([[0, 0], [1, 0], [0, 1], [2 * a, 0], [0, 2 * b], [b, a]])
    jac = (COEFS @ grad) / sigma[:, None]
    assert out["cov"] == pytest.approx(np.linalg.inv(jac.T @ jac), rel=1e-8)
    # a misfit beyond the scatter widens it by chi^2 / dof (the PDG scale factor)
    off = target + np.array([2.0, -2.0, 2.0, -2.0, 2.0]) * sigma
    wide = fit(GRID, y, off, sigma)
    assert wide["chi2"] / wide["dof"] > 1
    jac = (COEFS @ np.array([[0, 0], [1, 0], [0, 1], [2 * wide["x"][0], 0],
                             [0, 2 * wide["x"][1]], [wide["x"][1], wide["x"][0]]]))
    jac = jac / sigma[:, None]
    assert wide["cov"] == pytest.approx(np.linalg.inv(jac.T @ jac) * wide["chi2"] / 3,
                                        rel=1e-6)


def test_a_target_outside_the_design_is_fitted_on_its_edge_and_flagged():
    y = quadratic(GRID) @ COEFS.T
    target = quadratic(np.array([[0.4, -0.5]]))[0] @ COEFS.T  # f_t above the grid
    out = fit(GRID, y, target, np.full(5, 0.1))
    assert out["x"][0] == pytest.approx(0.0, abs=1e-9)
    assert out["at_edge"].tolist() == [True, False]


def test_observables_without_a_surface_are_left_out_and_too_few_refused():
    y = quadratic(GRID) @ COEFS.T
    target = quadratic(np.array([[-0.3, -0.6]]))[0] @ COEFS.T
    y[:3, 4] = np.nan  # the last opening unreached in three runs: six left, no surface
    out = fit(GRID, y, target, np.full(5, 0.1))
    assert out["used"].tolist() == [True, True, True, True, False]
    assert np.isnan(out["surface"][4]) and out["x"] == pytest.approx([-0.3, -0.6], abs=1e-8)
    y[:3, 1:] = np.nan
    with pytest.raises(ValueError, match="1 observables have a response surface"):
        fit(GRID, y, target, np.full(5, 0.1))


@pytest.mark.parametrize("change, message", [
    ({"vary": {"element.threshold": [2.0, 3.5]}}, "at least 3 values"),
    ({"vary": {"loading.steps": [100]}}, "varies only"),
    ({"alpha": [0.0, 0.3]}, "with one nx, alpha and beta"),
    ({"figure": "experiment"}, "'calibrate' is the calibrate figure's key"),
])
def test_a_sweep_that_cannot_be_calibrated_is_refused_before_any_run(change, message):
    sweep = merge_nested(json.loads(json.dumps(CONFIG["sweeps"]["calibrate_gregoire"])),
                         change)
    with pytest.raises(ValueError, match=message):
        check_sweep("c", sweep)


@pytest.mark.slow
def test_the_default_calibration_fits_gregoire_and_predicts_the_100_mm_beam():
    """The default sweep (5 mm, seed 1): the fit, the run at the fitted values (every
    observable within the measured band) and the 100 mm beam's peak (docs/experiments.md)."""
    import lem
    from lem.studies.calibrate_predict import predict
    from lem.studies.sweep import collect, point_scene, points

    sweep, defaults = CONFIG["sweeps"]["calibrate_gregoire"], CONFIG["defaults"]
    check_sweep("calibrate_gregoire", sweep)
    runs = {p: lem.run_scene(point_scene(defaults, sweep, p)) for p in points(sweep)}
    ds = collect("calibrate_gregoire", sweep, defaults, runs)
    assert list(ds.observable.values) == list(OBSERVABLES)
    assert float(ds.fitted_tensile_strength) == pytest.approx(2.398, abs=5e-4)
    assert float(ds.fitted_fracture_energy) == pytest.approx(0.0704, abs=5e-5)
    assert float(ds.fitted_tensile_strength_se) == pytest.approx(0.124, abs=5e-4)
    assert float(ds.fitted_fracture_energy_se) == pytest.approx(0.190, abs=5e-4)
    assert float(ds.fit_chi2) == pytest.approx(0.335, abs=5e-4)
    assert ds.fit_at_design_edge.values.tolist() == [0, 0]
    assert ds.used_in_fit.values.tolist() == [1] * 5
    assert float(ds.surface_loo_error[0]) == pytest.approx(0.023, abs=5e-4)  # the peak's
    pr = predict(defaults, sweep, ds)
    assert pr.verified_class.values.tolist() == [["within"] * 5]
    # the classes are compare's, against the band's own edges
    mine = compare(GREGOIRE, pr.cmod.values[0, 0][np.isfinite(pr.cmod.values[0, 0])],
                   pr.bending_load.values[0, 0][np.isfinite(pr.cmod.values[0, 0])], OPENINGS)
    assert [mine["peak_class"]] + [r[5] for r in mine["openings"]] == ["within"] * 5
    assert mine["peak"] == pytest.approx(float(pr.verified_load[0, 0]), rel=1e-12)
    assert pr.verified_error.values[0] == pytest.approx([-0.026, 0.117, 0.058, 0.042, -0.100],
                                                        abs=5e-4)
    assert pr.predicted_peak_load.values[:, 0] == pytest.approx([997.1, 1622.4], abs=0.05)
    assert pr.predicted_peak_se.values[:, 0] == pytest.approx([0.081, 0.074], abs=5e-4)
    assert pr.converged.values.all()
