"""The Snakemake pipeline end to end on a tiny config, its schema, restarts, the notebook."""

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from conftest import drawn
from lem.studies.sweep import schema_yaml

ROOT = Path(__file__).resolve().parents[1]
SWEEPS = ("size", "disorder", "removal", "notch")
TINY = {
    "defaults": {"loading": {"steps": 60, "max_strain": 0.03}},
    "sweeps": {
        "size": {"nx": [6, 12, 18], "alpha": [0.0], "beta": [0.0], "seeds": [1]},
        "disorder": {"nx": [14], "alpha": [0.0, 0.5], "beta": [0.0], "seeds": [1, 2]},
        "removal": {"nx": [14], "alpha": [0.0], "beta": [0.0, 0.2], "seeds": [1, 2]},
        "notch": {"nx": [16], "alpha": [0.0, 0.3], "beta": [0.0], "seeds": [1],
                  "lattice": {"notch": [[0.0, 0.5, 0.3, 0.5]]}},
        # any scene key as a dim (`vary`): 2 x 2 values x 2 seeds
        "spread": {"nx": [8], "alpha": [0.0], "beta": [0.0], "seeds": [1, 2],
                   "vary": {"element.threshold_spread": [0.0, 0.4],
                            "failure.rule": ["all-above", "most-critical"]}},
        # the element families' sweeps of config.yaml, each at a tiny size
        "beam": {"nx": [10], "seeds": [1], "vary": {"element.theory": ["euler-bernoulli",
                                                                      "timoshenko"],
                                                    "element.ratio": [0.1, 0.5]}},
        "fuse": {"nx": [8], "beta": [0.0, 0.3], "seeds": [1]},
        "bursts": {"nx": [10], "seeds": [1, 2]},
        "spring_vs_beam": {"nx": [8], "seeds": [1],
                           "vary": {"element.type": ["spring", "beam"],
                                    "element.threshold_spread": [0.0, 0.5]}},
        # the granular sweeps (packings shared through rule pack_disks)
        "granular": {"nx": [30], "seeds": [1], "packing": {"particles": 12},
                     "vary": {"matrix.fraction": [0.3, 1.0], "element.stiffness": [1.0]}},
        "force_network": {"nx": [40], "seeds": [1], "packing": {"particles": 20}},
        "notch_granular": {"nx": [24], "seeds": [1], "vary": {"packing.particles": [0, 8]}},
        "models": {"nx": [30], "seeds": [1], "packing": {"particles": 12},
                   # vary merges with config.yaml's: every key of it is set here
                   "vary": {"matrix.fraction": [0.2], "element.modulus": [1.0],
                            "model.type": ["lattice", "beam-particle", "dem",
                                           "cohesive-dem"]}},
        "models_failure": {"nx": [30], "seeds": [1], "packing": {"particles": 12}},
        # force_network's packing: on granular's 12 disks the pair-wise DEM does not come to
        # rest (residual 3.2e-6 after 2e6 steps; reported, NaN in the sweep)
        "dem_variants": {"nx": [40], "seeds": [1], "packing": {"particles": 20},
                         "vary": {"matrix.fraction": [0.2],
                                  "model.type": ["lattice", "dem", "cohesive-dem"]}},
        "size_effect": {"nx": [35, 70], "seeds": [1, 2]},  # beams: N_y = 0.231 N_x
        # a material's beams at 20 mm (5 facets deep), two sizes D / l_ch = 0.3, 2
        "size_effect_material": {"nx": [2], "seeds": [1],
                                 "lattice": {"spacing": 20.0},
                                 "loading": {"contact": 1.0},
                                 "vary": {"element.fracture_energy": [0.1, 0.015]}},
        # the published beam at 5 mm (10 facets deep): its geometry is the experiment's
        "experiment_gregoire": {"nx": [2], "seeds": [1], "lattice": {"spacing": 5.0}},
        # the mixed-mode beam at 10 mm (8 facets deep, the notch off mid-span)
        "experiment_garcia": {"nx": [2], "seeds": [1], "lattice": {"spacing": 10.0}},
        # the calibration at 10 mm (5 facets deep): 3 x 3 design runs, then the predictions
        "calibrate_gregoire": {"nx": [2], "seeds": [1], "lattice": {"spacing": 10.0},
                               "loading": {"contact": 0.25}},
        "resolution": {"nx": [2], "seeds": [1], "vary": {"packing.diameter_nodes": [4, 6]}},
        "confinement": {"nx": [8], "alpha": [0.3], "seeds": [1],
                        "vary": {"loading.confinement": [0.0, 0.002, 0.004]}},
        "confinement_granular": {"nx": [14], "seeds": [1], "loading": {"steps": 200},
                                 "vary": {"loading.confinement": [0.0, 0.002]}},
        "edges": {"nx": [6, 12], "alpha": [0.0], "seeds": [1]},
        "lattices": {"nx": [8, 12], "seeds": [1]},
        "grains_image": {"nx": [2], "seeds": [1]},
        "brazilian": {"nx": [16], "alpha": [0.0], "seeds": [1],
                      "vary": {"loading.mode": ["tension", "brazilian"], "loading.axis": ["y"],
                               "packing.particles": [0]}},
        # a material's disk at 10 mm (10 facets across), one size, one bearing width
        "brazilian_material": {"nx": [2], "seeds": [1], "lattice": {"spacing": 10.0},
                               "loading": {"strip": 1.0},
                               "vary": {"loading.mode": ["tension", "brazilian"],
                                        "element.fracture_energy": [0.025],
                                        "loading.contact": [2.0]}},
    },
    "speed_accuracy": {
        "nx": [8], "seeds": [1],
        "reference": {"method": "cg", "steps": 400, "tol": 1e-10},
        "cases": [{"method": "event", "tol": 1e-8}, {"method": "linear", "steps": 25},
                  {"method": "cg", "steps": 100, "tol": 1e-4},
                  {"method": "dynamic", "steps": 50, "tol": 1e-3},
                  {"method": "event", "tol": 1e-8, "type": "beam"}],
    },
    "stability_map": False,  # its modes are tested in test_stability
}
N_POINTS = (3 + 3 + 4 + 4 + 2 + 8 + 4 + 2 + 2 + 4 + 2 + 1 + 4 + 4 + 2 + 2 + 4 + 2 + 3 + 6 + 2
            + 8 + 1 + 2 + 1 + 1 + 9 + 2)  # sweep points
