"""Looking at results: ``lem plot RUN.nc`` draws a run of every test (its load curve with the
breaks and the peak, the crack, the damage map; the force network and densities of a
granular sample), and a sweep's figure draws every dim it varies, not its first slice."""

import io
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from conftest import drawn
from lem import run_scene
from lem.cli import main


RUNS = {
    "tension": ["lattice.alpha=0.3", "solver.method=event", "failure.rule=most-critical"],
    "confined": ["loading.mode=compression", "loading.confinement=0.001"],
    "shear": ["loading.mode=shear", "loading.max_strain=0.05"],
    "brazilian": ["loading.mode=brazilian", "lattice.ny=22", "loading.max_strain=0.05"],
    "bending": ["loading.mode=bending", "lattice.ny=8", "lattice.nx=30",
                "lattice.notch=[0.5, 0, 0.5, 0.3]", "loading.max_strain=0.05"],
    "four-point": ["loading.mode=four-point", "lattice.ny=8", "lattice.nx=30",
                   "loading.max_strain=0.05"],
    "fuse": ["element.type=fuse", "loading.max_strain=0.05"],
    "granular": ["lattice.nx=24", "lattice.ny=24", "packing.particles=6",
                 "phases.particle.stiffness=5", "loading.mode=compression"],
    "cell": ["lattice.periodic=xy", "lattice.alpha=0.2"],
}


@pytest.mark.parametrize("name", list(RUNS))
def test_lem_plot_draws_a_run_of_every_test(tmp_path, capsys, monkeypatch, name):
    result, png = tmp_path / f"{name}.nc", tmp_path / f"{name}.png"
    keys = ["lattice.nx=20", "lattice.ny=20", "loading.steps=40", *RUNS[name]]
    monkeypatch.setattr(sys, "stdin", io.StringIO("{}"))
    assert main(["run", "-", "-o", str(result),
                 *[a for k in keys for a in ("--set", k)]]) == 0
    capsys.readouterr()
    assert main(["plot", str(result)]) == 0
    out = capsys.readouterr().out
    assert drawn(png) and f"wrote {png}" in out
    assert "(b) crack:" in out and ("(d) force network" in out) == (name == "granular")
    assert ("damage map" in out) == (name != "cell")


def test_lem_plot_refuses_what_is_not_a_run(tmp_path):
    other = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", [1.0])}).to_netcdf(other)
    for args, words in (([str(other)], "not a lem run result"),
                        ([str(tmp_path / "none.nc")], "cannot read"),
                        ([str(other), "-o", str(tmp_path / "p.pdf")], "ending in .png")):
        out = subprocess.run([sys.executable, "-m", "lem.cli", "plot", *args],
                             capture_output=True, text=True)
        assert out.returncode == 2 and words in out.stderr


def test_a_sweep_figure_draws_every_varied_key(tmp_path, monkeypatch):
    """A sweep over nx, element.threshold_spread and element.threshold: nx on the x axis, a
    line for each spread, a column of panels for each threshold; every point drawn."""
    from lem.studies import plotting
    from lem.studies.sweep import collect, point_scene, points

    sweep = {"nx": [8, 10], "seeds": [1, 2], "loading": {"steps": 20, "max_strain": 0.03},
             "vary": {"element.threshold_spread": [0.0, 0.4], "element.threshold": [0.01, 0.02]}}
    runs = {p: run_scene(point_scene({}, sweep, p)) for p in points(sweep)}
    ds = collect("spread", sweep, {}, runs)
    drawn_axes = []
    monkeypatch.setattr(plotting, "save_figure",
                        lambda fig, *a, **k: drawn_axes.extend(fig.axes))
    plotting.plot_curves(ds, None, tmp_path / "s.png", tmp_path / "s.pdf", "t")
    assert len(drawn_axes) == 4  # modulus and strength, for each threshold
    titles = [ax.get_title() for ax in drawn_axes]
    assert sum("threshold" in t for t in titles) == 4
    for ax in drawn_axes:
        labels = ax.get_legend_handles_labels()[1]
        assert {"threshold_spread = 0", "threshold_spread = 0.4"} <= set(labels), labels
    # the strengths differ with the threshold: the panels show different data
    strengths = [float(np.nanmean(ds.failure_stress.sel(threshold=t)))
                 for t in (0.01, 0.02)]
    assert strengths[1] == pytest.approx(2 * strengths[0], rel=0.05)
