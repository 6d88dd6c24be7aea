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