N_RUNS = N_POINTS + 7  # then the speed cases and the two references (spring, beam)


def merged_sweeps(config: dict) -> dict:
    """The sweeps Snakemake sees: --configfile merges onto config.yaml (mappings merge)."""
    from lem.studies.sweep import merge_nested

    base = yaml.safe_load((ROOT / "config.yaml").read_text())
    return merge_nested(base, config)["sweeps"]


def n_chunks(config: dict) -> int:
    from lem.studies.sweep import chunks

    return sum(len(chunks(sweep)) for sweep in merged_sweeps(config).values())


def snakemake(workdir, *args, check=True, **kw):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(workdir),
           *args]
    return subprocess.run(cmd, capture_output=True, text=True, check=check, **kw)


def write_config(tmp, data, name="tiny.yaml"):
    path = Path(tmp) / name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    work = tmp_path_factory.mktemp("wf")
    cfg = write_config(work, TINY)
    snakemake(work, "--cores", "2", "--configfile", str(cfg))
    return work


def test_every_rule_has_a_log_and_a_benchmark():
    """A failed job's log must say why, and every job's time and memory are recorded."""
    rules = {}
    for path in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        for block in re.split(r"^rule ", path.read_text(), flags=re.M)[1:]:
            name = block.split(":", 1)[0].strip()
            rules[name] = block
    assert len(rules) == 16  # 14 that make results, unknown_target, ship_figures
    for name, block in rules.items():
        assert re.search(r"^\s+log:", block, re.M), name
        assert re.search(r"^\s+benchmark:", block, re.M), name
        if re.search(r"^\s+script:", block, re.M):
            script = re.search(r'"\.\./scripts/(\w+\.py)"', block).group(1)
            assert "job_log(snakemake.log[0])" in (ROOT / "workflow/scripts" / script).read_text()


def test_shipped_figures_are_there_and_regenerated_by_one_rule(tmp_path):
    """Every figure README and docs show is in docs/figures/, and ship_figures copies each one
    the default config makes (the paper's Figs. 3, 5, 6, 7 among them) from results/."""
    shown = set(re.findall(r"\(((?:docs/)?figures/[a-z_]+\.png)\)",
                           (ROOT / "README.md").read_text()
                           + "".join(p.read_text() for p in (ROOT / "docs").glob("*.md"))))
    for path in shown:
        assert (ROOT / "docs" / path.removeprefix("docs/")).is_file(), path
    out = snakemake(tmp_path, "-n", "--forceall", "ship_figures")
    for name in ("size", "notch", "disorder", "removal", "stability_map", "speed_accuracy"):
        assert f"docs/figures/{name}.png" in out.stdout
        assert (ROOT / "docs" / "figures" / f"{name}.png").is_file()


@pytest.mark.parametrize("preset", sorted((ROOT / "workflow" / "presets").glob("*.yaml")),
                         ids=lambda p: p.stem)
def test_every_preset_is_a_valid_config_whose_points_resolve(preset):
    """A preset merged onto config.yaml passes the schema, and every point of its sweeps
    resolves to a scene (the scene's own checks: a bad combination would fail here, not
    after an hour on a cluster)."""
    from lem.studies.sweep import merge_nested, point_scene, points, validate_config

    config = merge_nested(yaml.safe_load((ROOT / "config.yaml").read_text()),
                          yaml.safe_load(preset.read_text()))
    validate_config(config)
    own = yaml.safe_load(preset.read_text())
    resolved = 0
    for name, sweep in own.get("sweeps", {}).items():
        sweep = merge_nested(config["sweeps"].get(name, {}), sweep)
        for point in points(sweep):
            scene = point_scene(config["defaults"], sweep, point)
            # the point's own values (nx is the lattice's unless a packing fits it)
            lattice = (scene.lattice.alpha, scene.lattice.beta, scene.lattice.seed)
            assert lattice == (point[1], point[2], point[-1]), name
            resolved += 1
    # a preset sets sweeps (each with points) or the speed chart
    assert resolved > 0 or own.get("speed_accuracy"), preset.name


def test_lint_is_clean():
    out = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_varied_dims_are_unique():
    """A varied key's dim is its name without the section, or section_name where the name is
    in two sections: no two keys (and no sweep list) make the same dim."""
    from lem.scene import SPEC
    from lem.studies.sweep import NOT_VARIED, dim_name

    dims = [dim_name(f"{s}.{n}") for s, keys in SPEC.items() for n in keys
            if f"{s}.{n}" not in NOT_VARIED]
    assert len(dims) == len(set(dims))
    assert not set(dims) & {"nx", "alpha", "beta", "seed"}
    assert dim_name("matrix.fraction") == "matrix_fraction"
    assert dim_name("packing.seed") == "packing_seed" and dim_name("element.ratio") == "ratio"
    assert dim_name("element.type") == "type" and dim_name("model.type") == "model_type"


