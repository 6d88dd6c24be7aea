"""The cohesive crack of a notched beam solved without the lattice (lem.reference.cohesive_beam)
against closed forms: Tada's elastic CMOD, the energy balance of the load's work, the plastic
hinge of a small beam (3 f_t), LEFM's peak for a large one (Srawley's K_I), the mesh's
convergence; then the lattice's concrete beam beside it (docs/materials.md, "The cohesive
crack, solved apart")."""

from pathlib import Path

import numpy as np
import pytest

from lem import load_scene, run_scene
from lem.elements.softening import CORNERS
from lem.reference.cohesive_beam import notched_beam, q4_stiffness

# the shipped concrete beam's configuration before its scene took projected areas, stretched
# teeth and the unilateral platen: the numbers docs/materials.md quotes were made with it
FORMER = ["element.fracture_area=facet", "element.teeth_fit=ripple", "loading.platen=bonded",
          "failure.stop_stress_ratio=0.02"]

ROOT = Path(__file__).resolve().parents[1]
E, NU, F_T, DEPTH, T = 30000.0, 0.2, 3.0, 100.0, 50.0
LINEAR = CORNERS["linear"]


def srawley(x: float) -> float:
    """ASTM E399's K_I B W^1.5 / (P S) of a three-point bend beam, S/W = 4."""
    return (3 * np.sqrt(x) * (1.99 - x * (1 - x) * (2.15 - 3.93 * x + 2.7 * x * x))
            / (2 * (1 + 2 * x) * (1 - x) ** 1.5))


def beam_of(ratio: float, a: float = 0.2, h: float = 1.0):
    """A beam S/D = 4, notch a D, at D/l_ch = ratio (l_ch = E G_F / f_t^2)."""
    g_f = F_T ** 2 * DEPTH / ratio / E
    return (notched_beam(4 * DEPTH, DEPTH, 4 * DEPTH, a * DEPTH, T, E, NU, F_T, g_f, LINEAR,
                         h=h), g_f)


def test_the_element_has_three_rigid_motions_and_its_energy_is_plane_stress():
    """The quadrilateral's stiffness: null space the two translations and the rotation, and a
    uniform strain's energy the plane-stress 1/2 eps D eps times the area."""
    h = 2.0
    ke = q4_stiffness(E, NU, h)
    xy = np.array([[0, 0], [h, 0], [h, h], [0, h]], dtype=float)
    for mode in (np.tile([1.0, 0.0], 4), np.tile([0.0, 1.0], 4),
                 np.column_stack([-xy[:, 1], xy[:, 0]]).ravel()):
        assert np.abs(ke @ mode).max() < 1e-9 * E
    eps = np.array([1e-3, -4e-4, 6e-4])  # eps_xx, eps_yy, gamma_xy
    u = np.column_stack([eps[0] * xy[:, 0] + eps[2] * xy[:, 1] / 2,
                         eps[1] * xy[:, 1] + eps[2] * xy[:, 0] / 2]).ravel()
    d = E / (1 - NU ** 2) * np.array([[1, NU, 0], [NU, 1, 0], [0, 0, (1 - NU) / 2]])
    assert 0.5 * u @ ke @ u == pytest.approx(0.5 * eps @ d @ eps * h * h, rel=1e-12)


@pytest.mark.parametrize("a,measured", [(0.2, 0.9961), (0.3, 1.0028)])
def test_the_elastic_crack_mouth_opens_as_tadas_handbook_says(a, measured):
    """Before the crack opens: CMOD = 4 sigma_N a V(a/D) / E, Tada's V for S/D = 4 (1 % for
    any a/D); at h = D/100 within 0.4 % of it (the tip's singularity: the compliance converges
    at first order, +0.7 % a halving of h)."""
    curve, _ = beam_of(0.3, a)
    sigma = 6 * (curve.load[0] * 4 * DEPTH / 4) / (T * DEPTH ** 2)
    v = 0.76 - 2.28 * a + 3.87 * a ** 2 - 2.04 * a ** 3 + 0.66 / (1 - a) ** 2
    assert curve.cmod[0] / (4 * sigma * a * DEPTH * v / E) == pytest.approx(measured, abs=5e-4)


