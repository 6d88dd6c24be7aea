"""Command line, result contract, bad input, atomic writes, determinism."""

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import lem
from lem import run_scene
from lem.errors import SceneError
from lem.cli import main
from lem.atomic import write_atomic

SMALL = ["--set", "lattice.nx=10", "--set", "lattice.ny=10", "--set", "loading.steps=20",
         "--set", "loading.max_strain=0.03"]


def test_run_writes_the_contract(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("lattice: {nx: 12, ny: 10, alpha: 0.2, seed: 4}\nloading: {steps: 30}\n"
                     "element: {threshold: 0.01}\n")
    out = tmp_path / "r.nc"
    assert main(["run", str(scene), "-o", str(out), "--set", "loading.max_strain=0.03"]) == 0
    ds = xr.open_dataset(out)
    for name in ("young_modulus", "poisson_ratio", "failure_stress", "failure_strain"):
        assert ds[name].dims == () and np.isfinite(ds[name])
    for name in ("strain", "stress", "n_broken", "iterations", "residual", "converged"):
        assert ds[name].dims == ("step",)
    for name in ("x", "y", "ux", "uy"):
        assert ds[name].dims == ("node",) and ds.sizes["node"] == 12 * 10 - 5
    for name in ("node_i", "node_j", "broken_step"):
        assert ds[name].dims == ("element",)
    for name, var in ds.variables.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    resolved = json.loads(ds.attrs["scene"])
    assert resolved["lattice"]["alpha"] == 0.2 and resolved["loading"]["max_strain"] == 0.03
    assert resolved["solver"]["method"] == "auto" and ds.attrs["solver_method"] == "linear"
    assert ds.attrs["solver_method_reason"]


def test_same_scene_and_seed_give_the_same_result_bit_for_bit(scene):
    sc = scene("lattice.nx=14", "lattice.ny=12", "lattice.alpha=0.4", "lattice.beta=0.1",
               "lattice.seed=7", "loading.steps=30", "loading.max_strain=0.03")
    a, b = run_scene(sc), run_scene(sc)
    for name in ("x", "y", "ux", "uy", "stress", "broken_step"):
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True)
    c = run_scene(scene("lattice.nx=14", "lattice.ny=12", "lattice.alpha=0.4",
                        "lattice.beta=0.1", "lattice.seed=8", "loading.steps=30",
                        "loading.max_strain=0.03"))
    assert not np.array_equal(a.x.values, c.x.values)


BAD = [
    ("lattice.alpha=0.7", "lattice.alpha"),
    ("lattice.alpha=-0.1", "lattice.alpha"),
    ("lattice.beta=1.0", "lattice.beta"),
    ("lattice.nx=1", "lattice.nx"),
    ("lattice.ny=0", "lattice.ny"),
    ("lattice.nx=10.5", "lattice.nx"),
    ("lattice.nx=abc", "lattice.nx"),
    ("element.stiffness=0", "element.stiffness"),
    ("element.stiffness=-1", "element.stiffness"),
    ("element.threshold=-1", "element.threshold"),
    ("element.type=plate", "element.type"),
    ("loading.mode=torsion", "loading.mode"),
    ("loading.path=[0.5]", "loading.path"),
    ("solver.method=simplex", "solver.method"),
    ("lattice.colour=red", "lattice.colour"),
    ("lattice.notch=[0, 0.5, 2, 0.5]", "lattice.notch"),
    ("loading.steps=true", "loading.steps"),
]


@pytest.mark.parametrize("override, key", BAD)
def test_bad_value_names_the_key_and_writes_nothing(tmp_path, capsys, monkeypatch, override,
                                                    key):
    monkeypatch.setattr(sys, "stdin", io.StringIO("{}"))  # '-': the scene from stdin
    out = tmp_path / "r.nc"
    assert main(["run", "-", "-o", str(out), "--set", override]) == 2
    err = capsys.readouterr().err
    assert key in err and "allowed" in err
    assert not out.exists() and not list(tmp_path.iterdir())


@pytest.mark.parametrize("text, key", [("lattice: {nx: 10}\nmesh: {}\n", "mesh"),
                                       ("lattice: [1, 2]\n", "lattice"),
                                       ("lattice: {nx: 10\n", "not valid YAML"),
                                       ("- 1\n- 2\n", "mapping")])
def test_bad_scene_file(tmp_path, capsys, text, key):
    scene = tmp_path / "s.yaml"
    scene.write_text(text)
    out = tmp_path / "r.nc"
    assert main(["run", str(scene), "-o", str(out)]) == 2
    assert key in capsys.readouterr().err
    assert not out.exists()


