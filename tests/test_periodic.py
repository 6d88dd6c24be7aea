"""Periodic cells (``lattice.periodic``): the homogenised moduli against closed forms, the
invariants the tied system must keep, the x-wrapped cell between grips, and the refusals.

Closed forms (docs/derivations.md, "Effective moduli" and "Periodic cells"): the affine field
of any mean strain is an equilibrium of the regular lattice (every node a centre of symmetry),
so a cell wrapped both ways has no fluctuation and the spring lattice's C_11 = 3 sqrt3 k/4,
C_12 = C_33 = sqrt3 k/4 hold to round-off: E = 2k/sqrt3, nu = 1/3, G = sqrt3 k/4, K = sqrt3 k/2;
the beam lattice's E and nu are eq. 10 and the corrected eq. 11 (lem.post.theory)."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene
from lem.drive.cell import simulate_cell
from lem.post.cell import cell_moduli
from lem.post.theory import beam_lattice_moduli

SQ3 = np.sqrt(3.0)


def cell(nx, ny, *extra):
    """A scene of nx x ny, elastic (threshold .inf: a cell would also break) unless told."""
    return load_scene(None, [f"lattice.nx={nx}", f"lattice.ny={ny}", "element.threshold=.inf",
                             *extra])


@pytest.mark.parametrize("n", [6, 16])
def test_regular_spring_cell_is_exact(n):
    ds = run_scene(cell(n, n, "lattice.periodic=xy"))
    assert float(ds.young_modulus) == pytest.approx(2 / SQ3, rel=1e-12)
    assert float(ds.poisson_ratio) == pytest.approx(1 / 3, rel=1e-12)
    assert float(ds.shear_modulus) == pytest.approx(SQ3 / 4, rel=1e-12)
    assert float(ds.bulk_modulus) == pytest.approx(SQ3 / 2, rel=1e-12)
    c = ds.stiffness.values
    assert c == pytest.approx(np.array([[3, 1, 0], [1, 3, 0], [0, 0, 1]]) * SQ3 / 4, abs=1e-12)
    # no fluctuation: every node moves with the mean strain
    xy = np.column_stack([ds.x.values, ds.y.values])
    assert np.abs(ds.cell_ux.sel(load_case="xx").values - xy[:, 0]).max() < 1e-12
    assert np.abs(ds.cell_uy.sel(load_case="xy").values - 0.5 * xy[:, 0]).max() < 1e-12


@pytest.mark.parametrize("ratio", [0.1, 0.3, 0.6])
def test_beam_cell_is_eq_10_and_the_corrected_eq_11(ratio):
    m = cell_moduli(simulate_cell(cell(8, 8, "lattice.periodic=xy", "element.type=beam",
                                       f"element.ratio={ratio}")))
    young, poisson = beam_lattice_moduli(ratio)
    assert m["young_modulus"] == pytest.approx(float(young), rel=1e-12)
    assert m["poisson_ratio"] == pytest.approx(float(poisson), rel=1e-12)
    # isotropic: G = E / 2(1 + nu)
    assert m["shear_modulus"] == pytest.approx(m["young_modulus"] / (2 * (1 + m["poisson_ratio"])),
                                               rel=1e-12)


@pytest.mark.parametrize("family", ["spring", "beam"])
def test_disordered_cell_keeps_symmetry_and_energy(family):
    """alpha 0.3 and beta 0.1: C is symmetric (Maxwell-Betti: an independent check of the mean
    stress, which is read from the forces, not the energy) and 1/2 e.C.e A is the elastic
    energy 1/2 u.K u of the tied solution."""
    scene = cell(14, 14, "lattice.periodic=xy", "lattice.alpha=0.3", "lattice.beta=0.1",
                 f"element.type={family}")
    run = simulate_cell(scene)
    c = cell_moduli(run)["stiffness"]
    assert np.abs(c - c.T).max() < 1e-12 * np.abs(c).max()
    assert c[0, 0] < 3 * SQ3 / 4 if family == "spring" else True  # removal softens it
    area = run.network.images.period[0] * run.network.images.period[1]
    for k, strain in enumerate(([1, 0, 0], [0, 1, 0], [0, 0, 1])):
        energy = 0.5 * float(np.sum(run.u[k] * run.forces[k]))
        assert 0.5 * np.dot(strain, c @ strain) * area == pytest.approx(energy, rel=1e-10)


def test_large_disordered_cell_is_nearly_isotropic():
    """The disorder has no direction: C_11 = C_22 and C_33 = (C_11 - C_12)/2 within the
    sample's fluctuation and the square disorder's orthotropy (40^2, alpha 0.3, one seed:
    measured 1.1 % and 0.4 %)."""
    c = cell_moduli(simulate_cell(cell(40, 40, "lattice.periodic=xy", "lattice.alpha=0.3")))[
        "stiffness"]
    assert c[0, 0] == pytest.approx(c[1, 1], rel=0.02)
    assert c[2, 2] == pytest.approx((c[0, 0] - c[0, 1]) / 2, rel=0.02)
    assert abs(c[0, 2]) < 0.01 * c[0, 0]


def test_x_cell_between_frictionless_grips_converges_to_the_bulk():
    """Wrapped along x, free to stretch: E and nu of the strip differ from the bulk by the grip
    rows only, O(1/N): Richardson from 40 and 80 gives 2k/sqrt3 and 1/3 to 1e-3."""
    e = {}
    for n in (40, 80):
        m = cell_moduli(simulate_cell(cell(n, n, "lattice.periodic=x")))
        e[n] = (m["young_modulus"], m["poisson_ratio"])
    assert e[80][0] < e[40][0]
    assert 2 * e[80][0] - e[40][0] == pytest.approx(2 / SQ3, rel=1e-3)
    assert 2 * e[80][1] - e[40][1] == pytest.approx(1 / 3, rel=1e-3)


def test_x_cell_between_clamped_grips_is_uniaxial_strain():
    """Clamped grips hold the stretch: the affine uniaxial strain is exact, C_22 = 3 sqrt3 k/4
    over the grips' rows, (N_y - 1) rows apart while eq. 2's L_y counts N_y."""
    n = 12
    m = cell_moduli(simulate_cell(cell(n, n, "lattice.periodic=x", "loading.grips=clamped")))
    assert m["young_modulus"] == pytest.approx(3 * SQ3 / 4 * n / (n - 1), rel=1e-12)
    assert m["poisson_ratio"] == 0.0


@pytest.mark.parametrize("extra, key", [
    (["element.type=fuse"], "lattice.periodic"),
    (["packing.particles=4"], "lattice.periodic"),
    (["loading.mode=brazilian", "lattice.shape=disk"], "lattice.periodic"),
    (["loading.mode=shear"], "lattice.periodic"),
    (["loading.confinement=0.001"], "lattice.periodic"),
    (["lattice.ny=7"], "lattice.ny"),
])
def test_periodic_refusals_name_the_key(extra, key):
    with pytest.raises(SceneError, match=key):
        load_scene(None, ["lattice.periodic=xy", *extra])


def test_x_cell_needs_the_load_along_y():
    with pytest.raises(SceneError, match="loading.axis"):
        load_scene(None, ["lattice.periodic=x", "loading.axis=x"])


def cell_young(n, alpha, seed, *extra):
    return cell_moduli(simulate_cell(cell(n, n, "lattice.periodic=xy", f"lattice.alpha={alpha}",
                                          f"lattice.seed={seed}", *extra)))["young_modulus"]


def test_fig6_softening_is_a_bulk_effect():
    """E of cells (no edges) against alpha, 30^2, 6 seeds (docs/derivations.md): E/E_0 =
    0.910 +- 0.001 at alpha 0.3 and 0.700 +- 0.003 at 0.5, the rectangles' drop."""
    for alpha, want in ((0.3, 0.910), (0.5, 0.700)):
        e = np.array([cell_young(30, alpha, s) for s in range(1, 7)]) / (2 / SQ3)
        se = e.std(ddof=1) / np.sqrt(e.size)
        assert e.mean() == pytest.approx(want, abs=0.005), (e.mean(), se)
        assert se < 0.005


