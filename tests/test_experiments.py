"""Published experiments shipped as data (lem.reference.experiments) and the figure that
predicts them (lem.studies.experiment): the band is the file's, the comparison classifies
every way it can, the cohesive crack with the published material misses by what
docs/experiments.md says and the lattice by what the default sweep gives."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from lem import run_scene, scene_from_dict
from lem.elements.softening import CORNERS
from lem.reference.cohesive_beam import notched_beam
from lem.reference.experiments import CLASSES, DATA, compare, experiment

ROOT = Path(__file__).resolve().parents[1]
GREGOIRE = experiment("gregoire2013_d50_a05")


def test_the_band_is_the_files_rows_and_every_peak_lies_in_its_maxima():
    """Read with the csv module, not the reader: the band keeps the rows whose CMOD
    increases (all but the second of 5708) and its peak interval is the columns' maxima."""
    with open(DATA / GREGOIRE.file, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:]
    table = np.array(rows, dtype=float)
    assert table.shape == (5708, 3)
    cmod, low, high = GREGOIRE.band()
    assert cmod.size == 5707 and np.all(np.diff(cmod) > 0)
    assert np.all(low <= high)
    assert GREGOIRE.peak_band() == (table[:, 1].max(), table[:, 2].max()) == (932.77, 1113.94)
    # the table of docs/experiments.md: the peaks' half-width and the band at the openings
    assert (1113.94 - 932.77) / (1113.94 + 932.77) == pytest.approx(0.0885, abs=5e-5)
    edges = [np.interp([0.05, 0.1, 0.15, 0.2], cmod, edge) for edge in (low, high)]
    assert np.round(edges[0]).tolist() == [637, 381, 257, 169]
    assert np.round(edges[1]).tolist() == [897, 644, 528, 412]
    assert not cmod.flags.writeable  # shared by every caller


def test_the_mixed_mode_band_is_its_files_rows_to_where_both_edges_are_given():
    """garcia2012_mixed_mode: every tenth of pypd's rows where both edges are given (5075, to
    CMOD 0.1273 mm), its peaks in [4893.85, 5404.85] N; where the file's two columns cross
    the band is their lowest and highest; the openings past the band's last row are NaN
    edges, not its end values."""
    from lem.studies.experiment import edge_at

    exp = experiment("garcia2012_mixed_mode")
    with open(DATA / exp.file, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:]
    assert np.array(rows, dtype=float).shape == (5075, 3)
    cmod, low, high = exp.band()
    assert cmod.size == 5075 and np.all(np.diff(cmod) > 0) and np.all(low <= high)
    assert cmod[-1] == pytest.approx(0.1272590227, abs=1e-10)
    assert exp.peak_band() == (4893.85, 5404.85)
    assert exp.geometry() == (250.0, 80.0, 200.0, 20.0, 50.0) and exp.offset == -50.0
    # the first rows' two columns cross (the digitised curves' start): lowest and highest
    assert (np.array(rows, dtype=float)[:, 1] > np.array(rows, dtype=float)[:, 2]).any()
    assert np.isnan(edge_at(cmod, low)[2:]).all() and np.isfinite(edge_at(cmod, low)[:2]).all()


def test_the_fracture_energy_is_the_model_codes_estimate_from_the_compressive_strength():
    """G_F = 143.2 N/m is fib Model Code 2010's 73 f_cm^0.18 at f_cm = 42.3 MPa to four digits
    (docs/experiments.md): an estimate from a compressive strength, not a measured fracture
    energy."""
    assert 73 * 42.3 ** 0.18 / 1000 == pytest.approx(GREGOIRE.fracture_energy, abs=5e-5)


