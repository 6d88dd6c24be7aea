"""Checkpoints and resumes (lem.drive.checkpoint): a run resumed from any checkpoint, or killed
by SIGKILL at a random moment and resumed, gives bit for bit the uninterrupted run's result."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from lem import load_scene, simulate, to_dataset
from lem.drive import checkpoint as ck
from lem.cli import main
from lem.solve.factor import SERIAL_BELOW

TIMING = ("step_wall_time", "wall_time_s")
WRITE = ck.Checkpoint.save  # the only entries two runs may differ in

# every method and load path, with breaks before the checkpoints the tests take
SCENES = {
    "linear": ["lattice.nx=30", "lattice.ny=30", "lattice.alpha=0.3", "element.threshold=0.01",
               "loading.max_strain=0.03", "loading.steps=120", "solver.method=linear"],
    "event": ["lattice.nx=30", "lattice.ny=30", "lattice.alpha=0.3", "element.threshold=0.01",
              "element.threshold_spread=0.2", "loading.max_strain=0.05",
              "failure.rule=most-critical", "failure.stop_stress_ratio=0.05",
              "solver.method=event"],
    "event-path": ["lattice.nx=24", "lattice.ny=24", "lattice.alpha=0.3",
                   "element.threshold_spread=0.4", "loading.max_strain=0.03",
                   "loading.path=[0.0064, 0.0, 0.03]", "failure.rule=most-critical",
                   "solver.method=event"],
    "linear-path": ["lattice.nx=24", "lattice.ny=24", "lattice.alpha=0.3",
                    "element.threshold_spread=0.4", "loading.max_strain=0.03",
                    "loading.steps=100", "loading.path=[0.0064, 0.0, 0.03]",
                    "solver.method=linear"],
    "cg": ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", "lattice.seed=5",
           "element.threshold=0.01", "loading.max_strain=0.02", "loading.steps=50",
           "solver.method=cg"],
    "newton": ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", "element.type=beam",
               "element.threshold=0.001", "loading.mode=compression", "loading.max_strain=0.03",
               "loading.steps=40", "solver.method=newton"],
    "dynamic": ["lattice.nx=10", "lattice.ny=10", "lattice.alpha=0.3", "element.threshold=0.01",
                "loading.max_strain=0.02", "loading.steps=30", "solver.method=dynamic"],
    "fuse-event": ["lattice.nx=24", "lattice.ny=24", "lattice.alpha=0.3", "element.type=fuse",
                   "element.threshold=0.01", "element.threshold_spread=0.3",
                   "loading.max_strain=0.05", "failure.rule=most-critical",
                   "solver.method=event"],
    # softening facets whose G_F is projected at their onset (state the replay needs)
    "facet-projected": ["lattice.nx=16", "lattice.ny=16", "lattice.kind=random",
                        "element.type=facet", "element.youngs_modulus=30000",
                        "element.threshold=3", "element.fracture_energy=0.003", "element.teeth=2",
                        "element.fracture_area=projected", "failure.rule=most-critical",
                        "failure.stop_stress_ratio=0.05", "solver.method=event"],
    "granular": ["lattice.nx=30", "lattice.ny=30", "packing.particles=6", "matrix.fraction=0.5",
                 "phases.particle_matrix.threshold=0.002", "loading.max_strain=0.02",
                 "loading.steps=60", "solver.method=linear"],
    "beam-particle": ["lattice.nx=40", "lattice.ny=46", "model.type=beam-particle",
                      "element.type=beam", "element.threshold=0.001", "packing.particles=30",
                      "loading.mode=compression", "loading.max_strain=0.01",
                      "loading.steps=40", "solver.method=newton"],
}


def assert_same_result(a: xr.Dataset, b: xr.Dataset) -> None:
    """Every variable, coordinate and attribute bit for bit, but the wall times."""
    assert set(a.variables) == set(b.variables)
    for name in a.variables:
        if name not in TIMING:
            x, y = a[name].values, b[name].values
            same = (np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f"
                    else np.array_equal(x, y))
            assert same, f"{name} differs"
    for key in set(a.attrs) | set(b.attrs):
        if key not in TIMING:
            assert str(a.attrs.get(key)) == str(b.attrs.get(key)), f"attribute {key} differs"


class KeepOne:
    """Checkpoint.save replaced: counts the checkpoints a run offers and writes only the
    ``keep``-th (so a resume can start from any one of them)."""

    def __init__(self, monkeypatch, keep=None):
        self.calls, self.keep, self.saved = 0, keep, None

        def save(checkpoint, state):
            self.calls += 1
            if self.calls == self.keep:
                WRITE(checkpoint, state)
                self.saved = dict(state)

        monkeypatch.setattr(ck.Checkpoint, "save", save)


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c == "dynamic"
                                  else c for c in SCENES])  # dynamic: 8 s, in CI
def test_resume_from_any_checkpoint_is_bit_for_bit(case, tmp_path, monkeypatch):
    scene = load_scene(None, SCENES[case])
    path = tmp_path / "run.checkpoint.npz"
    counter = KeepOne(monkeypatch)
    reference = to_dataset(simulate(scene, checkpoint=path, checkpoint_every=1e-12))
    assert counter.calls >= 4 and not path.exists()
    rng = np.random.default_rng(sum(map(ord, case)))
    n = counter.calls
    for keep in sorted({3 * n // 4, int(rng.integers(n // 2, n + 1))}):
        kept = KeepOne(monkeypatch, keep)
        simulate(scene, checkpoint=path, checkpoint_every=1e-12)
        assert path.is_file() and kept.saved is not None
        # taken after breaks: the factor's state had to be remade, not made afresh
        assert kept.saved["n_broken"] > 0
        resumed = to_dataset(simulate(scene, checkpoint=path, resume=True,
                                      checkpoint_every=0))
        assert_same_result(reference, resumed)


def test_a_fresh_factor_would_not_be_bit_for_bit(tmp_path, monkeypatch):
    """The control of the test above: a resume that refactors the damaged network afresh,
    instead of redoing the last factorisation and the low-rank updates since, differs."""
    from lem.solve.updates import LinearSystem

    scene = load_scene(None, SCENES["event"])
    path = tmp_path / "run.checkpoint.npz"
    reference = to_dataset(simulate(scene))
    KeepOne(monkeypatch, 40)
    simulate(scene, checkpoint=path, checkpoint_every=1e-12)
    original = LinearSystem.restore

    def fresh(system, state, break_to):
        # the replay from its last count alone: a fresh factorisation of the damaged network
        # instead of the run's last factorisation and its updates since (other round-off)
        state = dict(state, replay=state["replay"][-1:])
        original(system, state, break_to)

    monkeypatch.setattr(LinearSystem, "restore", fresh)
    resumed = to_dataset(simulate(scene, checkpoint=path, resume=True, checkpoint_every=0))
    with pytest.raises(AssertionError, match="differs"):
        assert_same_result(reference, resumed)


def _lem(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "lem.cli", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def _overrides(case):
    return [a for item in SCENES[case] for a in ("--set", item)]


# bigger than the in-process cases: the killed run must still be going when the kill comes
KILLED = {
    "linear": ["--set", "lattice.nx=70", "--set", "lattice.ny=70", "--set",
               "loading.steps=300"],
    "event": ["--set", "lattice.nx=70", "--set", "lattice.ny=70"],
}


@pytest.mark.slow
@pytest.mark.parametrize("case", list(KILLED))
def test_sigkill_then_resume_is_bit_for_bit(case, tmp_path):
    """A run killed (SIGKILL) at a random moment and resumed with ``lem run --resume``: the
    uninterrupted run's result, bit for bit, and no checkpoint left."""
    scene = tmp_path / "s.yaml"
    scene.write_text("{}\n")
    args = [*_overrides(case), *KILLED[case]]
    ref_out, out = tmp_path / "ref.nc", tmp_path / "run.nc"
    t0 = time.perf_counter()
    ref = _lem("run", scene, "-o", ref_out, "--checkpoint-every", 0, *args)
    assert ref.wait() == 0, ref.stderr.read().decode()
    wall = time.perf_counter() - t0
    saved = ck.checkpoint_path(out)
    run = _lem("run", scene, "-o", out, "--checkpoint-every", 1e-9, *args)
    while not saved.exists():
        assert run.poll() is None, "the run ended before its first checkpoint"
        time.sleep(0.01)
    delay = np.random.default_rng(sum(map(ord, case))).uniform(0.05, 0.25) * wall
    time.sleep(delay)
    assert run.poll() is None, "the run ended before the kill: make the scene longer"
    run.send_signal(signal.SIGKILL)
    assert run.wait() == -signal.SIGKILL and not out.exists()
    with np.load(saved) as data:
        state = json.loads(str(data[ck.META]))["state"]
    assert state["n_broken"] > 0 or case == "linear"
    resume = _lem("run", scene, "-o", out, "--resume", *args)
    assert resume.wait() == 0, resume.stderr.read().decode()
    assert "resuming from" in resume.stderr.read().decode()
    assert not saved.exists()
    assert_same_result(xr.open_dataset(ref_out), xr.open_dataset(out))


