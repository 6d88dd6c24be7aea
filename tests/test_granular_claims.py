"""The granular headline numbers docs/granular.md and docs/beam-particle.md quote, re-measured
on the default config's own sweeps (its sizes, packings and seeds) and asserted to the digits
quoted (half a unit of the last one). Each prints its mean and standard error over the seeds."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from lem import run_scene
from lem.studies.granular import crack_distance, pair_forces, pearson
from lem.studies.sweep import point_scene, points

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())


def sweep_runs(name: str, skip=lambda point: False) -> dict:
    sweep = CONFIG["sweeps"][name]
    return {p: run_scene(point_scene(CONFIG.get("defaults"), sweep, p))
            for p in points(sweep) if not skip(p)}


def mean_se(values) -> tuple[float, float]:
    values = np.asarray(values, dtype=float)
    return float(values.mean()), float(values.std(ddof=1) / np.sqrt(values.size))


def close(value: float, quoted: float, digits: int) -> bool:
    return abs(value - quoted) <= 0.5 * 10.0 ** -digits


@pytest.mark.slow
def test_force_network_weak_fraction_and_decay():
    """docs/granular.md: 400 disks on 200^2, 3 packings; weak fraction in compression 0.501,
    0.524, 0.543, in tension 0.585, 0.553, 0.564; decay rate 1.93, 1.70, 1.65."""
    runs = sweep_runs("force_network")
    quoted = {"weak_fraction_compression": ((0.501, 0.524, 0.543), 3),
              "weak_fraction_tension": ((0.585, 0.553, 0.564), 3),
              "strong_decay_compression": ((1.93, 1.70, 1.65), 2)}
    for name, (values, digits) in quoted.items():
        got = [float(run[name]) for run in runs.values()]
        print(f"{name}: {np.round(got, 4)}, mean {mean_se(got)[0]:.4f} +- {mean_se(got)[1]:.4f}")
        for g, q in zip(got, values):
            assert close(g, q, digits), (name, got)


MODELS = {  # (matrix fraction, element.modulus): mean Pearson over the 2 seeds, quoted
    (0.05, 1.0): 0.840, (0.2, 1.0): 0.814, (0.5, 1.0): 0.767, (1.0, 1.0): 0.705,
    (0.05, 10.0): 0.812, (0.2, 10.0): 0.775, (0.5, 10.0): 0.721, (1.0, 10.0): 0.645}


@pytest.mark.slow
def test_beam_particle_against_lem_pearson():
    """docs/beam-particle.md's table: the normal forces of the beam-particle model against the
    LEM's by particle pair (40 disks, 60^2, 2 seeds), k_p/k_m = 10 (modulus 1) and 1 (10)."""
    runs = sweep_runs("models", skip=lambda p: p[-2] in ("dem", "cohesive-dem"))
    for (fraction, modulus), quoted in MODELS.items():
        r = [pearson(pair_forces(runs[(60, 0.0, 0.0, fraction, modulus, "beam-particle", s)]),
                     pair_forces(runs[(60, 0.0, 0.0, fraction, modulus, "lattice", s)]))[0]
             for s in (1, 2)]
        mean, se = mean_se(r)
        print(f"matrix {fraction}, modulus {modulus}: Pearson {np.round(r, 4)}, "
              f"mean {mean:.4f} +- {se:.4f}")
        assert close(mean, quoted, 3), (fraction, modulus, r)


@pytest.mark.slow
def test_fig8_crack_distances_are_bimodal_with_particles():
    """docs/granular.md (Fig. 8; 80^2, 40 disks, 6 packings): the distance between the cracks on
    the regular and the alpha = 0.3 mesh, mean +- SE 2.69 +- 0.35 spacings without particles
    and 3.26 +- 1.19 with them; medians 2.96 and 1.84; the cracks coincide (closer than half
    the mean particle radius, 2.93 spacings: the same interfaces) in 4 of 6 packings with
    particles, the other two a particle radius or more away (other interfaces)."""
    runs = sweep_runs("notch_granular")
    seeds = CONFIG["sweeps"]["notch_granular"]["seeds"]
    dist = {n: np.array([crack_distance(runs[(80, 0.0, 0.0, n, s)],
                                        runs[(80, 0.3, 0.0, n, s)])[0]
                         for s in seeds]) for n in (0, 40)}
    radius = np.mean([float(runs[(80, 0.0, 0.0, 40, s)].particle_radius.mean())
                      for s in seeds])
    for n, d in dist.items():
        mean, se = mean_se(d)
        print(f"particles {n}: {np.round(d, 3)}, mean {mean:.3f} +- {se:.3f}, median "
              f"{np.median(d):.3f}, coincide {int((d < radius / 2).sum())}/{d.size}")
    assert close(radius / 2, 2.93, 2)
    per_packing = {0: (3.41, 3.32, 1.30, 2.60, 2.13, 3.38),
                   40: (1.59, 6.33, 1.47, 7.53, 2.10, 0.56)}
    for n, quoted in per_packing.items():
        assert all(close(d, q, 2) for d, q in zip(dist[n], quoted)), (n, dist[n])
    for n, (mean, se, median) in {0: (2.69, 0.35, 2.96), 40: (3.26, 1.19, 1.84)}.items():
        m, s = mean_se(dist[n])
        assert close(m, mean, 2) and close(s, se, 2) and close(np.median(dist[n]), median, 2)
    with_particles = dist[40]
    assert int((with_particles < radius / 2).sum()) == 4
    assert np.all(with_particles[with_particles >= radius / 2] > radius)  # another interface
    assert int((dist[0] < radius / 2).sum()) == 3