def test_square_disorder_leaves_the_lattice_orthotropic():
    """alpha 0.3, 60^2, 8 seeds: C_11/C_22 - 1 = -1.0 % +- 0.2 % (the square of sec. 5.2 and
    the lattice share only the x and y mirrors), more than three standard errors from 0."""
    r = []
    for seed in range(1, 9):
        c = cell_moduli(simulate_cell(cell(60, 60, "lattice.periodic=xy", "lattice.alpha=0.3",
                                           f"lattice.seed={seed}")))["stiffness"]
        r.append(c[0, 0] / c[1, 1] - 1)
    r = np.array(r)
    se = r.std(ddof=1) / np.sqrt(r.size)
    assert r.mean() == pytest.approx(-0.010, abs=0.002)
    assert r.mean() + 3 * se < 0


def test_fig3_split_numbers_the_docs_quote():
    """Regular lattice (docs/derivations.md, sweep edges): the rectangle's E over the cell's,
    - 1, is -0.0089 at N = 10 and -0.00037 at 160; the x-wrapped strip's +0.124 and +0.0070."""
    bulk = 2 / SQ3
    rect = {n: float(run_scene(cell(n, n, "loading.max_strain=1e-4", "loading.steps=1",
                                    "solver.method=linear")).young_modulus) for n in (10, 160)}
    strip = {n: cell_moduli(simulate_cell(cell(n, n, "lattice.periodic=x")))["young_modulus"]
             for n in (10, 160)}
    assert rect[10] / bulk - 1 == pytest.approx(-0.0089, abs=0.00005)
    assert rect[160] / bulk - 1 == pytest.approx(-0.00037, abs=0.000005)
    assert strip[10] / bulk - 1 == pytest.approx(0.124, abs=0.0005)
    assert strip[160] / bulk - 1 == pytest.approx(0.0070, abs=0.00005)
    # the power laws of the sweep's sizes, N = 10 ... 80 (lem.studies.edges.power_law)
    from lem.studies.edges import power_law

    ns = np.array([10, 20, 40, 80])
    rect = [float(run_scene(cell(n, n, "loading.max_strain=1e-4", "loading.steps=1",
                                 "solver.method=linear")).young_modulus) / bulk - 1 for n in ns]
    strip = [cell_moduli(simulate_cell(cell(n, n, "lattice.periodic=x")))["young_modulus"]
             / bulk - 1 for n in ns]
    for gaps, (p, c) in ((rect, (1.17, 0.128)), (strip, (1.044, 1.354))):
        got_p, got_c = power_law(ns, np.array(gaps))
        assert abs(got_p - p) <= 0.005 and abs(got_c - c) <= 0.0005, (got_p, got_c)
    # alpha 0.3: the cell's E and its spread over seeds 1-3 at N = 10 and 80
    for n, mean, spread in ((10, 1.049, 0.0056), (80, 1.051, 0.0015)):
        e = [cell_young(n, 0.3, s) for s in (1, 2, 3)]
        assert np.mean(e) == pytest.approx(mean, abs=0.0005)
        assert np.std(e) == pytest.approx(spread, abs=0.00005)