def test_the_loads_work_is_the_energy_stored_and_dissipated():
    """W = integral P d delta equals the bulk's elastic energy plus the crack's dissipation at
    every tip position (scenes/concrete_beam.yaml's beam; the trapezoid's error: 0.27 % of
    the work at h = 2, 0.12 % at h = 1), and the crack dissipates at most G_F for each unit of
    ligament it has opened."""
    errors, g_f = [], 0.1
    for h in (2.0, 1.0):
        curve = notched_beam(400, 100, 320, 20, T, E, NU, F_T, g_f, LINEAR, h=h, platen=20)
        work = np.r_[0.0, np.cumsum(0.5 * (curve.load[1:] + curve.load[:-1])
                                    * np.diff(curve.deflection))]
        errors.append(np.abs(work - curve.stored - curve.dissipated).max() / work.max())
    assert errors == pytest.approx([2.67e-3, 1.19e-3], abs=5e-5)
    assert curve.dissipated[-1] < g_f * curve.tip[-1] * T + g_f * 2 * h * T


def test_the_bilinear_law_balances_too_and_a_brittle_beam_snaps_back():
    """Petersson's bilinear law in the concrete beam: the energy balance to 1.0 % and 0.16 % at
    h = 2, 1 mm, peak 3127.2, 3125.1 N (below the linear law's 3479.5: its steep first branch);
    at D/l_ch = 20 (S/D = 4) the load-point deflection runs back after the peak (19 rows at
    h = 1: crack-tip control follows the snap-back), while the concrete beam's does not."""
    bilinear = CORNERS["bilinear"]
    errors, peaks = [], []
    for h in (2.0, 1.0):
        curve = notched_beam(400, 100, 320, 20, T, E, NU, F_T, 0.1, bilinear, h=h, platen=20)
        work = np.r_[0.0, np.cumsum(0.5 * (curve.load[1:] + curve.load[:-1])
                                    * np.diff(curve.deflection))]
        errors.append(np.abs(work - curve.stored - curve.dissipated).max() / work.max())
        peaks.append(curve.peak_load)
        assert not (np.diff(curve.deflection) < 0).any()
    assert errors == pytest.approx([1.04e-2, 1.63e-3], abs=5e-5)
    assert peaks == pytest.approx([3127.2, 3125.1], abs=0.1)
    brittle, _ = beam_of(20.0)
    back = np.diff(brittle.deflection) < 0
    assert back.sum() == 19 and np.argmax(back) > np.argmax(brittle.load) - 1
    # its energy balance is first order in h near the peak (a process zone of a few
    # elements): 19 %, 10 % at h = 2, 1 mm
    errors = []
    for curve in (beam_of(20.0, h=2.0)[0], brittle):
        work = np.r_[0.0, np.cumsum(0.5 * (curve.load[1:] + curve.load[:-1])
                                    * np.diff(curve.deflection))]
        errors.append(np.abs(work - curve.stored - curve.dissipated).max() / np.abs(work).max())
    assert errors == pytest.approx([0.194, 0.101], abs=5e-4)


@pytest.mark.slow  # four cohesive crack solves to D/l_ch = 20 (8 s); in CI
def test_a_small_beam_is_a_plastic_hinge_and_a_large_one_is_lefm():
    """D << l_ch: the ligament at f_t about its top, sigma_N = 6 M / (t (D - a)^2) -> 3 f_t
    (2.954 at D/l_ch = 1e-4); D >> l_ch: the peak tends to LEFM's with K_Ic = sqrt(E G_F),
    from below, 0.64, 0.857, 0.959 of it at D/l_ch = 1, 5, 20."""
    small, _ = beam_of(1e-4)
    hinge = 3 * small.peak_load * 4 * DEPTH / (2 * T * (0.8 * DEPTH) ** 2) / F_T
    assert hinge == pytest.approx(2.954, abs=1e-3) and hinge < 3.0
    ratios = []
    for ratio in (1.0, 5.0, 20.0):
        curve, g_f = beam_of(ratio)
        lefm = np.sqrt(E * g_f) * T * DEPTH ** 1.5 / (4 * DEPTH * srawley(0.2))
        ratios.append(curve.peak_load / lefm)
    assert ratios == pytest.approx([0.6435, 0.8565, 0.9585], abs=5e-4)


def test_the_peak_converges_with_the_mesh():
    """scenes/concrete_beam.yaml's beam: 3482.6, 3479.5 N at h = 2, 1 mm (3478.2 at 0.5).
    Its elastic slope P/delta does not converge so (the point support's log-singular
    deflection: 101.1, 99.1 kN/mm), the CMOD's compliance does (3.617, 3.673 um/N)."""
    curves = [notched_beam(400, 100, 320, 20, T, E, NU, F_T, 0.1, LINEAR, h=h, platen=20)
              for h in (2.0, 1.0)]
    assert [c.peak_load for c in curves] == pytest.approx([3482.6, 3479.5], abs=0.1)
    assert [c.load[0] / c.deflection[0] / 1e3 for c in curves] == pytest.approx([101.1, 99.1],
                                                                                  abs=0.05)
    assert [c.cmod[0] / c.load[0] * 1e6 for c in curves] == pytest.approx([3.617, 3.673],
                                                                           abs=5e-4)