DEM_VARIANTS = {  # matrix fraction -> (bonded, pair-wise) Pearson against the LEM per seed 1-6
    0.05: ((0.8294, 0.8497, 0.8631, 0.8249, 0.7891, 0.7393),
           (0.9357, 0.8817, 0.9073, 0.8595, 0.7921, 0.8304)),
    0.2: ((0.8306, 0.7979, 0.8499, 0.8151, 0.7852, 0.7416),
          (0.9339, 0.7961, 0.8818, 0.8402, 0.7833, 0.8151))}
WEAK = {  # (model, sign) -> weak fraction per seed 1-6 at matrix fraction 0.05
    ("lattice", "compression"): (0.582, 0.577, 0.586, 0.508, 0.500, 0.500),
    ("dem", "compression"): (0.490, 0.636, 0.605, 0.477, 0.604, 0.652),
    ("cohesive-dem", "compression"): (0.549, 0.628, 0.600, 0.614, 0.562, 0.583),
    ("lattice", "tension"): (0.688, 0.688, 0.615, 0.600, 0.467, 0.647),
    ("dem", "tension"): (0.467, 0.667, 0.556, 0.526, 0.583, 0.533),
    ("cohesive-dem", "tension"): (0.600, 0.615, 0.562, 0.526, 0.583, 0.692)}


@pytest.mark.slow
def test_dem_variants_against_the_lem():
    """docs/granular.md, "Which DEM": the dem_variants sweep (40 disks, 60^2, 6 packings). The
    pair-wise cohesive DEM's contact forces correlate better with the LEM's than the
    bonded-particle DEM's in every packing at matrix fraction 0.05 (mean 0.868 +- 0.021 against
    0.816 +- 0.019; 2 of 6 at 0.9 or above, none of the bonded); the weak fractions, quoted."""
    from lem.reference import lammps_bpm

    reason = lammps_bpm.unavailable()
    if reason:
        pytest.skip(reason)
    runs = sweep_runs("dem_variants")
    seeds = CONFIG["sweeps"]["dem_variants"]["seeds"]
    for fraction, (bonded, pair) in DEM_VARIANTS.items():
        got = {kind: [pearson(pair_forces(runs[(60, 0.0, 0.0, fraction, kind, s)]),
                              pair_forces(runs[(60, 0.0, 0.0, fraction, "lattice", s)]))[0]
                      for s in seeds] for kind in ("dem", "cohesive-dem")}
        for kind, values in got.items():
            print(f"matrix {fraction}, {kind}: Pearson {np.round(values, 4)}, mean "
                  f"{mean_se(values)[0]:.4f} +- {mean_se(values)[1]:.4f}")
        assert all(close(g, q, 3) for g, q in zip(got["dem"], bonded)), got["dem"]
        assert all(close(g, q, 3) for g, q in zip(got["cohesive-dem"], pair)), got
    better = np.array(DEM_VARIANTS[0.05][1]) - np.array(DEM_VARIANTS[0.05][0])
    assert np.all(better > 0) and close(mean_se(DEM_VARIANTS[0.05][1])[0], 0.868, 3)
    for (kind, sign), quoted in WEAK.items():
        values = [float(runs[(60, 0.0, 0.0, 0.05, kind, s)][f"weak_fraction_{sign}"])
                  for s in seeds]
        print(f"{kind} {sign}: weak {np.round(values, 3)}, mean {mean_se(values)[0]:.3f} +- "
              f"{mean_se(values)[1]:.3f}")
        assert all(close(g, q, 3) for g, q in zip(values, quoted)), (kind, sign, values)
