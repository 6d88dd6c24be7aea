"""Confinement (``loading.confinement``): a pressure on the free sides as dead loads, applied
at zero strain before the axial strain.

Closed form (docs/running.md, "Confinement"): with the grips held at zero axial strain and
free to slide across it, a pressure p on the sides puts the sample in uniaxial strain:
eps_lat = -p / (K + G) and sigma_axial = -p lambda / (lambda + 2 mu) = -p / 3 for the regular
spring lattice (K = sqrt(3)/2 k, G = sqrt(3)/4 k, lambda = mu); the sample's edges make both
converge as 1/N (eq. 2's lengths against the node spans), so Richardson's 2 f(2N) - f(N)
removes the first order. With G from tests/test_shear.py this gives the bulk modulus."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene

K, G = np.sqrt(3) / 2, np.sqrt(3) / 4
PRESSURE = 0.001


def confined_state(n: int) -> tuple[float, float]:
    ds = run_scene(load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}",
                                     "element.threshold=.inf", "loading.mode=compression",
                                     f"loading.confinement={PRESSURE}",
                                     "loading.max_strain=0.001", "loading.steps=2",
                                     "solver.method=linear"]))
    assert float(ds.strain[1]) == 0.0 and float(ds.confining_pressure) == PRESSURE
    return float(ds.lateral_strain[1]), float(ds.stress[1])


def test_uniaxial_strain_under_the_pressure():
    (lat1, ax1), (lat2, ax2) = confined_state(40), confined_state(80)
    lateral = 2 * lat2 - lat1
    axial = 2 * ax2 - ax1
    assert lateral == pytest.approx(-PRESSURE / (K + G), rel=1e-3)  # measured: 1.1e-4
    assert axial == pytest.approx(-PRESSURE / 3, rel=2e-3)  # measured: 6e-4
    bulk = -PRESSURE / lateral - G  # K + G from the pressure, G from simple shear
    assert bulk == pytest.approx(K, rel=2e-3)


def test_confinement_strengthens_the_sample_in_compression():
    """A pressure that holds the sides back raises the peak axial stress: 30^2, alpha 0.3,
    springs breaking in tension (measured: -0.0150 unconfined, -0.0215 at p = 0.004)."""
    peaks = []
    for pressure in (0.0, 0.004):
        ds = run_scene(load_scene(None, ["lattice.nx=30", "lattice.ny=30", "lattice.alpha=0.3",
                                         "loading.mode=compression",
                                         f"loading.confinement={pressure}",
                                         "loading.max_strain=0.05", "loading.steps=250",
                                         "solver.method=linear"]))
        assert int(ds.converged.min()) == 1 and int(ds.n_broken[-1]) > 0
        peaks.append(float(ds.failure_stress))
    assert peaks[1] < peaks[0] < 0
    assert peaks == pytest.approx([-0.0150, -0.0215], abs=5e-5)


def test_unconfined_runs_keep_their_lateral_strain_and_no_pressure():
    ds = run_scene(load_scene(None, ["lattice.nx=12", "lattice.ny=12", "loading.steps=5",
                                     "element.threshold=.inf"]))
    assert "confining_pressure" not in ds
    nu = -float(ds.lateral_strain[1]) / float(ds.strain[1])
    assert nu == pytest.approx(float(ds.poisson_ratio), rel=0.1)


@pytest.mark.parametrize("keys, message", [
    (["loading.confinement=0.001", "solver.method=event"], "solver.method.*event"),
    (["loading.confinement=0.001", "loading.mode=shear"], "loading.confinement"),
    (["loading.confinement=0.001", "element.type=fuse"], "loading.confinement"),
    (["loading.confinement=-1"], "loading.confinement"),
])
def test_bad_combinations_are_refused_by_name(keys, message):
    with pytest.raises(SceneError, match=message):
        load_scene(None, keys)


def test_confined_poisson_ratio_is_the_strain_steps_not_the_pressures():
    """The pressure's lateral strain is in the first state (it gave nu = 214 on a 16^2
    compression at p = 0.002): under confinement nu is the free sides' strain increment over
    the first strain step, which the small-displacement model's superposition makes the
    unconfined run's own increment, to round-off."""
    base = ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", "element.threshold=.inf",
            "loading.mode=compression", "loading.max_strain=0.001", "loading.steps=2",
            "solver.method=linear"]
    free = run_scene(load_scene(None, base))
    confined = run_scene(load_scene(None, [*base, "loading.confinement=0.002"]))
    want = -float(free.lateral_strain[1]) / float(free.strain[1])
    assert float(confined.poisson_ratio) == pytest.approx(want, rel=1e-9)
    assert 0.2 < float(confined.poisson_ratio) < 0.4