def test_compare_classifies_within_above_below_and_unreached():
    cmod, low, high = GREGOIRE.band()
    middle = 0.5 * (low + high)
    seen = set()
    for scale, expected in ((1.0, "within"), (1.5, "above"), (0.5, "below")):
        out = compare(GREGOIRE, cmod, scale * middle)
        assert out["peak_class"] == expected
        assert [row[5] for row in out["openings"]] == [expected] * 4
        assert [row[4] for row in out["openings"]] == pytest.approx([scale - 1] * 4, abs=1e-9)
        seen |= {out["peak_class"]}
    assert seen == set(CLASSES)
    short = cmod <= 0.12  # a curve that stops before the last two openings
    out = compare(GREGOIRE, cmod[short], middle[short])
    assert [row[5] for row in out["openings"]] == ["within", "within", "unreached",
                                                   "unreached"]
    assert np.isnan(out["openings"][2][1])


def test_the_cohesive_crack_with_the_published_material_misses_and_a_weaker_one_meets():
    """Without the lattice (h = 0.625 mm, Petersson's bilinear law, the 2.5 mm platen of the
    default sweep): the published material peaks at 1249.4 N, 22.1 % above the measured
    band's middle and 12.2 % above its highest peak, and stays 60-82 % above the band's
    middle after it (its elastic P / CMOD 84.78 kN/mm, the band's 73.0); with f_t x 0.734
    and G_F x 0.547 (least squares over the peak and the four openings, once: a fit to this
    curve, to locate the miss, not a prediction) the four post-peak loads fall within the band
    and the peak 10.2 % below its middle."""
    published = notched_beam(*GREGOIRE.geometry(), *GREGOIRE.material(), CORNERS["bilinear"],
                             h=0.625, platen=2.5)
    out = compare(GREGOIRE, published.cmod, published.load)
    cmod, low, high = GREGOIRE.band()
    early = (cmod >= 0.001) & (cmod <= 0.008)  # the elastic slopes: measured 14 % softer
    measured = np.polyfit(cmod[early], 0.5 * (low + high)[early], 1)[0]
    assert measured == pytest.approx(73.0e3, abs=50)
    assert published.load[1] / published.cmod[1] == pytest.approx(84.78e3, abs=50)
    assert published.resolved and out["peak"] == pytest.approx(1249.4, abs=0.1)
    assert out["peak_error"] == pytest.approx(0.221, abs=5e-4)
    assert out["peak"] / GREGOIRE.peak_band()[1] == pytest.approx(1.122, abs=5e-4)
    assert [row[5] for row in out["openings"]] == ["above"] * 4
    assert [row[4] for row in out["openings"]] == pytest.approx([0.604, 0.686, 0.693, 0.821],
                                                                abs=5e-4)
    e, nu, f_t, g_f = GREGOIRE.material()
    weaker = notched_beam(*GREGOIRE.geometry(), e, nu, 0.734 * f_t, 0.547 * g_f,
                          CORNERS["bilinear"], h=0.625, platen=2.5)
    out = compare(GREGOIRE, weaker.cmod, weaker.load)
    assert out["peak_error"] == pytest.approx(-0.102, abs=5e-4) and out["peak_class"] == "below"
    assert [row[5] for row in out["openings"]] == ["within"] * 4
    assert [row[4] for row in out["openings"]] == pytest.approx([0.070, 0.024, -0.016, -0.024],
                                                                abs=5e-4)


def test_a_beam_of_no_experiment_is_refused_naming_the_shipped_ones():
    from lem.studies.experiment import experiment_comparison

    ds = run_scene(scene_from_dict({
        "units": {"length": "mm", "force": "N"},
        "lattice": {"kind": "random", "width": 60.0, "height": 20.0, "spacing": 5.0,
                    "notch": [0.5, 0.0, 0.5, 0.2]},
        "element": {"type": "facet", "youngs_modulus": 30000.0, "poissons_ratio": 0.2,
                    "thickness": 10.0, "threshold": 3.0, "fracture_energy": 0.1,
                    "softening": "linear", "teeth": 5},
        "loading": {"mode": "bending", "span": 0.8, "contact": 2.0, "max_strain": 0.002},
        "failure": {"rule": "most-critical"}, "solver": {"method": "event"}}))
    with pytest.raises(ValueError, match=r"figure 'experiment': the beam .* is no shipped "
                       r"experiment's; shipped: gregoire2013_d50_a05: \(175.0, 50.0, 125.0"):
        experiment_comparison(("seed",), (1,), {}, {"a": ds}, {(0,): "a"})
    with pytest.raises(ValueError, match="experiment 'gregoir': no such experiment; shipped: "
                       "gregoire2013_d50_a05"):
        experiment("gregoir")


