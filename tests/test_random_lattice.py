"""Random lattices (``lattice.kind: random``) and the Voronoi scaling of springs
(``element.stiffness_scaling: voronoi``): the generator's promises, the dual's identities, the
elastic checks that apply, and the refusals.

Where the Voronoi scaling is exact (docs/derivations.md, "Random lattices and the Voronoi
scaling"): the cotangent weights reproduce linear fields at every interior node of any
triangulation, sum_j w_ij (x_j - x_i) = 0, so an isotropic affine strain is an equilibrium of
springs k_ij ~ h_ij / l_ij (all of them stretched by the same strain): the bulk modulus is
sqrt3 k/2 whatever the disorder, as long as no weight is negative (a Delaunay mesh). A
deviatoric strain is not: normal springs cannot carry the facets' shear tractions."""

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.linalg as spla
import yaml

from lem import SceneError, load_scene, run_scene
from lem.drive.cell import simulate_cell
from lem.drive.sample import build_model, build_network
from lem.geometry.dual import facet_ratio
from lem.geometry.lattice import node_count
from lem.geometry.network import signed_areas
from lem.post.cell import cell_moduli
from lem.post.theory import beam_lattice_moduli

SQ3 = np.sqrt(3.0)


def random_scene(*extra):
    return load_scene(None, ["lattice.kind=random", "lattice.nx=30", "lattice.ny=30", *extra])


def test_the_generator_keeps_its_promises():
    scene = random_scene("lattice.min_distance=0.6")
    net = build_network(scene)
    assert net.n_nodes == node_count(30, 30)
    d = np.hypot(*(net.positions[:, None, :] - net.positions[None, :, :]).transpose(2, 0, 1))
    np.fill_diagonal(d, np.inf)
    boundary = np.unique(np.concatenate([*net.sides["x"], *net.sides["y"]]))
    interior = np.setdiff1d(np.arange(net.n_nodes), boundary)
    assert d[interior].min() >= 0.6 - 1e-12  # the hard core
    areas = signed_areas(net.positions, net.triangles)
    assert areas.min() > 0  # counter-clockwise, none folded
    span = net.positions.max(axis=0) - net.positions.min(axis=0)
    assert areas.sum() == pytest.approx(span[0] * span[1], rel=1e-12)  # the box, tiled
    assert net.attrs["inverted_triangles"] == 0
    # seeded: the same seed, the same lattice; another, another
    again = build_network(scene)
    assert np.array_equal(again.positions, net.positions)
    other = build_network(random_scene("lattice.seed=2"))
    assert not np.array_equal(other.positions[interior[:5]], net.positions[interior[:5]])


def test_a_jammed_lattice_says_so():
    net = build_network(random_scene("lattice.min_distance=0.9"))
    assert "random lattice:" in " ".join(net.notes) and net.n_nodes < node_count(30, 30)


def test_the_dual_tiles_the_sample():
    """sum_e h_e l_e = 2 A for any triangulation (each element's rhombus of diagonals l and
    h, area h l / 2, tiles it); interior weights of a Delaunay mesh are >= 0; the regular
    lattice's interior elements have h/l = 1/sqrt3 and its boundary ones half of it."""
    net = build_network(random_scene())
    ratio = facet_ratio(net)
    area = signed_areas(net.positions, net.triangles).sum()
    assert np.sum(ratio * net.lengths ** 2) == pytest.approx(2 * area, rel=1e-12)
    boundary = np.zeros(net.n_nodes, bool)
    boundary[np.concatenate([*net.sides["x"], *net.sides["y"]])] = True
    inner = ~(boundary[net.node_i] & boundary[net.node_j])
    assert ratio[inner].min() > -1e-12
    regular = facet_ratio(build_network(load_scene(None, ["lattice.nx=8", "lattice.ny=8"])))
    assert set(np.round(regular * SQ3, 12)) == {0.5, 1.0}


def affine_fluctuation(scene, strain) -> float:
    """Hold every boundary node at u = strain . X, solve the interior: the largest departure of
    an interior node from the affine field, over the spacing times the strain."""
    net = build_network(scene)
    model = build_model(scene, net, linear=True)
    k = model.full_stiffness().tocsr()
    boundary = np.unique(np.concatenate([*net.sides["x"], *net.sides["y"]]))
    affine = net.positions @ np.asarray(strain).T
    held = np.zeros((net.n_nodes, 2), bool)
    held[boundary] = True
    fixed, free = held.ravel(), ~held.ravel()
    u = affine.ravel().copy()
    rhs = -k[free][:, fixed] @ u[fixed]
    u[free] = spla.spsolve(k[free][:, free].tocsc(), rhs)
    return float(np.abs(u - affine.ravel()).max() / np.abs(strain).max())


