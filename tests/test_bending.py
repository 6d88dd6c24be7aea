"""Three-point bending (``loading.mode: bending``): the elastic stiffness of an unnotched
beam against Timoshenko's beam theory with the lattice's own E and G, its convergence with the
depth, a notched beam's crack, and the refusals.

Closed form (docs/running.md, "Three-point bending"): a simply supported beam of span S,
depth h and unit thickness under a mid-span load P deflects by
delta = P S^3 / (48 E I) + P S / (4 kappa G h), I = h^3 / 12, kappa = 5/6; for the regular
spring lattice E = 2k/sqrt(3), G = sqrt(3) k / 4 (docs/findings.md, tests/test_shear.py), and
h is eq. 2's depth sqrt(3)/2 N_y a (each row holds a strip of sqrt(3)/2 a)."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene


def stiffness_ratio(ny: int) -> float:
    """The lattice's P / delta over Timoshenko's at S / h = 8 (span 0.8 of the length)."""
    depth = ny * np.sqrt(3) / 2
    nx = int(round(8 * (ny - 1) * np.sqrt(3) / 2 / 0.8)) + 1
    ds = run_scene(load_scene(None, [f"lattice.nx={nx}", f"lattice.ny={ny}",
                                     "loading.mode=bending", "loading.contact=1",
                                     "element.threshold=.inf", "loading.max_strain=0.001",
                                     "loading.steps=1", "solver.method=linear"]))
    span = 0.8 * (nx - 1)
    young, shear = 2 / np.sqrt(3), np.sqrt(3) / 4
    compliance = span ** 3 / (48 * young * depth ** 3 / 12) + span / (4 * 5 / 6 * shear * depth)
    return float(ds.bending_stiffness) / span * compliance


def test_unnotched_beam_is_timoshenkos():
    """Measured: 0.9941, 0.9949, 0.9963 at N_y = 9, 17, 33 (the rest: the indentation under the
    load and at the supports, which Timoshenko's theory leaves out)."""
    ratios = [stiffness_ratio(ny) for ny in (9, 17, 33)]
    assert all(abs(r - 1) < 0.01 for r in ratios), ratios
    assert abs(ratios[2] - 1) < abs(ratios[0] - 1)  # converging with the depth


def test_notched_beam_cracks_from_the_notch_tip():
    ds = run_scene(load_scene(None, ["lattice.nx=97", "lattice.ny=29", "lattice.alpha=0.3",
                                     "loading.mode=bending", "lattice.notch=[0.5, 0, 0.5, 0.2]",
                                     "loading.max_strain=0.02", "solver.method=event",
                                     "failure.rule=most-critical"]))
    broken = ds.broken_step.values >= 0
    i, j = ds.node_i.values[broken], ds.node_j.values[broken]
    mid = 0.5 * np.column_stack([ds.x.values[i] + ds.x.values[j],
                                 ds.y.values[i] + ds.y.values[j]])
    first = mid[np.argsort(ds.broken_step.values[broken])[:5]]
    tip = 0.2 * (29 - 1) * np.sqrt(3) / 2
    assert np.all(np.abs(first[:, 0] - 48) < 3) and np.all(np.abs(first[:, 1] - tip) < 4)
    depth = 29 * np.sqrt(3) / 2 - 0.2 * (29 - 1) * np.sqrt(3) / 2  # the net section
    span = 0.8 * 96
    assert float(ds.flexural_strength) == pytest.approx(
        3 * abs(float(ds.peak_bending_load)) * span / (2 * depth ** 2), rel=1e-12)
    for name in ("young_modulus", "poisson_ratio", "tensile_strength"):
        assert name not in ds


@pytest.mark.parametrize("keys, message", [
    (["loading.mode=bending", "loading.span=1.2"], "loading.span"),
    (["loading.mode=bending", "element.type=fuse"], "fuse"),
    (["loading.mode=bending", "model.type=beam-particle", "element.type=beam",
      "packing.particles=5"], "bonded models"),
])
def test_bad_combinations_are_refused_by_name(keys, message):
    with pytest.raises(SceneError, match=message):
        load_scene(None, keys)


@pytest.mark.slow
def test_size_effect_sweep_follows_lefm():
    """docs/running.md: the default config's size_effect sweep (D = 6.9 ... 55 a, 6 seeds)
    gives seed means 0.0144, 0.0104, 0.0073, 0.0051 and the slope -0.496 +- 0.029, with a
    non-positive intercept of Bazant's regression (B f_t and D0 undetermined)."""
    from pathlib import Path

    import yaml

    from lem.studies.size_effect import fit_size_effect
    from lem.studies.sweep import point_scene, points

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
    sweep = config["sweeps"]["size_effect"]
    runs = {p: run_scene(point_scene(config.get("defaults"), sweep, p)) for p in points(sweep)}
    depth = np.array([r.attrs["L_y"] for r in runs.values()])
    sigma = np.array([float(r.flexural_strength) for r in runs.values()])
    means = [sigma[depth == d].mean() for d in np.unique(depth)]
    assert np.allclose(means, [0.0144, 0.0104, 0.0073, 0.0051], atol=5e-5), means
    fit = fit_size_effect(depth, sigma)
    assert abs(fit["slope"] + 0.496) <= 5e-4 and abs(fit["slope_se"] - 0.029) <= 5e-4
    assert np.isnan(fit["sigma0"]) and np.isnan(fit["d0"])