def test_a_mesh_that_misses_the_geometry_is_refused():
    with pytest.raises(ValueError, match="notch = 15.0 is not a multiple of h = 2.0"):
        notched_beam(400, 100, 320, 15, T, E, NU, F_T, 0.1, LINEAR, h=2.0)


@pytest.fixture(scope="module")
def beam10():
    """scenes/concrete_beam.yaml at 10 mm (2 s)."""
    return run_scene(load_scene(ROOT / "scenes" / "concrete_beam.yaml",
                                [*FORMER, "lattice.spacing=10", "loading.contact=2"]))


def test_the_lattice_beam_peaks_13_percent_above_the_cohesive_crack(beam10):
    """The concrete beam on facets at 10 mm peaks at 1.133 of the cohesive crack's load (5 mm:
    1.129, 2.5 mm: 1.135; docs/materials.md): the lattice is stronger in tension (1.046 f_t,
    the direct-tension strip) and dissipates 1.386 G_F per ligament; the reference with those
    two reaches 1.094 of itself."""
    ds = beam10
    ref = notched_beam(400, 100, 320, 20, T, E, NU, F_T, 0.1, LINEAR, h=1.0, platen=20)
    lattice = abs(float(ds.peak_bending_load))
    assert lattice / ref.peak_load == pytest.approx(1.133, abs=1e-3)
    # a facet's strengths are per area, its loads the whole thickness's
    assert ds.flexural_strength.attrs["units"] == "N / mm^2"
    assert float(ds.flexural_strength) == pytest.approx(3 * lattice * 320 / (2 * T * 80 ** 2))
    assert "per unit thickness" not in ds.bending_load.attrs["long_name"]
    energy = float(ds.dissipated_energy[-1]) / (0.1 * 80 * T)
    assert energy == pytest.approx(1.386, abs=5e-4)
    explained = notched_beam(400, 100, 320, 20, T, E, NU, F_T * 1.046, 0.1 * energy, LINEAR,
                             h=1.0, platen=20)
    assert explained.peak_load / ref.peak_load == pytest.approx(1.094, abs=1e-3)


def test_the_size_effect_study_sets_each_beam_beside_its_cohesive_crack(beam10):
    """The figure size_effect_material's collection (lem.studies.size_effect) on the 10 mm
    beam: D / l_ch = D f_t^2 / (E G_F) = 0.3, sigma_N / f_t its flexural strength's, the
    cohesive crack's peak the reference's own, and the curve's points the reference's at their
    D / l_ch (h = D / 50)."""
    from lem.studies.size_effect import quasi_brittle_fit

    variables, coords = quasi_brittle_fit(("fracture_energy",), (1,), {}, {"a": beam10},
                                          {(0,): "a"})
    assert variables["size_ratio"][1][0] == pytest.approx(100 * 9 / (30000 * 0.1), rel=1e-12)
    assert variables["strength_ratio"][1][0] == pytest.approx(
        float(beam10.flexural_strength) / F_T, rel=1e-12)
    assert variables["cohesive_peak_load"][1][0] == pytest.approx(3479.5, abs=0.1)
    assert variables["peak_over_cohesive"][1][0] == pytest.approx(1.133, abs=1e-3)
    assert variables["cohesive_peak_load"][2]["units"] == "N"
    size = coords["cohesive_size_ratio"][1]
    assert size[0] == pytest.approx(0.1) and size[-1] == pytest.approx(0.45)
    r = size[7]
    direct = notched_beam(400, 100, 320, 20, T, E, NU, F_T, 100 * F_T ** 2 / (E * r), LINEAR,
                          h=2.0, platen=20).peak_load * 3 * 320 / (2 * T * 80 ** 2) / F_T
    assert variables["cohesive_curve_strength_ratio"][1][7] == pytest.approx(direct, rel=1e-12)