def test_voronoi_springs_are_affine_under_isotropic_strain_only():
    iso, shear = ((1.0, 0.0), (0.0, 1.0)), ((0.0, 1.0), (1.0, 0.0))
    voronoi = random_scene("element.stiffness_scaling=voronoi")
    assert affine_fluctuation(voronoi, iso) < 1e-10
    assert affine_fluctuation(voronoi, shear) > 1e-2  # normal springs: no facet shear
    assert affine_fluctuation(random_scene(), iso) > 1e-2  # one stiffness: not uniform


def test_voronoi_bulk_modulus_does_not_depend_on_disorder():
    """Periodic cells of the perturbed triangular lattice (30^2, 3 seeds): with the Voronoi
    scaling K = sqrt3 k/2 to round-off at alpha 0.1 (no negative weight); one stiffness loses
    2 %; at alpha 0.5 (13 % of the weights negative, clipped) it is lost too."""
    for seed in (1, 2, 3):
        cell = ["lattice.nx=30", "lattice.ny=30", "lattice.periodic=xy", "lattice.alpha=0.1",
                f"lattice.seed={seed}", "element.threshold=.inf"]
        k_vor = cell_moduli(simulate_cell(load_scene(None, [
            *cell, "element.stiffness_scaling=voronoi"])))["bulk_modulus"]
        k_uni = cell_moduli(simulate_cell(load_scene(None, cell)))["bulk_modulus"]
        assert k_vor == pytest.approx(SQ3 / 2, rel=1e-10)
        assert k_uni < 0.99 * SQ3 / 2
    folded = cell_moduli(simulate_cell(load_scene(None, [
        "lattice.nx=30", "lattice.ny=30", "lattice.periodic=xy", "lattice.alpha=0.5",
        "element.stiffness_scaling=voronoi", "element.threshold=.inf"])))["bulk_modulus"]
    assert folded < 0.85 * SQ3 / 2


def test_voronoi_regular_rectangle_is_affine_and_its_e_is_the_convention():
    """On the regular lattice the Voronoi scaling halves the boundary elements and the affine
    field of uniaxial stress is then exact: nu = 1/3 and E = (2k/sqrt3)(N - 3/2)/(N - 1) (the
    mean row width (N - 3/2) a over the rows' span (N - 1) a; eq. 2's strain is over N rows)."""
    for n in (10, 40):
        ds = run_scene(load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}",
                                         "element.stiffness_scaling=voronoi",
                                         "loading.max_strain=1e-4", "loading.steps=1",
                                         "solver.method=linear"]))
        assert float(ds.poisson_ratio) == pytest.approx(1 / 3, rel=1e-10)
        assert float(ds.young_modulus) == pytest.approx(2 / SQ3 * (n - 1.5) / (n - 1),
                                                        rel=1e-10)


def test_random_lattice_is_isotropic():
    """E along x and along y of the same random lattices (40^2, 3 seeds): within 2 %
    (measured 0.6 %); and the E and nu the docs quote for them."""
    ex, ey, nu, e_vor, nu_vor = [], [], [], [], []
    for seed in (1, 2, 3):
        base = ["lattice.kind=random", "lattice.nx=40", "lattice.ny=40", f"lattice.seed={seed}",
                "loading.max_strain=1e-4", "loading.steps=1", "solver.method=linear"]
        along_y = run_scene(load_scene(None, base))
        ey.append(float(along_y.young_modulus))
        nu.append(float(along_y.poisson_ratio))
        ex.append(float(run_scene(load_scene(None, [*base, "loading.axis=x"])).young_modulus))
        voronoi = run_scene(load_scene(None, [*base, "element.stiffness_scaling=voronoi"]))
        e_vor.append(float(voronoi.young_modulus))
        nu_vor.append(float(voronoi.poisson_ratio))
    assert np.mean(ex) == pytest.approx(np.mean(ey), rel=0.02)
    # docs/derivations.md: E over the regular lattice's and nu, one stiffness and Voronoi
    assert np.mean(ey) / (2 / SQ3) == pytest.approx(0.978, abs=0.0005)
    assert np.mean(nu) == pytest.approx(0.28, abs=0.005)
    assert np.mean(e_vor) / (2 / SQ3) == pytest.approx(0.74, abs=0.005)
    assert np.mean(nu_vor) == pytest.approx(0.50, abs=0.005)