def test_committed_schema_is_generated_from_the_scene_table():
    assert (ROOT / "workflow/schemas/config.schema.yaml").read_text() == schema_yaml()


def test_datasets_have_the_contract_and_the_expected_trends(tiny_run):
    for name in SWEEPS:
        ds = xr.open_dataset(tiny_run / "results" / f"{name}.nc")
        assert ds.young_modulus.dims == ("nx", "alpha", "beta", "seed")
        for var in ("young_modulus", "failure_stress", "poisson_ratio", "failure_strain",
                    "wall_time", "iterations", "converged"):
            assert "units" in ds[var].attrs and "long_name" in ds[var].attrs
            assert np.all(np.isfinite(ds[var].values))
        assert np.all(ds.converged == 1)
        assert yaml.safe_load(ds.attrs["sweep_config"])["nx"] == TINY["sweeps"][name]["nx"]
    size = xr.open_dataset(tiny_run / "results/size.nc")
    assert list(size.nx.values) == [6, 12, 18]
    E = size.young_modulus.squeeze().values
    assert np.all(np.diff(E) > 0) and E[-1] < 2 / np.sqrt(3)  # rises towards 2k/sqrt(3)
    dis = xr.open_dataset(tiny_run / "results/disorder.nc").mean("seed").squeeze()
    assert dis.failure_stress.sel(alpha=0.5) < 0.75 * dis.failure_stress.sel(alpha=0.0)
    # a trend only at this size (the claim E/E0 = 1 - 3 beta is test_disorder's, at N = 30)
    rem = xr.open_dataset(tiny_run / "results/removal.nc").mean("seed").squeeze()
    assert float(rem.young_modulus.sel(beta=0.2) / rem.young_modulus.sel(beta=0.0)) < 0.8
    # the notch sweep keeps its crack: broken elements in every run
    for alpha in (0.0, 0.3):
        run = xr.open_dataset(tiny_run / f"results/runs/notch/nx~16/alpha~{alpha!r}/beta~0.0/"
                              "seed~1.nc")
        assert (run.broken_step >= 0).sum() > 0


def test_speed_accuracy_chart(tiny_run):
    """The chart's dataset: every case timed and compared with the reference; the exact
    event-driven run breaks at the reference's strains up to the geometric nonlinearity, so
    its sigma_Y is within 2 %; the front table names the cases it found."""
    ds = xr.open_dataset(tiny_run / "results/speed_accuracy.nc")
    assert ds.wall_time.dims == ("case", "nx", "seed")
    assert list(ds.method.values) == ["event", "linear", "cg", "dynamic", "event"]
    assert list(ds.family.values) == ["spring"] * 4 + ["beam"]
    for var in ("wall_time", "young_modulus_error", "failure_stress_error", "crack_overlap",
                "crack_distance", "crack_hausdorff"):
        assert ds[var].attrs["units"] and np.all(np.isfinite(ds[var].values))
    assert np.all(ds.wall_time > 0) and np.all(ds.converged == 1)
    assert np.all((ds.crack_overlap >= 0) & (ds.crack_overlap <= 1))
    # the same broken set is at distance 0, a different one (other midpoints) farther
    same = (ds.crack_overlap == 1).values
    assert np.all(ds.crack_distance.values[same] == 0)
    assert np.all(ds.crack_distance.values[~same] > 0)
    assert np.all(ds.crack_hausdorff >= ds.crack_distance)
    assert float(ds.failure_stress_error.sel(case="event-tol1e-08").max()) < 0.02
    table = (tiny_run / "results/speed_accuracy.md").read_text()
    assert "failure_stress_error" in table and "`" in table


def test_element_family_sweeps(tiny_run):
    """The beam, fuse, bursts and spring_vs_beam sweeps: their dims, their physics in the
    large (eq. 10-11 within the edge effect of N = 10, EMT's trend), their figures."""
    from lem.post.theory import beam_lattice_moduli

    beam = xr.open_dataset(tiny_run / "results/beam.nc").squeeze()
    assert set(beam.young_modulus.dims) == {"theory", "ratio"}
    for theory in ("euler-bernoulli", "timoshenko"):
        E, nu = beam_lattice_moduli(beam.ratio.values, 1.0, 0.2, theory)
        assert np.allclose(beam.young_modulus.sel(theory=theory), E, rtol=0.01)
        assert np.allclose(beam.poisson_ratio.sel(theory=theory), nu, atol=0.03)
    fuse = xr.open_dataset(tiny_run / "results/fuse.nc").squeeze()
    assert float(fuse.conductivity.sel(beta=0.0)) == pytest.approx(np.sqrt(3), rel=1e-9)
    assert float(fuse.conductivity.sel(beta=0.3)) < 0.7 * np.sqrt(3)
    assert "failure_current" in fuse and "young_modulus" not in fuse
    bursts = xr.open_dataset(tiny_run / "results/bursts.nc")
    assert int((bursts.burst_count * bursts.burst_size).sum()) == int(bursts.n_broken.sum())
    svb = xr.open_dataset(tiny_run / "results/spring_vs_beam.nc").squeeze()
    assert set(svb.young_modulus.dims) == {"type", "threshold_spread"}
    assert np.all(svb.young_modulus.sel(type="beam") > svb.young_modulus.sel(type="spring"))
    for name in ("beam", "fuse", "bursts", "spring_vs_beam"):
        assert drawn(tiny_run / "results" / "figures" / f"{name}.png")