def test_the_size_effect_study_wants_beams_of_a_material():
    from lem import scene_from_dict
    from lem.studies.size_effect import quasi_brittle_fit

    ds = run_scene(scene_from_dict({"lattice": {"nx": 20, "ny": 6, "notch": [0.5, 0, 0.5, 0.2]},
                                    "element": {"threshold": 0.01},
                                    "loading": {"mode": "bending", "max_strain": 0.01},
                                    "failure": {"rule": "most-critical"},
                                    "solver": {"method": "event"}}))
    with pytest.raises(ValueError, match="figure 'size_effect_material': a sweep of facet "
                       "beams.*got element.type 'spring'"):
        quasi_brittle_fit(("seed",), (1,), {}, {"a": ds}, {(0,): "a"})


def test_a_sized_sweep_takes_its_nodes_from_its_size():
    """A sweep whose lattice has a width and height: one nx (unused), the scene's nx and ny
    the size's; a list of nx is refused, naming the key."""
    from lem.studies.sweep import check_sweep, point_scene

    sweep = {"nx": [2], "seeds": [1], "units": {"length": "mm", "force": "N"},
             "lattice": {"width": 400.0, "height": 100.0, "spacing": 10.0, "kind": "random"},
             "element": {"type": "facet", "youngs_modulus": 30000.0}}
    check_sweep("s", sweep)
    scene = point_scene({}, sweep, (2, 0.0, 0.0, 1))
    assert (scene.lattice.nx, scene.lattice.width) == (41, 400.0)
    with pytest.raises(ValueError, match=r"sweep 's': nx lists \[2, 4\] with lattice.width"):
        check_sweep("s", {**sweep, "nx": [2, 4]})


@pytest.mark.slow
def test_the_default_material_size_effect_sweep_the_docs_quote():
    """config.yaml's size_effect_material sweep (10 mm, D/l_ch 0.05, 0.3, 2, 8; projected
    areas, stretched teeth), its four points run and collected here: the lattice over the
    cohesive crack 1.0732, 1.0865, 1.0219, 1.0738; Bazant's law, lattice B = 2.076 +- 0.323,
    D0 = 1.010 +- 0.368 l_ch, cohesive crack B = 2.02 +- 0.21, D0 = 0.92 +- 0.22 l_ch
    (docs/materials.md)."""
    import yaml

    from lem.studies.size_effect import quasi_brittle_fit
    from lem.studies.sweep import point_scene, points

    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    sweep = config["sweeps"]["size_effect_material"]
    runs = {p: run_scene(point_scene(config["defaults"], sweep, p)) for p in points(sweep)}
    energies = sweep["vary"]["element.fracture_energy"]
    assert [p[3] for p in runs] == energies
    variables, _ = quasi_brittle_fit(("fracture_energy",), (len(runs),), {}, runs,
                                     {(k,): p for k, p in enumerate(runs)})
    assert variables["size_ratio"][1] == pytest.approx([0.05, 0.3, 2.0, 8.0], rel=1e-12)
    assert variables["peak_over_cohesive"][1] == pytest.approx([1.0732, 1.0865, 1.0219,
                                                                1.0738], abs=5e-5)
    fit = [float(variables[k][1]) for k in ("bazant_b", "bazant_b_se", "bazant_d0",
                                            "bazant_d0_se")]
    assert fit == pytest.approx([2.076, 0.323, 1.010, 0.368], abs=5e-4)
    fit = [float(variables[k][1]) for k in ("cohesive_bazant_b", "cohesive_bazant_b_se",
                                            "cohesive_bazant_d0", "cohesive_bazant_d0_se")]
    assert fit == pytest.approx([2.02, 0.21, 0.92, 0.22], abs=5e-3)


def test_a_crack_run_into_the_platen_is_no_peak_and_never_above_the_plastic_bound():
    """A 50 mm beam notched to half its depth under a 20 mm rigid platen: the crack-tip sweep
    runs the tip into the platen's compression while the load still rises, where the tip
    condition asks for loads no equilibrium allows (22706 N at the last tip without the bound,
    against 2 f_t t (D - a)^2 / (S - c) = 2321 N): the rows stay below the bound and the peak
    is NaN, not the last row. Without the platen the same beam's load falls past its peak
    (1247.4 N)."""
    beam = (175.0, 50.0, 125.0, 25.0, 50.0, 37000.0, 0.21, 3.9, 0.1432, CORNERS["bilinear"])
    under = notched_beam(*beam, h=0.625, platen=20.0)
    bound = 2 * 3.9 * 50.0 * 25.0 ** 2 / (125.0 - 20.0)
    assert under.load.max() < bound and not under.whole and not under.resolved
    assert np.isnan(under.peak_load)
    free = notched_beam(*beam, h=0.625)
    assert free.resolved and free.load[-1] < 0.2 * free.peak_load
    assert free.peak_load == pytest.approx(1247.4, abs=0.1)