@pytest.mark.parametrize("extra, key", [
    (["lattice.alpha=0.2"], "lattice.alpha"),
    (["packing.particles=4"], "packing.particles"),
    (["lattice.periodic=x"], "lattice.kind"),  # a random cell wraps both ways only
])
def test_random_refusals_name_the_key(extra, key):
    with pytest.raises(SceneError, match=key):
        random_scene(*extra)


@pytest.mark.slow
def test_mesh_size_numbers_the_docs_quote():
    """docs/derivations.md: the lattices sweep of config.yaml (event method, 3 seeds), the
    seeds' mean sigma_Y at N_x = 10 and 80 for each lattice and scaling."""
    from lem.studies.sweep import point_scene

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
    sweep = config["sweeps"]["lattices"]
    quoted = {("triangular", "uniform"): (0.01255, 0.01362),
              ("triangular", "voronoi"): (0.01472, 0.01700),
              ("random", "uniform"): (0.00838, 0.00682),
              ("random", "voronoi"): (0.00587, 0.00512)}
    for (kind, scaling), (small, large) in quoted.items():
        for n, want in ((10, small), (80, large)):
            got = np.mean([float(run_scene(point_scene(config["defaults"], sweep,
                                                       (n, 0.0, 0.0, kind, scaling, s)))
                                 .failure_stress) for s in sweep["seeds"]])
            print(kind, scaling, n, f"{got:.5f}")
            assert abs(got - want) <= 0.5e-5 + 1e-12


def test_fig6_under_each_scaling_numbers_the_docs_quote():
    """docs/derivations.md: periodic cells of the perturbed triangular lattice, 30^2; E/E_0
    over seeds 1-6 and K/(sqrt3 k/2) over seeds 1-3, to the digits quoted."""
    def cells(alpha, scaling, seeds):
        return [cell_moduli(simulate_cell(load_scene(None, [
            "lattice.nx=30", "lattice.ny=30", "lattice.periodic=xy", f"lattice.alpha={alpha}",
            f"lattice.seed={s}", f"element.stiffness_scaling={scaling}",
            "element.threshold=.inf"]))) for s in seeds]
    young = {("uniform", 0.1): 0.990, ("uniform", 0.3): 0.910, ("uniform", 0.5): 0.700,
             ("inverse_length", 0.3): 0.910, ("inverse_length", 0.5): 0.694,
             ("voronoi", 0.1): 0.984, ("voronoi", 0.3): 0.826, ("voronoi", 0.5): 0.542}
    for (scaling, alpha), want in young.items():
        e = np.mean([m["young_modulus"] for m in cells(alpha, scaling, range(1, 7))]) / (2 / SQ3)
        assert abs(e - want) <= 0.0005 + 1e-12, (scaling, alpha, e)
    nu = np.mean([m["poisson_ratio"] for m in cells(0.5, "voronoi", range(1, 7))])
    assert abs(nu - 0.54) <= 0.005
    bulk = {("uniform", 0.1): 0.98, ("uniform", 0.2): 0.92, ("uniform", 0.3): 0.82,
            ("uniform", 0.4): 0.68, ("uniform", 0.5): 0.51,
            ("voronoi", 0.3): 1.003, ("voronoi", 0.4): 0.996, ("voronoi", 0.5): 0.79}
    for (scaling, alpha), want in bulk.items():
        k = np.mean([m["bulk_modulus"] for m in cells(alpha, scaling, range(1, 4))]) / (SQ3 / 2)
        digits = 3 if want > 0.99 else 2
        assert abs(k - want) <= 0.5 * 10.0 ** -digits + 1e-12, (scaling, alpha, k)


def test_voronoi_beams_keep_the_bulk_modulus_too():
    """Beams under the Voronoi scaling (E_b also times a/l, so that E_b A / l follows h/l):
    under an isotropic strain chords do not turn and nodes do not rotate, so the springs'
    argument holds for their axial forces: K of cells at alpha 0.1 is the regular beam
    lattice's E / 2(1 - nu) (eq. 10, corrected eq. 11) to 1e-10; uniform beams lose 3 %."""
    young, poisson = beam_lattice_moduli(0.3)
    regular = float(young) / (2 * (1 - float(poisson)))
    for seed in (1, 2, 3):
        base = ["lattice.nx=20", "lattice.ny=20", "lattice.periodic=xy", "lattice.alpha=0.1",
                f"lattice.seed={seed}", "element.type=beam", "element.threshold=.inf"]
        k_vor = cell_moduli(simulate_cell(load_scene(None, [
            *base, "element.stiffness_scaling=voronoi"])))["bulk_modulus"]
        k_uni = cell_moduli(simulate_cell(load_scene(None, base)))["bulk_modulus"]
        assert k_vor == pytest.approx(regular, rel=1e-10)
        assert k_uni < 0.98 * regular