def test_size_effect_sweep(tiny_run):
    """size_effect: notched beams on N_y = 0.231 N_x, their flexural strengths against the
    depth, the law's fit (or its slope alone), the figure."""
    ds = xr.open_dataset(tiny_run / "results/size_effect.nc")
    assert ds.flexural_strength.dims == ("nx", "alpha", "beta", "seed")
    assert np.allclose(ds.depth.values, np.sqrt(3) / 2 * np.round(ds.nx.values * 0.231))
    assert (ds.flexural_strength.mean("seed").diff("nx") < 0).all()  # the larger, the weaker
    assert np.isfinite(float(ds.size_effect_slope)) and float(ds.size_effect_slope) < 0
    assert drawn(tiny_run / "results" / "figures" / "size_effect.png")
    # a material's beams beside the cohesive crack: D / l_ch as asked, every ratio finite
    ds = xr.open_dataset(tiny_run / "results/size_effect_material.nc")
    assert np.allclose(ds.size_ratio.values.ravel(), [0.3, 2.0])
    assert np.isfinite(ds.peak_over_cohesive.values).all()
    assert np.isfinite(ds.cohesive_curve_strength_ratio.values).all()
    assert drawn(tiny_run / "results" / "figures" / "size_effect_material.png")
    # a published test beside its prediction: the material as published, the classes named
    ds = xr.open_dataset(tiny_run / "results/experiment_gregoire.nc")
    assert (ds.as_published.values == 1).all()
    assert ds.peak_error.attrs["experiment"] == "gregoire2013_d50_a05"
    assert set(ds.peak_class.values.ravel()) <= {"within", "above", "below"}
    assert np.isfinite(ds.cohesive_peak_load.values).all()
    assert drawn(tiny_run / "results" / "figures" / "experiment_gregoire.png")
    # the mixed-mode test: its notch off mid-span, no cohesive crack beside it
    ds = xr.open_dataset(tiny_run / "results/experiment_garcia.nc")
    assert ds.peak_error.attrs["experiment"] == "garcia2012_mixed_mode"
    assert (ds.as_published.values == 1).all() and np.isnan(ds.cohesive_peak_load).all()
    assert list(ds.post_peak_class.values.ravel()[2:]) == ["unreached"] * 2
    assert drawn(tiny_run / "results" / "figures" / "experiment_garcia.png")
    # the calibration: fitted inside its box (on its f_t edge at 10 mm: the coarse lattice
    # asks for weaker facets than the grid's lowest, and says so), checked at the fitted
    # values, the 100 mm beam predicted
    ds = xr.open_dataset(tiny_run / "results/calibrate_gregoire.nc")
    assert ds.fit_at_design_edge.values.tolist() == [1, 0]
    assert 2.0 <= float(ds.fitted_tensile_strength) <= 3.5
    assert 0.035 <= float(ds.fitted_fracture_energy) <= 0.115
    pr = xr.open_dataset(tiny_run / "results/predictions/calibrate_gregoire.nc")
    assert pr.scale.values.tolist() == [1.0, 2.0]
    assert set(pr.verified_class.values.ravel()) <= {"within", "above", "below", "unreached"}
    peaks = pr.predicted_peak_load.values[:, 0]
    assert np.isfinite(peaks).all() and peaks[1] > peaks[0]
    assert drawn(tiny_run / "results" / "figures" / "calibrate_gregoire.png")


def test_confinement_sweep(tiny_run):
    """confinement: peak axial stress against the pressure, its envelope, the figure."""
    ds = xr.open_dataset(tiny_run / "results/confinement.nc")
    assert "confinement" in ds.failure_stress.dims and int(ds.converged.min()) == 1
    assert float(ds.envelope_slope.squeeze()) > 0  # confinement strengthens
    assert drawn(tiny_run / "results" / "figures" / "confinement.png")
    granular = xr.open_dataset(tiny_run / "results/confinement_granular.nc")
    assert "weak_fraction_compression" in granular and int(granular.converged.min()) == 1
    bulk = granular.bulk_modulus.squeeze()  # NaN unconfined, the hydrostatic K confined
    assert np.isnan(float(bulk[0])) and float(bulk[1]) > 0


def test_edges_sweep(tiny_run):
    """edges: rectangle, x-wrapped strip and periodic cell of the regular lattice at two
    sizes: the cell is exact at both, the gaps shrink with N, the figure."""
    ds = xr.open_dataset(tiny_run / "results/edges.nc").squeeze()
    assert list(ds.periodic.values) == ["none", "x", "xy"]
    cell = ds.young_modulus.sel(periodic="xy").values
    assert cell == pytest.approx(2 / np.sqrt(3), rel=1e-12)
    for gap in (ds.edge_gap, ds.grip_gap):
        assert abs(float(gap.sel(nx=12))) < abs(float(gap.sel(nx=6)))
    assert float(ds.grip_gap_exponent) == pytest.approx(1.0, abs=0.2)
    assert np.isnan(ds.failure_stress.sel(periodic="xy")).all()  # nothing breaks: .inf
    assert drawn(tiny_run / "results" / "figures" / "edges.png")


