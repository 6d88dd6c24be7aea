"""The Brazilian (splitting) test: a disk cut from the lattice between two rigid platens.

Closed form (docs/running.md, "The Brazilian test"): for two loads P per unit thickness spread
over arcs of half-angle alpha at the ends of a diameter D, Hondros' centre stresses are
sigma_xx = (2P / (pi D)) (sin 2 alpha - alpha) / alpha and
sigma_yy = -(2P / (pi D)) (sin 2 alpha + alpha) / alpha, which tend to the point-load values
2P/(pi D) and -6P/(pi D); in 2D they hold for any isotropic material (Michell)."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene

ELASTIC = ["lattice.shape=disk", "loading.mode=brazilian", "element.threshold=.inf",
           "loading.max_strain=0.001", "loading.steps=1", "solver.method=linear"]


def centre_stresses(contact: float) -> tuple[float, float, float]:
    """(sigma_xx, sigma_yy) at the centre of a 120 a disk over the point-load values, and
    alpha."""
    ds = run_scene(load_scene(None, ["lattice.nx=121", "lattice.ny=141",
                                     f"loading.contact={contact}", *ELASTIC]))
    load = -float(ds["platen_load"][-1])  # compressive: negative
    diameter = float(ds.attrs["disk_diameter"])
    x, y = ds.x.values, ds.y.values
    near = np.hypot(x - 0.5 * (x.min() + x.max()), y - 0.5 * (y.min() + y.max())) < 2.5
    unit = 2 * load / (np.pi * diameter)
    return (float(ds.stress_xx.values[near].mean()) / unit,
            float(ds.stress_yy.values[near].mean()) / (-3 * unit), 0.5 * contact / (diameter / 2))


def hondros(alpha: float) -> tuple[float, float]:
    s = np.sin(2 * alpha)
    return (s - alpha) / alpha, (s + alpha) / (3 * alpha)


def test_centre_stresses_are_hondros():
    narrow, wide = centre_stresses(3.0), centre_stresses(6.0)
    for measured in (narrow, wide):
        xx, yy = hondros(measured[2])
        assert measured[0] == pytest.approx(xx, rel=5e-3)  # measured: 0.3 %
        assert measured[1] == pytest.approx(yy, rel=3e-3)  # measured: 0.15 %
    # the strip correction itself: the wider contact's centre stresses against the narrower's
    for k in (0, 1):
        want = hondros(wide[2])[k] / hondros(narrow[2])[k]
        assert wide[k] / narrow[k] == pytest.approx(want, rel=1e-3)


def test_fracture_reports_the_splitting_strength_and_the_cut():
    ds = run_scene(load_scene(None, ["lattice.nx=41", "lattice.ny=49", "lattice.alpha=0.3",
                                     "lattice.shape=disk", "loading.mode=brazilian",
                                     "loading.contact=8", "loading.max_strain=0.05",
                                     "solver.method=event", "failure.rule=most-critical"]))
    peak = float(ds.peak_load)
    assert peak < 0 and int(ds.n_broken[-1]) > 0
    assert float(ds.tensile_strength) == pytest.approx(
        2 * abs(peak) / (np.pi * ds.attrs["disk_diameter"]), rel=1e-12)
    assert "lattice.shape disk: diameter" in ds.attrs["notes"]
    for name in ("young_modulus", "stress", "poisson_ratio"):
        assert name not in ds
    for coord in (ds.x, ds.y):  # every node kept lies in the disk
        assert float(coord.max() - coord.min()) <= ds.attrs["disk_diameter"] * (1 + 1e-9)


@pytest.mark.parametrize("keys, message", [
    (["loading.mode=brazilian", "lattice.shape=rectangle"], "lattice.shape.*allowed: disk"),
    (["lattice.shape=disk"], "loading.mode.*allowed: brazilian"),
    (["lattice.shape=disk", "loading.mode=brazilian", "element.type=fuse"], "fuse"),
    (["lattice.shape=disk", "loading.mode=brazilian", "model.type=beam-particle",
      "element.type=beam", "packing.particles=5"], "lattice.shape.*bonded"),
    (["loading.contact=0"], "loading.contact"),
])
def test_bad_combinations_are_refused_by_name(keys, message):
    with pytest.raises(SceneError, match=message):
        load_scene(None, keys)


def test_bearing_strips_keep_the_contact_whole():
    """loading.strip: no element within the strip's depth of a platen breaks; the peak load
    rises (measured on this 60 a disk: splitting strength 0.00211 without, 0.00287 with 8 a)."""
    keys = ["lattice.nx=61", "lattice.ny=71", "lattice.alpha=0.3", "loading.mode=brazilian",
            "loading.contact=6", "loading.max_strain=0.05", "solver.method=event",
            "failure.rule=most-critical"]
    plain = run_scene(load_scene(None, keys))
    strips = run_scene(load_scene(None, [*keys, "loading.strip=8"]))
    assert load_scene(None, keys).lattice.shape == "disk"  # auto: the disk for brazilian
    assert float(strips.tensile_strength) > 1.2 * float(plain.tensile_strength)
    assert float(plain.tensile_strength) == pytest.approx(0.00211, abs=5e-6)
    assert float(strips.tensile_strength) == pytest.approx(0.00287, abs=5e-6)
    broken = strips.broken_step.values >= 0
    unbreakable = ~np.isfinite(strips.threshold.values)  # the strips' elements
    assert unbreakable.sum() > 20 and not np.any(broken & unbreakable)


@pytest.mark.slow
def test_strip_numbers_the_docs_quote():
    """docs/running.md: on the 60 a disk above, strips of 4 a give 0.00260 and soft 8 a strips
    (0.1 of the stiffness) 0.00191; over the direct strength of the same 61^2 lattice
    (0.00913), the plain strips' ratios are 0.29 (4 a) and 0.31 (8 a), the soft ones' 0.21."""
    keys = ["lattice.nx=61", "lattice.ny=71", "lattice.alpha=0.3", "loading.mode=brazilian",
            "loading.contact=6", "loading.max_strain=0.05", "solver.method=event",
            "failure.rule=most-critical"]
    split = {name: float(run_scene(load_scene(None, [*keys, *extra])).tensile_strength)
             for name, extra in (("4", ["loading.strip=4"]), ("8", ["loading.strip=8"]),
                                 ("soft", ["loading.strip=8", "loading.strip_stiffness=0.1"]))}
    direct = abs(float(run_scene(load_scene(None, [
        "lattice.nx=61", "lattice.ny=61", "lattice.alpha=0.3", "loading.max_strain=0.05",
        "solver.method=event", "failure.rule=most-critical"])).failure_stress))
    assert split["4"] == pytest.approx(0.00260, abs=5e-6)
    assert split["soft"] == pytest.approx(0.00191, abs=5e-6)
    assert direct == pytest.approx(0.00913, abs=5e-6)
    for name, ratio in (("4", 0.29), ("8", 0.31), ("soft", 0.21)):
        assert split[name] / direct == pytest.approx(ratio, abs=0.005)


def test_element_strains_give_the_centre_first_ratio_one_third():
    """The splitting ratio if the centre fails first (docs/running.md): at the centre
    sigma_xx = s = 2P/(pi D), sigma_yy = -3 s, so the horizontal springs stretch by
    (s - nu sigma_yy)/E = 2 s / E (nu = 1/3), while direct tension along y stretches the
    inclined ones by (3/4 - nu/4) sigma/E = (2/3) sigma/E: with one strain threshold the
    ratio is (1/2) / (3/2) = 1/3. Read from the springs' forces of elastic runs (k = a = 1)."""
    ds = run_scene(load_scene(None, ["lattice.nx=121", "lattice.ny=141",
                                     "loading.contact=3", *ELASTIC]))
    x, y = ds.x.values, ds.y.values
    i, j = ds.node_i.values, ds.node_j.values
    mid = 0.5 * np.column_stack([x[i] + x[j], y[i] + y[j]])
    centre = np.array([0.5 * (x.min() + x.max()), 0.5 * (y.min() + y.max())])
    near = (np.hypot(*(mid - centre).T) < 2.5) & (ds.axis.values == 0)
    s = 2 * -float(ds["platen_load"][-1]) / (np.pi * ds.attrs["disk_diameter"])
    young = 2 / np.sqrt(3)
    split = ds.force.values[near].mean() / (2 * s / young)
    assert split == pytest.approx(1.0, rel=0.01)  # measured 0.9973 (Hondros' 0.3 % at 3 a)
    direct = run_scene(load_scene(None, ["lattice.nx=121", "lattice.ny=121",
                                         "element.threshold=.inf", "loading.max_strain=0.001",
                                         "loading.steps=1", "solver.method=linear"]))
    sigma = float(direct.stress[-1])
    inclined = direct.axis.values > 0
    xd, yd = direct.x.values, direct.y.values
    bulk = ((np.abs(xd[direct.node_i.values] - 60) < 10) & (np.abs(yd[direct.node_i.values] - 52)
                                                             < 10) & inclined)
    assert direct.force.values[bulk].mean() / (sigma / young) == pytest.approx(2 / 3, rel=0.02)  # 0.6736