def _coarse_published_beam(**over):
    """The published beam on a coarse lattice (12.5 mm, 4 facets deep: a second), the
    scene's sections overridden by ``over``."""
    data = {"units": {"length": "mm", "force": "N"},
            "lattice": {"kind": "random", "width": 175.0, "height": 50.0, "spacing": 12.5,
                        "notch": [0.5, 0.0, 0.5, 0.5]},
            "element": {"type": "facet", "youngs_modulus": 37000.0, "poissons_ratio": 0.21,
                        "thickness": 50.0, "threshold": 3.9, "fracture_energy": 0.1432,
                        "softening": "bilinear", "teeth": 5},
            "loading": {"mode": "bending", "span": 125.0 / 175.0, "contact": 1.0,
                        "max_strain": 0.002},
            "failure": {"rule": "most-critical"}, "solver": {"method": "event"}}
    for section, keys in over.items():
        data[section] = {**data[section], **keys}
    return run_scene(scene_from_dict(data))


def test_the_experiment_wants_its_units_and_takes_any_law():
    """The shipped tests are in mm and N: a run of the same numbers in metres is refused by
    name; a brittle law has no cohesive crack to set beside it (NaN), not an error."""
    from lem.studies.experiment import experiment_comparison

    metres = _coarse_published_beam(units={"length": "m"})
    with pytest.raises(ValueError, match=r"the experiments are in mm and N; the sweep's units "
                       r"are \('m', 'N'\)"):
        experiment_comparison(("seed",), (1,), {}, {"a": metres}, {(0,): "a"})
    brittle = _coarse_published_beam(element={"softening": "brittle", "teeth": 1})
    variables, coords = experiment_comparison(("seed",), (1,), {}, {"a": brittle},
                                              {(0,): "a"})
    assert variables["as_published"][1][0] == 1
    assert np.isnan(variables["cohesive_peak_load"][1][0])
    assert np.isfinite(variables["peak_error"][1][0])
    assert coords["cohesive_row"][1].size == 0


@pytest.mark.slow
def test_the_default_sweep_predicts_the_beam_21_to_37_percent_high(tmp_path):
    """config.yaml's experiment_gregoire (2.5 mm, seeds 1 and 2; projected areas, stretched
    teeth), collected and drawn as the workflow does: the published material (as_published
    1), peaks 1403.6 and 1238.3 N (37.2 and 21.0 % above the band's middle), every post-peak
    load above the band, the lattice 1.057 times the cohesive crack; with the material the
    cohesive crack's fit locates, its peaks 0.7 % above and 11.0 % below the band's middle
    (docs/experiments.md)."""
    import xarray as xr
    import yaml

    from lem.studies.experiment import experiment_comparison
    from lem.studies.experiment_plots import plot_experiment
    from lem.studies.sweep import point_scene, points

    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    sweep = config["sweeps"]["experiment_gregoire"]
    runs = {p: run_scene(point_scene(config["defaults"], sweep, p)) for p in points(sweep)}
    assert len(runs) == 2
    variables, coords = experiment_comparison(("seed",), (2,), {}, runs,
                                              {(k,): p for k, p in enumerate(runs)})
    assert list(variables["as_published"][1]) == [1, 1]
    assert variables["predicted_peak_load"][1] == pytest.approx([1403.6, 1238.3], abs=0.1)
    assert variables["peak_error"][1] == pytest.approx([0.372, 0.210], abs=5e-4)
    assert list(variables["peak_class"][1]) == ["above", "above"]
    assert (variables["post_peak_class"][1] == "above").all()
    assert variables["cohesive_peak_load"][1] == pytest.approx([1249.4] * 2, abs=0.1)
    ratio = variables["predicted_peak_load"][1].mean() / 1249.45
    assert ratio == pytest.approx(1.057, abs=5e-4)
    # the material the cohesive crack's fit locates (f_t 2.86 MPa, G_F 78 N/m; not the
    # published one: as_published 0): the lattice's peaks inside the band and below it
    fitted = {"element": {**sweep["element"], "threshold": 2.86, "fracture_energy": 0.078}}
    others = {p: run_scene(point_scene(config["defaults"], {**sweep, **fitted}, p))
              for p in points(sweep)}
    moved, _ = experiment_comparison(("seed",), (2,), {}, others,
                                     {(k,): p for k, p in enumerate(others)})
    assert list(moved["as_published"][1]) == [0, 0]
    assert moved["peak_error"][1] == pytest.approx([0.007, -0.110], abs=5e-4)
    assert list(moved["peak_class"][1]) == ["within", "below"]
    assert list(moved["post_peak_class"][1][0]) == ["above", "within", "within", "within"]
    assert list(moved["post_peak_class"][1][1]) == ["within"] * 4
    ds = xr.Dataset({k: (d, v, a) for k, (d, v, a) in variables.items()},
                    coords={k: (d, v, a) for k, (d, v, a) in coords.items()})
    ds.to_netcdf(tmp_path / "experiment.nc")
    plot_experiment(xr.open_dataset(tmp_path / "experiment.nc"), list(runs.values()),
                    tmp_path / "e.png", tmp_path / "e.pdf", "experiment_gregoire")
    assert (tmp_path / "e.png").stat().st_size > 10_000