def test_brazilian_sweep(tiny_run):
    """brazilian: the disk and the rectangle of one lattice, their ratio, the figure."""
    ds = xr.open_dataset(tiny_run / "results/brazilian.nc")
    ratio = float(ds.splitting_ratio.squeeze())
    assert 0.05 < ratio < 3 and int(ds.converged.min()) == 1
    files = sorted((tiny_run / "results/runs/brazilian").rglob("*.nc"))
    disk, tension = (xr.open_dataset(next(f for f in files if f"mode~{m}" in str(f)))
                     for m in ("brazilian", "tension"))
    assert ratio == pytest.approx(float(disk.tensile_strength)
                                  / abs(float(tension.failure_stress)), rel=1e-12)
    assert drawn(tiny_run / "results" / "figures" / "brazilian.png")
    # a material's disk beside the cohesive split of the same disk
    ds = xr.open_dataset(tiny_run / "results/brazilian_material.nc")
    assert np.allclose(ds.size_ratio.values.ravel(), [1.2])
    assert np.allclose(ds.bearing_ratio.values.ravel(), [0.2])
    assert np.isfinite(ds.splitting_over_cohesive.values).all()
    assert ds.cohesive_curve_splitting_ratio.dims == ("bearing", "cohesive_size_ratio")
    assert drawn(tiny_run / "results" / "figures" / "brazilian_material.png")


def test_lattices_sweep(tiny_run):
    """lattices: Fig. 3 on both lattice kinds and both scalings, the figure."""
    ds = xr.open_dataset(tiny_run / "results/lattices.nc")
    assert {"kind", "stiffness_scaling"} <= set(ds.young_modulus.dims)
    assert int(ds.converged.min()) == 1 and np.isfinite(ds.failure_stress).all()
    regular = ds.young_modulus.sel(kind="triangular", stiffness_scaling="voronoi").squeeze()
    assert regular.values == pytest.approx(2 / np.sqrt(3) * (ds.nx.values - 1.5)
                                           / (ds.nx.values - 1), rel=1e-6)
    assert drawn(tiny_run / "results" / "figures" / "lattices.png")


def test_grains_image_sweep(tiny_run):
    """grains_image: the shipped image's seven grains as particles, their force network."""
    ds = xr.open_dataset(tiny_run / "results/grains_image.nc")
    assert int(ds.converged.min()) == 1 and float(ds.young_modulus.squeeze()) > 0.1
    run = xr.open_dataset(next((tiny_run / "results/runs/grains_image").rglob("*.nc")))
    assert run.attrs["particles"] == 7 and run.attrs["image"].endswith("scenes/grains.png")
    assert drawn(tiny_run / "results" / "figures" / "grains_image.png")


def test_resolution_sweep(tiny_run):
    """resolution: the shipped packing at two d/a, each against the finer, the figure."""
    ds = xr.open_dataset(tiny_run / "results/resolution.nc").squeeze()
    assert list(ds.diameter_nodes.values) == [4.0, 6.0]
    assert float(ds.force_pearson.sel(diameter_nodes=6.0)) == pytest.approx(1.0)
    assert 0.3 < float(ds.force_pearson.sel(diameter_nodes=4.0)) < 1.0
    assert float(ds.young_modulus_error.sel(diameter_nodes=6.0)) == 0.0
    assert drawn(tiny_run / "results" / "figures" / "resolution.png")


def test_granular_sweeps(tiny_run):
    """granular, force_network and notch_granular: dims, force statistics and densities, the
    crack distance of Fig. 8, one packing file per packing spec, the figures."""
    gran = xr.open_dataset(tiny_run / "results/granular.nc")
    assert {"matrix_fraction", "stiffness"} <= set(gran.young_modulus.dims)
    assert gran.weak_fraction_compression.notnull().all()
    assert gran.force_density.dims[-2:] == ("sign", "force_bin")
    assert (gran.young_modulus.sel(matrix_fraction=1.0)
            > gran.young_modulus.sel(matrix_fraction=0.3)).all()
    net = xr.open_dataset(tiny_run / "results/force_network.nc")
    dens = net.force_density.squeeze()
    width = float(net.force_bin[1] - net.force_bin[0])
    assert 0.8 < float(dens.sel(sign="compression").sum()) * width <= 1.0 + 1e-9
    notch = xr.open_dataset(tiny_run / "results/notch_granular.nc")
    assert notch.crack_distance.dims == ("nx", "beta", "particles", "seed")
    assert np.isfinite(notch.crack_distance).all()
    assert (notch.crack_hausdorff >= notch.crack_distance).all()
    # one packing per spec: granular's two points share one, notch_granular's two alphas too,
    # and models' three model types use granular's (the same spec: 12 disks, 30^2, seed 1);
    # resolution's file is one spec per diameter_nodes (its scaling); confinement_granular
    # has its own (4 disks, 14^2)
    assert len(list((tiny_run / "results" / "packings").glob("*.nc"))) == 3 + 2 + 1
    models = xr.open_dataset(tiny_run / "results/models.nc").squeeze()
    assert list(models.compared_model.values) == ["beam-particle", "dem", "cohesive-dem"]
    assert 0.3 < float(models.pearson.sel(compared_model="beam-particle")) < 1.0
    # LAMMPS's DEM and the beam-particle model: the same bonds, the same forces
    assert float(models.pearson_dem_vs_beam_particle) > 0.99
    variants = xr.open_dataset(tiny_run / "results/dem_variants.nc").squeeze()
    assert list(variants.compared_model.values) == ["beam-particle", "dem", "cohesive-dem"]
    assert np.isnan(float(variants.pearson.sel(compared_model="beam-particle")))  # not run
    assert 0.3 < float(variants.pearson.sel(compared_model="cohesive-dem")) < 1.0
    assert drawn(tiny_run / "results/figures/dem_variants.png")
    failure = xr.open_dataset(tiny_run / "results/models_failure.nc")
    for name in ("model_crack_distance", "failure_stress_ratio", "failure_strain_ratio"):
        assert np.isfinite(failure[name]).all() and float(failure[name].min()) > 0, name
    for name in ("granular", "force_network", "notch_granular", "models", "models_failure"):
        assert drawn(tiny_run / "results" / "figures" / f"{name}.png")