def test_missing_scene_file(tmp_path, capsys):
    assert main(["run", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "r.nc")]) == 2
    assert "cannot read scene file" in capsys.readouterr().err
    assert not (tmp_path / "r.nc").exists()


def test_console_script_exit_codes(tmp_path):
    bad = subprocess.run([sys.executable, "-m", "lem.cli", "run", "-", "-o",
                          str(tmp_path / "x.nc"), "--set", "lattice.beta=2"],
                         capture_output=True, text=True, input="{}")
    assert bad.returncode == 2 and "lattice.beta" in bad.stderr
    assert not (tmp_path / "x.nc").exists()
    unconverged = subprocess.run([sys.executable, "-m", "lem.cli", "run", "-", "-o",
                                  str(tmp_path / "u.nc"), *SMALL, "--set", "solver.method=cg",
                                  "--set", "solver.preconditioner=none",
                                  "--set", "solver.max_iter=2"], capture_output=True, text=True,
                                 input="{}")
    assert unconverged.returncode == 3 and "not converged" in unconverged.stderr
    assert xr.open_dataset(tmp_path / "u.nc").attrs["converged"] == 0
    helptext = subprocess.run([sys.executable, "-m", "lem.cli", "--help"],
                              capture_output=True, text=True).stdout
    for word in ("young_modulus", "broken_step", "alpha", "most-critical"):
        assert word in helptext


def test_scene_from_stdin(tmp_path):
    out = subprocess.run([sys.executable, "-m", "lem.cli", "run", "-", "-o", str(tmp_path / "s.nc"),
                          "--progress", "off"], capture_output=True, text=True,
                         input="lattice: {nx: 6, ny: 7}\nloading: {steps: 2}\n")
    assert out.returncode == 0, out.stderr
    assert json.loads(xr.open_dataset(tmp_path / "s.nc").attrs["scene"])["lattice"]["ny"] == 7


@pytest.mark.parametrize("text", ["", "# only a comment\n"])
def test_empty_scene_is_refused_by_name(tmp_path, capsys, text):
    scene = tmp_path / "empty.yaml"
    scene.write_text(text)
    assert main(["run", str(scene), "-o", str(tmp_path / "r.nc")]) == 2
    err = capsys.readouterr().err
    assert "scene file" in err and "empty.yaml" in err and "is empty" in err and "{}" in err
    assert not (tmp_path / "r.nc").exists()


def test_wrong_file_kinds_are_refused_by_name(tmp_path, capsys):
    scene = tmp_path / "s.yaml"
    scene.write_text("lattice: {nx: 6, ny: 6}\nloading: {steps: 1}\n")
    result = tmp_path / "r.nc"
    assert main(["run", str(scene), "-o", str(result), "--progress", "off"]) == 0
    capsys.readouterr()
    # a run result given as the packing
    assert main(["run", str(scene), "-o", str(tmp_path / "x.nc"), "--packing", str(result)]) == 2
    assert f"'{result}' is a lem run result, not a packing file" in capsys.readouterr().err
    # a YAML file given where a netCDF file is read
    assert main(["run", str(scene), "-o", str(tmp_path / "x.nc"), "--packing", str(scene)]) == 2
    assert "is not a netCDF file" in capsys.readouterr().err
    assert main(["export", str(scene), "--vtu", str(tmp_path / "v")]) == 2
    err = capsys.readouterr().err
    assert "s.yaml' is not a netCDF file" in err and "backend" not in err
    assert not (tmp_path / "x.nc").exists() and not (tmp_path / "v").exists()


def test_set_reaches_any_depth(tmp_path):
    from lem.scene import load_scene

    scene = tmp_path / "g.yaml"
    scene.write_text("lattice: {nx: 20, ny: 20}\npacking: {particles: 2}\n")
    s = load_scene(scene, ["phases.particle.stiffness=5", "phases.particle.threshold=0.5"])
    assert s.phases.given()["particle"] == {"stiffness": 5, "threshold": 0.5}
    with pytest.raises(SceneError, match="phases.particle.stifness"):
        load_scene(scene, ["phases.particle.stifness=5"])
    with pytest.raises(SceneError, match="'lattice.nx' holds 20, not a mapping"):
        load_scene(scene, ["lattice.nx.deep=1"])


