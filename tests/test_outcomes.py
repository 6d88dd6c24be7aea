"""What a run reports when it cannot do what the scene asks: no load path between the grips
(before or after the first equilibrium: a named outcome, NaN moduli, exit 3, never a
"completed" zero), a stop with its history kept (the scalars of the rows before it, said so),
a confined sample's collapse reported as its failure, notes that advise only what the scene
allows, NaN strengths where nothing can break, numpy's warnings as notes."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lem
from lem import load_scene, run_scene, simulate
from lem.outcomes import Outcome

ROOT = Path(__file__).resolve().parents[1]
LEM = [sys.executable, "-m", "lem.cli"]


@pytest.mark.parametrize("keys, cause", [
    # past rigidity percolation: connected, a mechanism (E was the residual stiffness, 7e-11)
    (["lattice.nx=30", "lattice.ny=30", "lattice.beta=0.55", "loading.steps=5"], "mechanism"),
    (["lattice.nx=30", "lattice.ny=30", "lattice.beta=0.55", "solver.method=event",
      "failure.rule=most-critical"], "mechanism"),
    (["lattice.nx=30", "lattice.ny=30", "lattice.beta=0.55", "solver.method=cg",
      "loading.steps=5"], "mechanism"),
    # a sparse packing without cement: the grip rows lie in pores
    (["lattice.nx=30", "lattice.ny=30", "packing.particles=8", "packing.fraction=0.4",
      "matrix.fraction=0.0", "loading.steps=5"], "have no element"),
    # a notch across the whole width: nothing joins the grips
    (["lattice.nx=12", "lattice.ny=12", "lattice.notch=[0, 0.5, 1, 0.5]", "loading.steps=5"],
     "no chain of elements"),
])
def test_no_load_path_is_a_named_outcome_not_a_zero(keys, cause):
    ds = run_scene(load_scene(None, keys))
    assert ds.attrs["reason"] == "no_load_path" and ds.attrs["converged"] == 0
    assert ds.attrs["status"].startswith("no load path between the grips") and cause in \
        ds.attrs["status"]
    assert np.isnan(float(ds.young_modulus)) and np.isnan(float(ds.failure_stress))
    assert np.isnan(float(ds.poisson_ratio))
    # the unloaded row, and the mechanism's one row (its outcome says why it is not a state)
    assert ds.sizes["step"] <= 2 and int(ds.outcome[-1]) in (Outcome.CONVERGED,
                                                             Outcome.NO_LOAD_PATH)


def test_a_rigid_sample_near_percolation_keeps_its_modulus():
    """The mechanism test is a floor, not a guess: beta = 0.3 (E/E_0 = 0.09) and beams at
    0.55 (bending carries them past the springs' rigidity threshold) run as ever."""
    for keys in (["lattice.beta=0.3"], ["lattice.beta=0.55", "element.type=beam"]):
        ds = run_scene(load_scene(None, ["lattice.nx=30", "lattice.ny=30", "loading.steps=5",
                                         *keys]))
        assert ds.attrs["reason"] != "no_load_path" and float(ds.young_modulus) > 1e-3


def test_the_cli_exits_3_on_no_load_path(tmp_path):
    out = subprocess.run([*LEM, "run", "-", "-o", str(tmp_path / "r.nc"), "--set",
                          "lattice.beta=0.55", "--set", "loading.steps=3"], input="{}",
                         capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 3 and "no load path between the grips" in out.stderr
    assert "young_modulus = nan" in out.stdout


COLLAPSE = ["lattice.nx=20", "lattice.ny=20", "element.threshold=0.01",
            "loading.confinement=0.002", "loading.steps=150", "loading.max_strain=0.03",
            "loading.mode=compression", "solver.method=newton"]


def test_a_confined_collapse_is_the_samples_failure():
    """20^2, alpha 0, p = 0.002: after its crack runs at step 125 no equilibrium carries the
    pressure (Newton, then NCG, find none). The run says so by name, keeps E, nu and K of its
    first steps (those of the same scene that cannot break) and its peak, and ends on its last
    converged state; the collapse row keeps its elastic stress and no stress after."""
    record = simulate(load_scene(None, COLLAPSE))
    h = record.history
    assert record.reason is Outcome.SAMPLE_COLLAPSED and record.converged
    assert record.status.startswith("sample collapsed under the confining pressure at step")
    stop = int(np.argmin(h.converged))
    assert stop == h.converged.size - 1 and h.converged[:stop].all()
    assert np.isnan(h.stress[stop]) and np.isfinite(h.elastic_stress[stop])
    assert h.n_broken[stop] > h.n_broken[stop - 1]  # the avalanche
    ds = lem.to_dataset(record)
    elastic = run_scene(load_scene(None, [*COLLAPSE, "element.threshold=.inf",
                                          "loading.steps=2", "loading.max_strain=0.0004"]))
    for name in ("young_modulus", "poisson_ratio", "bulk_modulus"):
        assert float(ds[name]) == pytest.approx(float(elastic[name]), rel=1e-9), name
    assert float(ds.failure_stress) == pytest.approx(-np.nanmax(np.abs(h.elastic_stress)),
                                                     rel=1e-12)
    assert "stopped at row" in ds.attrs["partial_history"] and "collapsed" in \
        ds.attrs["partial_history"]
    # the advice of its note: more steps, not the event method, which a pressure refuses
    notes = dict(zip(ds.attrs["note_names"].split(), ds.attrs["notes"].split(" | ")))
    assert "strain_steps_too_large" in notes and "solver.method: event" not in \
        notes["strain_steps_too_large"]


def test_an_unconfined_note_still_offers_the_event_method():
    ds = run_scene(load_scene(None, ["lattice.nx=12", "lattice.ny=12", "lattice.alpha=0.3",
                                     "loading.steps=20", "loading.max_strain=0.03"]))
    notes = dict(zip(ds.attrs["note_names"].split(), ds.attrs["notes"].split(" | ")))
    assert "solver.method: event" in notes["strain_steps_too_large"]


def test_a_stopped_run_keeps_its_history_and_says_which_scalars_are_partial():
    """FIRE on 3000 iterations stops at step 9 (cycle 5) of a fracture: E and nu of its first
    step stay (those of the same sample by Newton, to the tolerance), sigma_Y is the peak of
    the rows before the stop, named a lower bound, and the run is not converged (exit 3)."""
    keys = ["lattice.nx=12", "lattice.ny=12", "lattice.alpha=0.3", "loading.steps=30",
            "loading.max_strain=0.03"]
    ds = run_scene(load_scene(None, [*keys, "solver.method=dynamic", "solver.max_iter=3000"]))
    assert ds.attrs["converged"] == 0 and ds.attrs["reason"] == "iteration_limit"
    stop = int(np.argmin(ds.converged.values))
    assert 1 < stop < ds.sizes["step"] and ds.converged.values[:stop].all()
    assert int(ds.outcome[stop]) == Outcome.ITERATION_LIMIT and np.isnan(float(ds.stress[stop]))
    exact = run_scene(load_scene(None, [*keys, "solver.method=newton"]))
    assert float(ds.young_modulus) == pytest.approx(float(exact.young_modulus), rel=1e-5)
    assert float(ds.poisson_ratio) == pytest.approx(float(exact.poisson_ratio), rel=1e-4)
    valid = np.abs(ds.elastic_stress.values[:stop + 1])
    assert abs(float(ds.failure_stress)) == pytest.approx(np.nanmax(valid), rel=1e-12)
    assert ds.attrs["partial_history"].startswith(f"stopped at row {stop} (iteration_limit)")
    assert "lower bound" in ds.attrs["partial_history"]


def test_the_shipped_confined_scene_breaks_and_converges():
    ds = run_scene(load_scene(ROOT / "scenes" / "confined.yaml"))
    assert ds.attrs["converged"] == 1 and ds.converged.values.all()
    assert ds.attrs["reason"] in ("reached_end", "sample_failed")
    assert int(ds.n_broken[-1]) > 20 and float(ds.failure_stress) < 0
    assert 0.5 < float(ds.bulk_modulus) < 1.0 and ds.attrs["partial_history"] == ""


def test_nothing_can_break_no_failure_stress():
    ds = run_scene(load_scene(None, ["lattice.nx=8", "lattice.ny=8",
                                     "element.threshold=.inf", "loading.steps=2"]))
    assert np.isnan(float(ds.failure_stress)) and np.isnan(float(ds.failure_strain))
    assert float(ds.young_modulus) > 1.0 and ds.attrs["reason"] == "reached_end"


def test_numpy_warnings_become_notes(monkeypatch):
    """A floating-point warning raised inside a run is a note naming where, not a line on
    the user's terminal."""
    import warnings

    from lem.drive import driver

    original = driver.Driver.stress

    def warn(self, eq):
        np.divide(np.zeros(1), np.zeros(1))  # 0/0: 'invalid value encountered in divide'
        return original(self, eq)

    monkeypatch.setattr(driver.Driver, "stress", warn)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning reaching the caller fails the test
        ds = run_scene(load_scene(None, ["lattice.nx=6", "lattice.ny=6", "loading.steps=2"]))
    names = ds.attrs["note_names"].split()
    assert names.count("numerical_warning") == 1
    assert "invalid value encountered in divide" in ds.attrs["notes"]