def test_figures_exist(tiny_run):
    assert drawn(tiny_run / "results/figures/speed_accuracy.png")
    for name in SWEEPS:  # each a PNG with data drawn and its PDF
        assert drawn(tiny_run / "results" / "figures" / f"{name}.png"), name
        assert (tiny_run / "results" / "figures" / f"{name}.pdf").is_file(), name


def test_a_code_change_reruns_what_the_code_produced(tiny_run, tmp_path):
    """The package's source hash is a parameter of every rule that runs lem: the same config
    with an edited package (a copy on PYTHONPATH, one comment added) reruns every point."""
    import shutil

    import lem

    pkg = tmp_path / "pkg"
    shutil.copytree(Path(lem.__file__).parent, pkg / "lem",
                    ignore=shutil.ignore_patterns("__pycache__"))
    with open(pkg / "lem" / "elements" / "spring.py", "a") as f:
        f.write("# an edit\n")
    env = dict(os.environ, PYTHONPATH=str(pkg))
    out = snakemake(tiny_run, "-n", "--cores", "2", "--configfile", str(tiny_run / "tiny.yaml"),
                    env=env)
    text = out.stdout + out.stderr
    assert int(re.search(r"run_chunk\s+(\d+)", text).group(1)) == n_chunks(TINY)
    assert int(re.search(r"link_point\s+(\d+)", text).group(1)) == N_POINTS
    assert int(re.search(r"run_speed_chart\s+(\d+)", text).group(1)) == 1
    assert int(re.search(r"run_speed_references\s+(\d+)", text).group(1)) == 1
    assert int(re.search(r"link_speed_case\s+(\d+)", text).group(1)) == 7


def test_a_failed_job_logs_its_traceback(tmp_path):
    from lem.joblog import job_log

    log = tmp_path / "job.log"
    with pytest.raises(ZeroDivisionError):
        with job_log(str(log)):
            print("started")
            print("to stderr", file=sys.stderr)
            1 / 0
    text = log.read_text()
    assert "started" in text and "to stderr" in text
    assert "Traceback" in text and "ZeroDivisionError" in text


def test_config_strings_become_numbers_only_where_the_schema_wants_numbers():
    from lem.studies.sweep import coerce_numbers

    cfg = {"defaults": {"element": {"threshold": "0.02"}, "solver": {"method": "1"},
                        "lattice": {"nx": "20", "notch": [["0", "0.5", "0.2", "0.5"]]}},
           "sweeps": {"a": {"nx": ["10"], "alpha": ["0.1"], "beta": ["0"], "seeds": ["1"],
                            "figure": "2"}}}
    out = coerce_numbers(cfg)
    assert out["defaults"]["element"]["threshold"] == 0.02
    assert out["defaults"]["lattice"]["nx"] == 20
    assert out["defaults"]["lattice"]["notch"] == [[0.0, 0.5, 0.2, 0.5]]
    assert out["sweeps"]["a"]["nx"] == [10] and out["sweeps"]["a"]["alpha"] == [0.1]
    assert out["defaults"]["solver"]["method"] == "1"  # a string key stays a string
    assert out["sweeps"]["a"]["figure"] == "2"


def test_nothing_left_to_do_after_a_complete_run(tiny_run):
    cfg = tiny_run / "tiny.yaml"
    out = snakemake(tiny_run, "-n", "--cores", "2", "--configfile", str(cfg))
    assert "Nothing to be done" in out.stdout + out.stderr


def test_config_override_adds_only_the_new_points(tiny_run):
    """A new value in a sweep is a config edit: one new chunk (the points of the new network),
    its one point linked, that sweep re-collected."""
    data = yaml.safe_load((tiny_run / "tiny.yaml").read_text())
    data["sweeps"]["size"]["nx"].append(24)
    more = write_config(tiny_run, data, "more.yaml")
    out = snakemake(tiny_run, "-n", "--cores", "2", "--configfile", str(more))
    text = out.stdout + out.stderr
    assert int(re.search(r"run_chunk\s+(\d+)", text).group(1)) == 1
    assert int(re.search(r"link_point\s+(\d+)", text).group(1)) == 1
    assert int(re.search(r"collect_sweep\s+(\d+)", text).group(1)) == 1
    # --config overrides a scalar as Snakemake users expect: every point that takes the
    # defaults' threshold reruns (the family sweeps set their own thresholds)
    out = snakemake(tiny_run, "-n", "--cores", "2", "--configfile", str(tiny_run / "tiny.yaml"),
                    "--config", "defaults={'element': {'threshold': 0.02}}")
    n = int(re.search(r"link_point\s+(\d+)", out.stdout + out.stderr).group(1))
    own = 4 + 2 + 2 + 4 + 2 + 1 + 3 + 2 + 1 + 6 + 3 + 1 + 2 + 1 + 1 + 9 + 2  # own thresholds
    assert n == N_POINTS - own


def test_a_new_seed_computes_only_its_points(tiny_run, tmp_path):
    """Adding a seed reruns the chunks of that sweep (each holds every seed of its network),
    and they compute only the new seed's points: the others come from the cache; the finished
    run files keep their contents."""
    import shutil

    work = tmp_path / "wf"
    shutil.copytree(tiny_run, work, symlinks=True, ignore=shutil.ignore_patterns("figures"))
    data = yaml.safe_load((tiny_run / "tiny.yaml").read_text())
    data["sweeps"]["disorder"]["seeds"].append(3)
    cfg = write_config(work, data, "seeds.yaml")
    snakemake(work, "results/disorder.nc", "--cores", "2", "--configfile", str(cfg))
    logs = sorted((work / "logs" / "run_chunk" / "disorder").glob("*.log"))
    assert len(logs) == 2  # alpha 0 and 0.5: two networks but for the seed
    for log in logs:
        assert "1 of 3 points ran, the others were cached" in log.read_text()
    new = xr.open_dataset(work / "results" / "disorder.nc")
    old = xr.open_dataset(tiny_run / "results" / "disorder.nc")
    for var in ("young_modulus", "failure_stress"):
        assert np.array_equal(new[var].sel(seed=[1, 2]).values, old[var].values)