def test_version_and_the_square_note(tmp_path):
    version = subprocess.run([sys.executable, "-m", "lem.cli", "--version"], capture_output=True,
                             text=True)
    assert version.returncode == 0 and version.stdout.strip() == f"lem {lem.__version__}"
    out = subprocess.run([sys.executable, "-m", "lem.cli", "run", "-", "-o", str(tmp_path / "n.nc"),
                          "--set", "lattice.nx=8", "--set", "loading.steps=1"],
                         capture_output=True, text=True, input="{}")
    assert out.returncode == 0
    assert "the lattice is 8 x 50 (nx x ny): --set changes only the key it names" in out.stderr
    both = subprocess.run([sys.executable, "-m", "lem.cli", "run", "-", "-o", str(tmp_path / "m.nc"),
                           "--set", "lattice.nx=8", "--set", "lattice.ny=8",
                           "--set", "loading.steps=1"], capture_output=True, text=True,
                          input="{}")
    assert both.returncode == 0 and "nx x ny" not in both.stderr


@pytest.mark.parametrize("method", ["linear", "event"])
def test_progress_line(tmp_path, method):
    """Steps: a bar with the step count, strain, stress, broken count, elapsed and ETA; events:
    the event count without a made-up denominator; the line ends before the summary."""
    out = subprocess.run([sys.executable, "-m", "lem.cli", "run", "-", "-o", str(tmp_path / "p.nc"),
                          "--progress", "on", *SMALL, "--set", f"solver.method={method}"],
                         capture_output=True, input=b"{}")  # bytes: text mode reads \r as \n
    assert out.returncode == 0, out.stderr
    last = out.stderr.decode().split("\r")[-1].split("lem: note:")[0]
    assert last.endswith("\n")
    broken = int(xr.open_dataset(tmp_path / "p.nc").n_broken.values[-1])
    assert f"broken {broken}" in last and "stress" in last and "elapsed" in last
    if method == "linear":
        status = xr.open_dataset(tmp_path / "p.nc").attrs["status"]  # "... at step 9"
        assert f"step {status.rsplit('step ', 1)[1]}/20" in last
        assert re.search(r"elapsed, ETA \d+:\d\d", last)
    else:
        assert "event " in last and "/" not in last.split("event ")[1].split()[0]
        assert "(max_strain" in last


def test_write_is_atomic(tmp_path, monkeypatch, scene):
    ds = run_scene(scene("lattice.nx=6", "lattice.ny=6", "loading.steps=2"))
    out = tmp_path / "r.nc"

    def boom(self, path, **kw):
        with open(path, "wb") as fh:
            fh.write(b"half a file")
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(ds, out)
    assert list(tmp_path.iterdir()) == []
    monkeypatch.undo()
    write_atomic(ds, out)
    assert xr.open_dataset(out).sizes["step"] == 3


def test_json_schema_mirrors_the_scene_table():
    """The workflow validates configs with this schema: same keys, defaults and bounds, one
    definition per section ($defs) that the scene refers to."""
    import jsonschema

    from lem.scene import SPEC, json_schema

    schema = json_schema()
    defs = schema["$defs"]
    assert defs["scene"]["additionalProperties"] is False
    for section, keys in SPEC.items():
        assert defs["scene"]["properties"][section] == {"$ref": f"#/$defs/scene_{section}"}
        props = defs[f"scene_{section}"]["properties"]
        assert set(props) == set(keys)
        for name, key in keys.items():
            assert props[name]["default"] == key.default and props[name]["description"]
    alpha = defs["scene_lattice"]["properties"]["alpha"]
    assert alpha["minimum"] == 0 and alpha["maximum"] == 0.5
    assert defs["scene_lattice"]["properties"]["beta"]["exclusiveMaximum"] == 1
    check = jsonschema.Draft202012Validator(schema)
    assert check.is_valid({"lattice": {"alpha": 0.3, "notch": [[0, 0.5, 0.2, 0.5]]},
                           "phases": {"particle": {"stiffness": 10.0}}})
    for bad in ({"lattice": {"alpha": 0.7}}, {"lattice": {"notch": [0, 0.5, 2, 0.5]}},
                {"phases": {"particle": {"stifness": 1}}}, {"mesh": {}}):
        assert not check.is_valid(bad), bad


SCENES = sorted((Path(__file__).parents[1] / "scenes").glob("*.yaml"))


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.slow)
                                  if p.name.endswith("_paper.yaml") else p for p in SCENES],
                         ids=lambda p: p.name)