def test_resume_refuses_what_is_not_its_checkpoint(tmp_path, capsys):
    scene = tmp_path / "s.yaml"
    scene.write_text("lattice: {nx: 8, ny: 8}\nloading: {steps: 20}\n")
    out = tmp_path / "r.nc"
    assert main(["run", str(scene), "-o", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "no checkpoint" in err and "r.nc.checkpoint.npz" in err and not out.exists()
    # a checkpoint of this scene at 20 steps, resumed with another number of steps
    state = load_scene(scene)
    saver = ck.Checkpoint(ck.checkpoint_path(out), 1e-12,
                          ck.run_identity(state, "linear"))
    saver.save({"n_broken": 0})
    assert main(["run", str(scene), "-o", str(out), "--resume", "--set",
                 "loading.steps=30"]) == 2
    err = capsys.readouterr().err
    assert "another scene" in err and "loading.steps" in err and "20" in err and "30" in err
    # not a checkpoint at all
    ck.checkpoint_path(out).write_text("not an npz\n")
    assert main(["run", str(scene), "-o", str(out), "--resume"]) == 2
    assert "not a lem checkpoint" in capsys.readouterr().err
    assert main(["run", str(scene), "-o", str(out), "--checkpoint-every", "-1"]) == 2
    assert "--checkpoint-every" in capsys.readouterr().err


def test_a_short_run_leaves_no_checkpoint(tmp_path, monkeypatch):
    """By default a checkpoint comes every DEFAULT_EVERY seconds: a short run writes none; one
    that wrote some removes the last once its result is whole."""
    scene = tmp_path / "s.yaml"
    scene.write_text("lattice: {nx: 8, ny: 8}\nloading: {steps: 20}\n")
    counter = KeepOne(monkeypatch)
    assert main(["run", str(scene), "-o", str(tmp_path / "a.nc")]) == 0
    assert counter.calls == 0
    monkeypatch.undo()
    assert main(["run", str(scene), "-o", str(tmp_path / "b.nc"),
                 "--checkpoint-every", "1e-9"]) == 0
    assert not ck.checkpoint_path(tmp_path / "b.nc").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc", "b.nc", "s.yaml"]


@pytest.mark.slow
@pytest.mark.parametrize("n", [30, 60])
def test_processes_of_one_scene_agree_bit_for_bit(n, tmp_path):
    """Three processes of a Newton scene: one result. With PARDISO's default parallel
    factorisation about one run in three of the 30^2 scene differed in the last bits (the
    factor's scheduling); lem.solve.factor asks for the two-level one, and runs factors below
    SERIAL_BELOW unknowns on one thread: 30^2 beams (2,700) on one, 60^2 (10,800) on all."""
    assert 3 * 30 ** 2 < SERIAL_BELOW < 3 * 60 ** 2
    scene = tmp_path / "s.yaml"
    scene.write_text("{}\n")
    args = ["--set", f"lattice.nx={n}", "--set", f"lattice.ny={n}", "--set", "lattice.alpha=0.3",
            "--set", "element.type=beam", "--set", "loading.mode=compression",
            "--set", "loading.max_strain=0.03", "--set", "loading.steps=40",
            "--set", "solver.method=newton"]
    runs = [_lem("run", scene, "-o", tmp_path / f"{i}.nc", *args) for i in range(3)]
    for run in runs:
        assert run.wait() == 0, run.stderr.read().decode()
    first = xr.open_dataset(tmp_path / "0.nc")
    for i in (1, 2):
        assert_same_result(first, xr.open_dataset(tmp_path / f"{i}.nc"))