@pytest.mark.parametrize("edit, key", [
    ({"sweeps": {"disorder": {"alpah": [0.1]}}}, "alpah"),
    ({"sweeps": {"disorder": {"alpha": [0.0, 0.7]}}}, "0.7"),
    ({"sweeps": {"size": {"nx": [1]}}}, "nx"),
    ({"defaults": {"element": {"stifness": 1.0}}}, "stifness"),
    ({"defaults": {"loading": {"mode": "torsion"}}}, "torsion"),
    # a sweep named like another output would overwrite it (results/figures/stability_map.png)
    ({"sweeps": {"stability_map": {"nx": [6], "alpha": [0.0], "beta": [0.0], "seeds": [1]}}},
     "stability_map"),
    ({"sweeps": {"speed_accuracy": {"nx": [6], "alpha": [0.0], "beta": [0.0], "seeds": [1]}}},
     "speed_accuracy"),
])
def test_schema_rejects_before_any_job(tmp_path, edit, key):
    cfg = write_config(tmp_path, edit, "bad.yaml")
    out = snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(cfg), check=False)
    assert out.returncode != 0
    assert key in out.stdout + out.stderr
    assert not (tmp_path / "results").exists()


@pytest.mark.slow  # snakemake plans the default config (10 s); in CI
def test_a_sweep_key_typo_is_one_short_message(tmp_path):
    """A misspelled key names itself with its sweep and what is allowed there, in a few lines
    (not the schema)."""
    cfg = write_config(tmp_path, {"sweeps": {"disorder": {"alpah": [0.1]}}}, "bad.yaml")
    out = snakemake(tmp_path, "-n", "--configfile", str(cfg), check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "Traceback" not in text
    assert ("lem: config error: config key 'sweeps.disorder.alpah': unknown; did you mean "
            "'alpha'? allowed there: alpha, aspect, beta") in text
    assert len(text.strip().splitlines()) <= 3
    # a varied key: the one meant, not the sixty allowed
    cfg = write_config(tmp_path, {"sweeps": {"disorder": {"vary": {
        "element.threshold_sprad": [0.0, 0.4]}}}}, "vary.yaml")
    out = snakemake(tmp_path, "-n", "--configfile", str(cfg), check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "Traceback" not in text
    assert "did you mean 'element.threshold_spread'?" in text and "weibull" not in text
    # a point the scene refuses: one line naming the sweep, the point and the key
    cfg = write_config(tmp_path, {"sweeps": {"disorder": {"loading": {
        "confinement": 0.001, "mode": "shear"}}}}, "scene.yaml")
    out = snakemake(tmp_path, "-n", "--configfile", str(cfg), check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "Traceback" not in text
    assert "lem: config error: sweep 'disorder', point results/runs/disorder/" in text
    assert "scene key 'loading." in text


@pytest.mark.slow  # two snakemake plans of the default config (8 s); in CI
def test_a_target_naming_no_sweep_lists_the_sweeps(tmp_path):
    out = snakemake(tmp_path, "-n", "results/figures/nosuch.png", check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "no sweep named 'nosuch' in this config; the sweeps are: size, disorder" in text
    assert not (tmp_path / "results").exists()
    # a real sweep's target does not wake the refusal (it once matched every target and
    # printed its error, discarded, before every real one)
    out = snakemake(tmp_path, "-n", "results/figures/size.png", "results/size_effect.nc")
    assert "no sweep named" not in out.stdout + out.stderr


def test_run_sweeps_runs_only_the_named_sweeps(tmp_path):
    """A user's file with its own sweep and run_sweeps: only that sweep's jobs are planned."""
    mine = {"run_sweeps": ["mine"], "speed_accuracy": None, "stability_map": False,
            "sweeps": {"mine": {"nx": [6], "seeds": [1, 2]}}}
    out = snakemake(tmp_path, "-n", "--configfile", str(write_config(tmp_path, mine)))
    planned = [line.split()[-1] for line in out.stdout.splitlines()
               if line.startswith(("rule ", "localrule "))]
    assert sorted(set(planned)) == ["all:", "collect_sweep:", "link_point:", "plot_sweep:",
                                    "run_chunk:"]
    assert planned.count("link_point:") == 2 and planned.count("run_chunk:") == 1


# the kill tests run the mesh-influence sweeps of TINY alone (run_sweeps), no speed chart
KILL = {**TINY, "run_sweeps": list(SWEEPS), "speed_accuracy": None}
N_KILL = 3 + 4 + 4 + 2 - 2  # their points, less the 2 that disorder and removal share


def _start_and_kill(tmp_path, cfg, sig, group):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d",
           str(tmp_path), "--cores", "2", "--configfile", str(cfg)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    cache = tmp_path / "results" / "cache"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(cache.glob("*.nc"))) < 3:
        time.sleep(0.05)
    if group:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    proc.wait(timeout=180)  # SIGTERM: Snakemake lets the running jobs finish (seconds here)
    if not group:
        os.killpg(proc.pid, signal.SIGKILL) if _alive(proc.pid) else None
    done = {p: p.stat().st_ino for p in cache.glob("*.nc")}  # a rewrite is a new inode
    for path in done:  # every result file present is whole
        xr.open_dataset(path).close()
    assert 0 < len(done) < N_KILL
    return done


def _alive(pgid):
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False


@pytest.mark.parametrize("how", ["SIGTERM", "SIGKILL"])
def test_killed_run_resumes_to_the_same_datasets(tmp_path, tiny_run, how):
    """Kill snakemake mid-sweep (SIGTERM as `kill` or a scheduler sends it; SIGKILL of the
    whole process group, after which Snakemake's lock must be lifted with --unlock): running it
    again computes only the points not yet in the cache (a killed chunk loses at most the
    point in flight), and the datasets equal those of the uninterrupted run (wall times
    aside)."""
    cfg = write_config(tmp_path, KILL)
    sig = getattr(signal, how)
    done = _start_and_kill(tmp_path, cfg, sig, group=(how == "SIGKILL"))
    # the datasets compared (their figures are the tiny run's tests)
    again = [f"results/{name}.nc" for name in SWEEPS] + ["--cores", "2", "--configfile", str(cfg)]
    if how == "SIGKILL":
        snakemake(tmp_path, "--unlock", "--configfile", str(cfg))
        again.append("--rerun-incomplete")
    snakemake(tmp_path, *again)
    # the points finished before the kill were not computed again (a rewrite is a new inode;
    # a chunk killed mid-way lost only its point in flight), and every scene is there once
    # (disorder's alpha = 0 and removal's beta = 0 are one scene at N = 14: one file)
    assert all(p.stat().st_ino == ino for p, ino in done.items())
    assert len(list((tmp_path / "results" / "cache").glob("*.nc"))) == N_KILL
    for name in SWEEPS:
        a = xr.open_dataset(tmp_path / "results" / f"{name}.nc").drop_vars("wall_time")
        b = xr.open_dataset(tiny_run / "results" / f"{name}.nc").drop_vars("wall_time")
        xr.testing.assert_identical(a, b)


def test_notebook_executes_on_the_datasets(tiny_run):
    import nbclient
    import nbformat

    nb = nbformat.read(ROOT / "notebooks" / "explore_sweeps.ipynb", as_version=4)
    os.environ["LEM_RESULTS"] = str(tiny_run / "results")
    try:
        nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                resources={"metadata": {"path": str(ROOT)}}).execute()
    finally:
        del os.environ["LEM_RESULTS"]
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not any(o.get("output_type") == "error" for o in outputs)
    # the figures show when the notebook is opened: each plotting cell rendered an image
    images = [c for c in nb.cells if c.cell_type == "code" and "plt.subplots" in c.source
              and any("image/png" in o.get("data", {}) for o in c.get("outputs", []))]
    assert len(images) == 2



def test_a_sweep_varies_any_scene_key(tiny_run):
    """`vary` makes any scene key a dim of the dataset, named like the key; each point's run is
    the scene its path names, and the dataset holds that run's numbers."""
    import json

    ds = xr.open_dataset(tiny_run / "results/spread.nc")
    assert ds.young_modulus.dims == ("nx", "alpha", "beta", "threshold_spread", "rule", "seed")
    assert list(ds.threshold_spread.values) == [0.0, 0.4]
    assert list(ds.rule.values) == ["all-above", "most-critical"]
    assert ds.threshold_spread.attrs["units"] == "1" and ds.rule.attrs["long_name"]
    run = xr.open_dataset(tiny_run / "results/runs/spread/nx~8/alpha~0.0/beta~0.0/"
                          "element.threshold_spread~0.4/failure.rule~most-critical/seed~2.nc")
    scene = json.loads(run.attrs["scene"])
    assert scene["element"]["threshold_spread"] == 0.4
    assert scene["failure"]["rule"] == "most-critical" and scene["lattice"]["seed"] == 2
    point = ds.sel(threshold_spread=0.4, rule="most-critical", seed=2).squeeze()
    assert float(point.failure_stress) == float(run.failure_stress)
    assert run.threshold.values.std() > 0  # the spread is real
    flat = ds.sel(threshold_spread=0.0).squeeze()
    assert np.all(flat.failure_stress != ds.sel(threshold_spread=0.4).squeeze().failure_stress)
    assert drawn(tiny_run / "results/figures/spread.png")


@pytest.mark.parametrize("vary, key", [
    ({"element.stifness": [1.0]}, "element.stifness"),
    ({"lattice.nx": [10]}, "lattice.nx"),  # a sweep's own list, not a varied key
    ({"element.threshold_spread": [1.5]}, "1.5"),
])
def test_schema_rejects_a_bad_varied_key(tmp_path, vary, key):
    bad = {"sweeps": {"s": {"nx": [6], "alpha": [0.0], "beta": [0.0], "seeds": [1],
                            "vary": vary}}}
    cfg = write_config(tmp_path, bad, "bad.yaml")
    out = snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(cfg), check=False)
    assert out.returncode != 0 and key in out.stdout + out.stderr
    assert not (tmp_path / "results").exists()


def test_a_key_both_varied_and_fixed_is_refused(tmp_path):
    bad = {"sweeps": {"s": {"nx": [6], "alpha": [0.0], "beta": [0.0], "seeds": [1],
                            "vary": {"element.threshold": [0.01, 0.02]},
                            "element": {"threshold": 0.03}}}}
    cfg = write_config(tmp_path, bad, "bad.yaml")
    out = snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(cfg), check=False)
    assert out.returncode != 0
    assert "'element.threshold' is both varied" in out.stdout + out.stderr