@pytest.mark.slow  # one 5 mm beam (3 s); in CI
def test_the_mixed_mode_beam_is_predicted_and_its_crack_turns_to_the_load():
    """config.yaml's experiment_garcia (5 mm, seed 1): the run's notch is the experiment's (50
    mm off mid-span, 20 mm deep), the lattice peaks at 5944.2 N, 15.4 % above the band's middle,
    its loads at CMOD 0.05 and 0.1 mm 51.8 and 81.0 % above (the band stops at 0.127 mm: the
    last two unreached), no cohesive crack beside it; the crack leaves the notch towards the
    load point (mixed mode): its broken facets' mean x 9.4 mm nearer mid-span in the upper half
    of the beam than in the lower; its elastic P/CMOD 497 kN/mm (docs/experiments.md)."""
    import yaml

    from lem.studies.experiment import experiment_comparison, run_notch
    from lem.studies.sweep import point_scene, points

    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    sweep = config["sweeps"]["experiment_garcia"]
    runs = {p: run_scene(point_scene(config["defaults"], sweep, p)) for p in points(sweep)}
    (run,) = runs.values()
    assert run_notch(run) == pytest.approx((-50.0, 20.0), abs=1e-9)
    # the elastic slope at the mouth docs/experiments.md quotes (the band's middle: 504)
    assert abs(float(run.bending_load[1])) / float(run.cmod[1]) == pytest.approx(497e3, abs=500)
    variables, _ = experiment_comparison(("seed",), (1,), {}, runs, {(0,): next(iter(runs))})
    assert variables["peak_error"][1][0] == pytest.approx(0.154, abs=5e-4)
    assert variables["predicted_peak_load"][1][0] == pytest.approx(5944.2, abs=0.1)
    assert variables["post_peak_error"][1][0][:2] == pytest.approx([0.518, 0.810], abs=5e-4)
    assert list(variables["post_peak_class"][1][0]) == ["above", "above", "unreached",
                                                        "unreached"]
    assert np.isnan(variables["cohesive_peak_load"][1][0])
    net_x, net_y = run.x.values, run.y.values
    broken = run.broken_step.values >= 0
    ends = run.node_i.values[broken], run.node_j.values[broken]
    mid_x, mid_y = (0.5 * (net_x[ends[0]] + net_x[ends[1]]),
                    0.5 * (net_y[ends[0]] + net_y[ends[1]]))
    upper, lower = mid_x[mid_y > 40.0].mean(), mid_x[mid_y <= 40.0].mean()
    assert upper - lower == pytest.approx(9.44, abs=0.005)