def test_regular_cell_breaks_at_the_homogeneous_strength():
    """Uniaxial stress along y on the regular spring cell: every inclined spring carries
    (2/3) eps k a (the stretch across free, docs/derivations.md), so all reach f_c = 0.01 k a
    together at eps = 0.015 and the strength is E eps = sqrt3 f_c / a, at every size: the
    rectangle's lower strength (Fig. 3) is its edges'."""
    for n in (8, 16):
        ds = run_scene(cell(n, n, "lattice.periodic=xy", "element.threshold=0.01"))
        assert float(ds.failure_stress) == pytest.approx(SQ3 * 0.01, rel=1e-12)
        assert float(ds.failure_strain) == pytest.approx(0.015, rel=1e-12)
        assert int(ds.n_broken[-1]) > 0 and ds.attrs["status"].startswith("sample failed")


def test_cell_unit_uniaxial_solve_is_the_tensor_young_modulus():
    """The fracture's unit solve (images moved along y, the stretch across free, the mean
    shear strain held) gives C_22 - C_12^2 / C_11 of the stiffness tensor on a disordered cell
    (two formulations of one state; 1/S_22 would free the shear too: 1.5e-4 apart here)."""
    ds = run_scene(cell(14, 14, "lattice.periodic=xy", "lattice.alpha=0.3",
                        "element.threshold=0.01"))
    first = float(ds.stress[1]) / float(ds.strain[1])  # the first break's row: still elastic
    c = ds.stiffness.values
    assert first == pytest.approx(c[1, 1] - c[0, 1] ** 2 / c[0, 0], rel=1e-10)


def test_disordered_cell_fractures_and_says_how_it_ended():
    frac = ["element.threshold=0.01", "loading.max_strain=0.1"]
    ds = run_scene(cell(16, 16, "lattice.periodic=xy", "lattice.alpha=0.3", *frac))
    assert 0 < float(ds.failure_stress) < SQ3 * 0.01
    assert ds.attrs["status"].startswith("sample failed") and int(ds.n_broken[-1]) > 10
    assert (ds.broken_step.values >= 0).sum() == int(ds.n_broken[-1])
    strip = run_scene(cell(16, 16, "lattice.periodic=x", "lattice.alpha=0.3", *frac))
    assert float(strip.failure_stress) > 0 and int(strip.n_broken[-1]) > 0
    elastic = run_scene(cell(8, 8, "lattice.periodic=xy"))
    assert np.isnan(float(elastic.failure_stress))
    assert elastic.attrs["status"].startswith("no element is loaded")


@pytest.mark.slow
def test_disordered_cell_strength_numbers_the_docs_quote():
    """docs/derivations.md: alpha 0.3 cells, seeds 1-3, max_strain 0.1: the mean strength
    0.01004, 0.01012, 0.00951 at N = 10, 20, 40."""
    for n, want in ((10, 0.01004), (20, 0.01012), (40, 0.00951)):
        got = np.mean([float(run_scene(cell(n, n, "lattice.periodic=xy", "lattice.alpha=0.3",
                                            f"lattice.seed={s}", "element.threshold=0.01",
                                            "loading.max_strain=0.1")).failure_stress)
                       for s in (1, 2, 3)])
        assert abs(got - want) <= 0.5e-5 + 1e-12, (n, got)