@pytest.mark.slow
def test_study_numbers_the_docs_quote():
    """docs/running.md's brazilian study, re-measured on the default config's sweep (40^2, 3
    seeds): the ratio's mean (+- SE) per alpha, axis and particles, to the digits quoted."""
    from pathlib import Path

    import yaml

    from lem.studies.sweep import point_scene, points

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
    sweep = config["sweeps"]["brazilian"]
    runs = {p: run_scene(point_scene(config["defaults"], sweep, p)) for p in points(sweep)}
    quoted = {(0.0, "y", 0): (0.39, None), (0.0, "x", 0): (1.05, None),
              (0.3, "y", 0): (0.37, 0.03), (0.3, "x", 0): (0.55, 0.03),
              (0.0, "y", 12): (0.68, 0.11), (0.0, "x", 12): (2.0, 0.2),
              (0.3, "y", 12): (0.63, 0.12), (0.3, "x", 12): (1.3, 0.4)}
    for (alpha, axis, particles), (mean, se) in quoted.items():
        r = np.array([float(runs[(40, alpha, 0.0, "brazilian", axis, particles, s)]
                            .tensile_strength)
                      / abs(float(runs[(40, alpha, 0.0, "tension", axis, particles, s)]
                                  .failure_stress)) for s in sweep["seeds"]])
        got_se = r.std(ddof=1) / np.sqrt(r.size)
        print(alpha, axis, particles, r.round(3), f"{r.mean():.3f} +- {got_se:.3f}")
        digits = 1 if mean >= 1.25 else 2
        assert abs(r.mean() - mean) <= 0.5 * 10.0 ** -digits + 1e-12
        if se is not None:
            assert abs(got_se - se) <= 0.5 * 10.0 ** -(2 if se < 0.15 else 1) + 1e-12