def test_shipped_scenes_run_clean(path, tmp_path):
    """A newcomer's first runs: every shipped scene runs to its end without a warning or a
    note (a note means the scene asks for less accuracy than its own run says it needs), but
    the granular ones' resolution note: they are meshed at about 10 spacings per diameter,
    enough for their contact forces, not for E within 5 % (docs/granular.md)."""
    out = subprocess.run([sys.executable, "-m", "lem.cli", "run", str(path), "-o",
                          str(tmp_path / "r.nc")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "warning" not in out.stderr, out.stderr
    notes = xr.open_dataset(tmp_path / "r.nc").attrs["notes"]
    if "granular" in path.name:
        assert notes.startswith("coarse granular mesh:") and " | " not in notes, notes
        assert "contact forces are at Pearson >= 0.95" in notes
    else:
        assert notes == "" and "note:" not in out.stderr, out.stderr


def test_output_must_be_a_new_netcdf_file(tmp_path, capsys):
    """-o ends in .nc and is none of the run's inputs: a run never overwrites what made it."""
    scene = tmp_path / "s.yaml"
    scene.write_text("lattice: {nx: 6, ny: 6}\n")
    before = scene.read_text()
    for output, words in ((str(scene), "ending in .nc"), (str(tmp_path / "r.txt"), ".nc")):
        assert main(["run", str(scene), "-o", output]) == 2
        assert words in capsys.readouterr().err
    named = tmp_path / "s.nc"  # a scene file that happens to end in .nc
    named.write_text(before)
    assert main(["run", str(named), "-o", str(named)]) == 2
    assert "is an input of this run" in capsys.readouterr().err
    packing = tmp_path / "p.csv"
    packing.write_text("x,y,r\n1,1,0.5\n")
    assert main(["run", str(scene), "-o", str(packing), "--set",
                 f"packing.file={packing}"]) == 2
    assert scene.read_text() == before and named.read_text() == before


@pytest.mark.parametrize("args, guess", [
    (["--set", "lattice.nxx=3"], "did you mean 'lattice.nx'?"),
    (["--set", "element.threshold_sprad=0.3"], "did you mean 'element.threshold_spread'?"),
    (["--set", "latice.nx=3"], "did you mean 'lattice'?"),
])
def test_a_typo_is_answered_with_the_key_meant(tmp_path, capsys, monkeypatch, args, guess):
    monkeypatch.setattr(sys, "stdin", io.StringIO("{}"))
    assert main(["run", "-", "-o", str(tmp_path / "r.nc"), *args]) == 2
    err = capsys.readouterr().err
    assert guess in err and err.count("\n") == 1


def test_the_summary_line_gives_each_tests_headline_numbers(tmp_path, capsys, monkeypatch):
    """One line per run with the numbers of its test (a Brazilian test's splitting strength,
    a bent beam's flexural strength, a confined run's bulk modulus), and the geometry a reader
    needs in the result's attributes."""
    cases = {
        "brazilian": (["loading.mode=brazilian", "lattice.nx=20", "lattice.ny=22"],
                      ("disk_stiffness", "tensile_strength", "peak_load"), ("contact_width",)),
        "bending": (["loading.mode=bending", "lattice.nx=30", "lattice.ny=8",
                     "lattice.notch=[0.5, 0, 0.5, 0.25]"],
                    ("bending_stiffness", "flexural_strength", "peak_bending_load"),
                    ("span", "depth", "notch_depth")),
        "confined": (["loading.mode=compression", "loading.confinement=0.001",
                      "lattice.nx=10", "lattice.ny=10"],
                     ("young_modulus", "bulk_modulus", "nu", "failure_stress"), ()),
    }
    for name, (keys, shown, attrs) in cases.items():
        out = tmp_path / f"{name}.nc"
        sets = [a for k in [*keys, "loading.steps=20"] for a in ("--set", k)]
        monkeypatch.setattr(sys, "stdin", io.StringIO("{}"))
        assert main(["run", "-", "-o", str(out), *sets]) in (0, 3)
        line = capsys.readouterr().out
        assert all(f"{n} = " in line for n in shown), line
        ds = xr.open_dataset(out)
        assert all(a in ds.attrs for a in attrs), ds.attrs
    ds = xr.open_dataset(tmp_path / "bending.nc")
    assert ds.attrs["span"] == pytest.approx(0.8 * 29)
    assert ds.attrs["notch_depth"] == pytest.approx(0.25 * 7 * np.sqrt(3) / 2)
    assert ds.attrs["depth"] == pytest.approx(8 * np.sqrt(3) / 2 - ds.attrs["notch_depth"])