def confined_bulk(n: int, *extra: str, mode: str = "compression") -> float:
    ds = run_scene(load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}",
                                     "element.threshold=.inf", f"loading.mode={mode}",
                                     f"loading.confinement={PRESSURE}",
                                     "loading.max_strain=0.001", "loading.steps=2",
                                     "solver.method=linear", *extra]))
    return float(ds.bulk_modulus)


def cell_bulk(n: int, *extra: str) -> float:
    return float(run_scene(load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}",
                                             "lattice.periodic=xy", "element.threshold=.inf",
                                             "solver.method=linear", *extra])).bulk_modulus)


def test_bulk_modulus_under_hydrostatic_confinement():
    """K at the hydrostatic state of the biaxial path (axial stress = -p, docs/running.md):
    the regular spring lattice's sqrt(3)k/2 with a 1/N edge error (measured +1.51 %, +0.74 %
    at N = 40, 80; ratio 2.03), Richardson within 2.1e-4 of it. Tension reaches the same
    state (the first step extrapolated back): the same K to round-off."""
    k40, k80 = confined_bulk(40), confined_bulk(80)
    assert k40 / K - 1 == pytest.approx(0.0151, abs=5e-5)
    assert k80 / K - 1 == pytest.approx(0.0074, abs=5e-5)
    assert (2 * k80 - k40) / K - 1 == pytest.approx(-2.06e-4, abs=5e-6)  # the docs' 2.1e-4
    assert confined_bulk(40, mode="tension") == pytest.approx(k40, rel=1e-10)


def test_beam_bulk_modulus_is_the_cells():
    """Beams (C_r 0.3 default): the cell's K (eq. 10 and the corrected eq. 11, exact to 1e-12
    in tests/test_periodic.py) with the same 1/N edge error (+1.53 %, +0.76 % at 40, 80;
    Richardson -2.2e-4)."""
    beam = "element.type=beam"
    cell = cell_bulk(8, beam)
    k40, k80 = confined_bulk(40, beam), confined_bulk(80, beam)
    assert k40 / cell - 1 == pytest.approx(0.0153, abs=5e-5)
    assert k80 / cell - 1 == pytest.approx(0.0076, abs=5e-5)
    assert (2 * k80 - k40) / cell - 1 == pytest.approx(-2.18e-4, abs=5e-6)  # docs: -2.2e-4


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_disordered_bulk_modulus_is_the_cells_with_the_regular_edge(seed):
    """alpha 0.3, 40^2: the free sample's K over the periodic cell's (same seed, same size) is
    the regular lattice's edge factor 1.0151 within 0.4 % (measured 1.0157, 1.0188, 1.0140):
    the disorder softens K in the bulk (0.713-0.714 against 0.866) and the edges add theirs."""
    extra = ("lattice.alpha=0.3", f"lattice.seed={seed}")
    edge = confined_bulk(40) / K
    ratio = confined_bulk(40, *extra) / cell_bulk(40, *extra)
    assert ratio == pytest.approx(edge, abs=0.004)


def test_moduli_are_nan_when_the_first_step_breaks():
    """A first strain step that breaks elements has no elastic increment: nu and K are NaN,
    not a secant through a crack."""
    ds = run_scene(load_scene(None, ["lattice.nx=12", "lattice.ny=12", "loading.mode=tension",
                                     f"loading.confinement={PRESSURE}", "loading.steps=1",
                                     "loading.max_strain=0.05", "solver.method=linear"]))
    assert int(ds.n_broken[-1]) > 0
    assert np.isnan(float(ds.bulk_modulus)) and np.isnan(float(ds.poisson_ratio))


@pytest.mark.parametrize("pressure, seed", [(0.001, 1)])
def test_the_sweeps_stop_at_30_percent_keeps_the_peak_to_the_last_bit(pressure, seed):
    """config.yaml's confinement sweep stops a run once its stress falls to 30 % of the peak
    (failure.stop_stress_ratio 0.3, not 1 %): the peak and its strain are the full run's,
    bit for bit, and the run stops as a failed sample, with fewer elements broken."""
    import json
    from pathlib import Path

    import yaml

    from lem.studies.sweep import point_scene

    config = yaml.safe_load((Path(__file__).parents[1] / "config.yaml").read_text())
    sweep = json.loads(json.dumps(config["sweeps"]["confinement"]))
    assert sweep["failure"]["stop_stress_ratio"] == 0.3
    point = (16, 0.3, 0.0, pressure, seed)
    short = run_scene(point_scene(config["defaults"], sweep, point))
    sweep["failure"]["stop_stress_ratio"] = 0.01
    full = run_scene(point_scene(config["defaults"], sweep, point))
    assert float(short.failure_stress) == float(full.failure_stress)
    assert float(short.failure_strain) == float(full.failure_strain)
    assert short.attrs["reason"] == "sample_failed"
    assert int(short.n_broken[-1]) < int(full.n_broken[-1])
    assert short.strain.size < full.strain.size
