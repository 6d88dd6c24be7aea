"""Cemented granular samples (sec. 5.3, 6): packings, phases, node stresses, contact forces.

Independent checks: the virial identity of the node stresses, force balance of every particle
from its contacts, the section forces against eq. 25 integrated, the Hashin-Shtrikman bounds of
a two-phase composite, and a labelled sample with one set of properties against the plain lattice.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from lem import load_scene, run_scene
from lem.cli import main
from lem import simulate
from lem.drive.sample import build_network
from lem.geometry.packing import (PackingError, load_packing, pack, packing_spec, save_packing)
from lem.geometry.phases import MATRIX, PARTICLE, PORE, surface_distances
from lem.post.contacts import contact_forces, particle_balance
from lem.post.measure import measure
from lem.post.stress import boundary_virial, node_stress
from lem.scene import SceneError, scene_from_dict

INF = float("inf")


def granular(nx=50, ny=58, particles=30, fraction=0.3, family="spring", alpha=0.2,
             method="linear", mode="compression", **extra):
    prop = "stiffness" if family == "spring" else "modulus"
    data = {"lattice": {"nx": nx, "ny": ny, "alpha": alpha},
            "element": {"type": family, "threshold": INF},
            "packing": {"particles": particles}, "matrix": {"fraction": fraction},
            "phases": {"particle": {prop: 10.0}},
            "loading": {"mode": mode, "steps": 1, "max_strain": 1e-3},
            "solver": {"method": method, "tol": 1e-12}}
    for section, keys in extra.items():
        data.setdefault(section, {}).update(keys)
    return scene_from_dict(data)


@pytest.fixture(scope="module")
def compressed():
    return {(f, m): simulate(granular(family=f, method=m))
            for f in ("spring", "beam") for m in ("linear", "cg")}


@pytest.mark.parametrize("family", ["spring", "beam"])
@pytest.mark.parametrize("method", ["linear", "cg"])
def test_node_stresses_sum_to_grip_virial(compressed, family, method):
    """sum_i Omega_i sigma_i = sum_k x_k (x) F_k (post/stress.py), to round-off."""
    run = compressed[family, method]
    sigma = node_stress(run.network, run.chords, run.end_forces)
    lhs = np.tensordot(run.network.cell_area, sigma, axes=1)
    rhs = boundary_virial(run.network.positions, run.u_final, run.gradient, run.linear)
    assert abs(rhs[1, 1]) > 0
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-10 * abs(rhs[1, 1]))


@pytest.mark.parametrize("family", ["spring", "beam"])
@pytest.mark.parametrize("method", ["linear", "cg"])
def test_particles_in_force_balance_from_their_contacts(compressed, family, method):
    run = compressed[family, method]
    net = run.network
    con = contact_forces(net, run.end_forces, node_stress(net, run.chords, run.end_forces))
    n_p = net.particles["x"].size
    owner = net.node_labels["owner"]
    fixed = run.grips.constraints.fixed.reshape(net.n_nodes, -1).any(axis=1)
    gripped = np.unique(owner[fixed & (owner >= 0)])
    free = np.setdiff1d(np.arange(n_p), gripped)
    assert free.size > n_p / 2 and con.size > n_p
    balance = particle_balance(con, n_p)
    scale = np.abs(con.normal_force).max()
    assert np.abs(balance[free]).max() < 1e-9 * scale
    # the gripped particles carry the load: their net force is not zero
    assert np.abs(balance[gripped]).max() > 1e-3 * scale


def test_section_forces_against_integrated_stress(compressed):
    """Eq. 25 integrated over the section (L n.sigma.n) against the section sum: the same
    forces up to the section's discretisation (measured: Pearson 0.989, median 6.5 %)."""
    run = compressed["spring", "linear"]
    con = contact_forces(run.network, run.end_forces,
                         node_stress(run.network, run.chords, run.end_forces))
    wide = con.n_elements >= 3
    r = np.corrcoef(con.normal_force[wide], con.stress_normal_force[wide])[0, 1]
    rel = np.median(np.abs(con.stress_normal_force[wide] / con.normal_force[wide] - 1))
    assert r > 0.98
    assert rel < 0.10


@pytest.mark.parametrize("nx", [20, 40])
def test_interior_stress_of_homogeneous_sample_is_macroscopic(nx):
    """Node stresses of a uniform lattice in tension are uniform inside and equal the grip
    force over the width, up to the width: eq. 2 takes nx a, the zig-zag sides carry less, and
    the interior stress exceeds F / (nx a) by 1.2 / nx (measured 1.29, 1.23, 1.20 / nx at
    nx = 20, 40, 80: an edge effect that vanishes as 1 / nx)."""
    scene = scene_from_dict({"lattice": {"nx": nx, "ny": nx}, "element": {"threshold": INF},
                             "loading": {"steps": 1, "max_strain": 1e-4},
                             "solver": {"method": "linear"}})
    run = simulate(scene)
    sigma = node_stress(run.network, run.chords, run.end_forces)
    p = run.network.positions
    inner = ((p[:, 0] > 3) & (p[:, 0] < p[:, 0].max() - 3) & (p[:, 1] > 3)
             & (p[:, 1] < p[:, 1].max() - 3))
    macro = run.history.stress[1]
    excess = (sigma[inner, 1, 1].mean() / macro - 1) * nx
    assert 1.0 < excess < 1.4
    assert sigma[inner, 1, 1].std() < 3e-3 * sigma[inner, 1, 1].mean()
    assert abs(sigma[inner, 0, 0].mean()) < 0.25 / nx * macro  # uniaxial: no transverse stress


def hashin_shtrikman(kp, gp, km, gm, fp):
    """2D Hashin-Shtrikman bounds of E = 4KG/(K+G), phase p stiffer."""
    fm = 1.0 - fp
    k_lo = km + fp / (1 / (kp - km) + fm / (km + gm))
    k_hi = kp + fm / (1 / (km - kp) + fp / (kp + gp))
    g_lo = gm + fp / (1 / (gp - gm) + fm * (km + 2 * gm) / (2 * gm * (km + gm)))
    g_hi = gp + fm / (1 / (gm - gp) + fp * (kp + 2 * gp) / (2 * gp * (kp + gp)))
    young = lambda k, g: 4 * k * g / (k + g)  # noqa: E731
    return young(k_lo, g_lo), young(k_hi, g_hi)


@pytest.mark.parametrize("ratio", [10.0, 0.1])
def test_composite_between_hashin_shtrikman_bounds(ratio):
    """No pores (matrix fraction 1), interfaces with the matrix's properties: E between the 2D
    HS bounds of the phases' lattice moduli K = sqrt(3) k / 2, G = sqrt(3) k / 4 at the
    lattice's area fractions (triangles inside one particle)."""
    scene = scene_from_dict({"lattice": {"nx": 60, "ny": 69}, "element": {"threshold": INF},
                             "packing": {"particles": 30}, "matrix": {"fraction": 1.0},
                             "phases": {"particle": {"stiffness": ratio}},
                             "loading": {"steps": 1, "max_strain": 1e-4},
                             "solver": {"method": "linear"}})
    run = simulate(scene)
    young = measure(run).young_modulus
    fp = run.network.attrs["area_fraction_particle"]
    assert run.network.attrs["area_fraction_pore"] == 0
    c = np.sqrt(3.0)
    bounds = sorted(hashin_shtrikman(c * ratio / 2, c * ratio / 4, c / 2, c / 4, fp)
                    if ratio > 1 else hashin_shtrikman(c / 2, c / 4, c * ratio / 2,
                                                       c * ratio / 4, 1 - fp))
    assert bounds[0] < young < bounds[1]


def test_uniform_labelled_sample_is_the_homogeneous_lattice():
    """Particles and matrix given one set of properties (every phase, no pores) reproduce the
    plain lattice's fracture run exactly: same draws, same breaks, same stresses."""
    base = {"lattice": {"nx": 30, "ny": 30, "alpha": 0.2, "seed": 3},
            "element": {"threshold": 0.01, "threshold_spread": 0.5},
            "loading": {"steps": 60, "max_strain": 0.03},
            "solver": {"method": "linear"}}
    plain = run_scene(scene_from_dict(base))
    same = {"threshold": 0.01, "threshold_spread": 0.5, "stiffness": 1.0}
    labelled = run_scene(scene_from_dict({**base, "packing": {"particles": 12},
                                          "matrix": {"fraction": 1.0},
                                          "phases": {p: same for p in ("particle", "matrix")}}))
    assert int(plain.n_broken[-1]) > 20
    np.testing.assert_array_equal(plain.broken_step, labelled.broken_step)
    np.testing.assert_allclose(labelled.stress, plain.stress, rtol=1e-12, atol=0)
    assert labelled.attrs["elements_particle"] > 0 and labelled.attrs["elements_matrix"] > 0


def test_phase_keys_set_the_elements_of_their_phase():
    scene = granular(phases={"particle_particle": {"threshold": 0.5},
                             "particle_matrix": {"stiffness": 0.25}})
    run = simulate(scene)
    code = run.network.labels["phase"]
    k, th = run.properties["stiffness"], run.threshold
    assert np.all(k[code == 0] == 10.0) and np.all(k[code == 1] == 1.0)
    assert np.all(k[code == 2] == 0.25) and np.all(th[code == 3] == 0.5)
    assert np.all(np.isinf(th[code != 3]))


def test_matrix_fills_contacts_first_and_nests():
    """The matrix rule (geometry/phases.py): smaller gap widths are filled first, so the matrix
    of a smaller fraction lies inside that of a larger one, and 1 leaves no pore."""
    net = {f: build_network(granular(fraction=f)) for f in (0.0, 0.1, 0.4, 1.0)}
    m = {f: n.node_labels["phase"] == MATRIX for f, n in net.items()}
    assert not m[0.0].any() and not (net[1.0].node_labels["phase"] == PORE).any()
    assert np.all(m[0.1] <= m[0.4]) and np.all(m[0.4] <= m[1.0])
    pore_space = (net[0.1].node_labels["phase"] != PARTICLE).sum()
    assert m[0.1].sum() == round(0.1 * pore_space)
    packing = pack(packing_spec(granular()))
    _, gaps = surface_distances(net[0.1].positions, packing)
    width = gaps.sum(axis=1)
    assert width[m[0.1]].max() <= width[(net[0.1].node_labels["phase"] == PORE)].min()
    # elements with an end in a pore are absent
    ph = net[0.1].node_labels["phase"]
    assert not np.any(ph[net[0.1].node_i] == PORE) and not np.any(ph[net[0.1].node_j] == PORE)


def test_packing_reproducible_dense_and_cached(tmp_path):
    scene = granular(particles=60, nx=60, ny=69)
    spec = packing_spec(scene)
    a, b = pack(spec), pack(spec)
    np.testing.assert_array_equal(a.centres, b.centres)
    assert a.status == "jammed" and 0.74 < a.fraction < 0.86
    radii = np.unique(np.round(a.radii, 12))
    assert radii.size == 2 and np.isclose(radii[1] / radii[0], 1.5)
    assert (np.isclose(a.radii, radii[0])).sum() == 30
    # walls one spacing outside the outer nodes
    lo = a.centres - a.radii[:, None]
    assert lo.min() >= -1.0 - 1e-9
    save_packing(a, tmp_path / "p.nc")
    c = load_packing(tmp_path / "p.nc", spec)
    np.testing.assert_array_equal(c.centres, a.centres)
    other = packing_spec(granular(particles=60, nx=60, ny=69, packing={"seed": 2}))
    assert pack(other).centres[0, 0] != a.centres[0, 0]
    with pytest.raises(PackingError, match="seed"):
        load_packing(tmp_path / "p.nc", other)
    uniform = pack(packing_spec(granular(packing={"distribution": "uniform"})))
    assert np.unique(uniform.radii).size == uniform.radii.size


def test_result_variables_and_vtu_export(tmp_path):
    import meshio

    ds = run_scene(granular())
    for name in ("phase", "particle", "element_phase", "stress_xx", "stress_yy", "stress_xy",
                 "normal_force", "tangential_force", "normal_x", "normal_y", "contact_length",
                 "particle_i", "particle_j", "particle_radius", "phase_stress_yy"):
        assert name in ds and "units" in ds[name].attrs, name
    assert ds.phase.attrs["flag_meanings"] == "pore particle matrix"
    assert (ds.particle.values[ds.phase.values != PARTICLE] == -1).all()
    assert float(ds.phase_stress_yy.sel(solid_phase="particle")) < 0  # compression
    path = tmp_path / "g.nc"
    ds.to_netcdf(path)
    assert main(["export", str(path), "--vtu", str(tmp_path / "vtu")]) == 0
    mesh = meshio.read(tmp_path / "vtu" / "g.vtu")
    np.testing.assert_allclose(mesh.points[:, 0], ds.x.values)
    np.testing.assert_array_equal(mesh.cells_dict["line"][:, 0], ds.node_i.values)
    np.testing.assert_allclose(mesh.point_data["stress_yy"], ds.stress_yy.values)
    np.testing.assert_array_equal(mesh.cell_data["element_phase"][0], ds.element_phase.values)
    np.testing.assert_allclose(mesh.point_data["displacement"][:, 1], ds.uy.values)


@pytest.mark.parametrize("data, key", [
    ({"packing": {"particles": 2000}}, "packing.particles"),
    ({"packing": {"particles": 30, "fraction": 0.95}}, "packing.fraction"),
])
def test_bad_packing_is_one_clear_error(tmp_path, data, key):
    out = tmp_path / "r.nc"
    with pytest.raises(SceneError, match=key.replace(".", r"\.")):
        build_network(scene_from_dict({"lattice": {"nx": 40, "ny": 46}, **data}))
    scene = tmp_path / "s.yaml"
    import yaml

    scene.write_text(yaml.safe_dump({"lattice": {"nx": 40, "ny": 46}, **data}))
    assert main(["run", str(scene), "-o", str(out)]) == 2
    assert not out.exists() and not list(tmp_path.glob(".r.nc*"))


@pytest.mark.parametrize("data, key", [
    ({"matrix": {"fraction": 1.5}}, "matrix.fraction"),
    ({"packing": {"particles": 5}, "phases": {"particle": {"modulus": 2.0}}},
     "phases.particle.modulus"),
    ({"packing": {"particles": 5}, "phases": {"particle": {"ratio": 0.2}}},
     "phases.particle.ratio"),
    ({"packing": {"particles": 5}, "phases": {"grain": {"stiffness": 2.0}}}, "phases.grain"),
])
def test_bad_phase_keys_named(data, key):
    with pytest.raises(SceneError, match=key.replace(".", r"\.")):
        scene_from_dict(data)


def test_phases_without_particles_are_noted():
    run = simulate(scene_from_dict({"lattice": {"nx": 8, "ny": 8},
                                    "phases": {"matrix": {"stiffness": 2.0}},
                                    "loading": {"steps": 2}}))
    assert [note.name for note in run.notes if "phases.* unused" in note.text] == \
        ["phases_unused"]
    assert np.all(run.properties["stiffness"] == 1.0)


def test_force_statistics_of_an_exponential():
    """p(x) = exp(-x): weak fraction 1 - 1/e, strong decay 1 (memoryless), either sign."""
    from lem.post.forces import force_statistics

    x = np.random.default_rng(1).exponential(size=200_000)
    stats = force_statistics(np.concatenate([-3.0 * x, 0.5 * x[:50_000]]))
    assert stats["compression"]["contacts"] == 200_000
    assert abs(stats["compression"]["weak_fraction"] - (1 - np.exp(-1))) < 3e-3
    assert abs(stats["compression"]["strong_decay"] - 1.0) < 0.01
    assert abs(stats["tension"]["strong_decay"] - 1.0) < 0.02


def test_crack_distance():
    from lem.studies.granular import crack_distance

    def fake(xs):
        n = len(xs)
        return xr.Dataset({"x": ("node", np.r_[xs, xs]), "y": ("node", np.r_[np.zeros(n),
                                                                             np.ones(n)]),
                           "node_i": ("element", np.arange(n)),
                           "node_j": ("element", np.arange(n) + n),
                           "broken_step": ("element", np.zeros(n, dtype=int))},
                          attrs={"scene": '{"lattice": {"spacing": 1.0}}'})

    a = fake(np.arange(10.0))
    assert crack_distance(a, a) == (0.0, 0.0)
    b = fake(np.arange(10.0))
    b["y"] = b.y + 2.0
    assert crack_distance(a, b) == pytest.approx((2.0, 2.0))
    b.attrs["scene"] = '{"lattice": {"spacing": 0.5}}'  # in spacings of the first run
    a.attrs["scene"] = b.attrs["scene"]
    assert crack_distance(a, b) == pytest.approx((4.0, 4.0))


def test_crack_distance_in_diameters_meets_on_the_packing_scale():
    """The resolution study's distance, in mean diameters of d/a spacings each: in a scene
    with units the packing keeps its size, so one crack (y = 1 mm, a 1 mm diameter) meshed at
    d/a = 4 and 8 (spacings 0.25 and 0.125 mm) is at distance 0 (over d/a alone it was not);
    in lattice units (spacing 1) the d/a = 8 packing is twice the size and its crack, at
    twice the coordinates, is the same one."""
    from lem.studies.resolution import crack_distance_diameters

    def run(scale, spacing):
        xs = np.arange(10.0) * scale
        n = xs.size
        return xr.Dataset({"x": ("node", np.r_[xs, xs]),
                           "y": ("node", np.r_[np.full(n, scale), np.full(n, scale)]),
                           "node_i": ("element", np.arange(n)),
                           "node_j": ("element", np.arange(n) + n),
                           "broken_step": ("element", np.zeros(n, dtype=int))},
                          attrs={"scene": f'{{"lattice": {{"spacing": {spacing}}}}}'})

    assert crack_distance_diameters(run(1.0, 0.25), run(1.0, 0.125), 4.0, 8.0) == (0.0, 0.0)
    assert crack_distance_diameters(run(4.0, 1.0), run(8.0, 1.0), 4.0, 8.0) == (0.0, 0.0)
    assert crack_distance_diameters(run(4.0, 1.0), run(4.0, 1.0), 4.0, 8.0)[0] > 0.1


def test_mean_and_hausdorff_distance_between_point_sets():
    """Each point to the other set's nearest: one crack a point at the origin, the other the
    same point and one 3 away (means 0 and 1.5, averaged 0.75; the farthest 3); symmetric;
    NaN when a set is empty."""
    from lem.post.measure import crack_distance

    a, b = np.array([[0.0, 0.0]]), np.array([[0.0, 0.0], [3.0, 0.0]])
    assert crack_distance(a, b) == pytest.approx((0.75, 3.0))
    assert crack_distance(b, a) == pytest.approx((0.75, 3.0))
    assert np.isnan(crack_distance(a, np.zeros((0, 2)))).all()


def test_packing_file_through_the_cli(tmp_path):
    import yaml

    scene = tmp_path / "s.yaml"
    scene.write_text(yaml.safe_dump({"lattice": {"nx": 40, "ny": 46},
                                     "element": {"threshold": INF},
                                     "packing": {"particles": 20},
                                     "loading": {"steps": 1, "max_strain": 1e-4}}))
    assert main(["pack", str(scene), "-o", str(tmp_path / "p.nc")]) == 0
    assert main(["run", str(scene), "--packing", str(tmp_path / "p.nc"),
                 "-o", str(tmp_path / "a.nc")]) == 0
    assert main(["run", str(scene), "-o", str(tmp_path / "b.nc")]) == 0
    with xr.open_dataset(tmp_path / "a.nc") as a, xr.open_dataset(tmp_path / "b.nc") as b:
        np.testing.assert_array_equal(a.normal_force, b.normal_force)
    assert main(["run", str(scene), "--packing", str(tmp_path / "p.nc"), "--set",
                 "packing.particles=21", "-o", str(tmp_path / "c.nc")]) == 2
    assert not (tmp_path / "c.nc").exists()


def test_a_sweep_with_an_unconverged_granular_point_collects_nan():
    """A point whose solver did not converge has no contact forces (no state to read them
    from): the sweep's force densities and model comparison take NaN there and go on (the
    paper-scale bonded DEM stopped the collection with an AttributeError before)."""
    from lem.studies.granular import force_densities, model_comparison

    base = ["lattice.nx=24", "lattice.ny=24", "packing.particles=6", "element.type=beam",
            "element.threshold=.inf", "loading.steps=1", "loading.max_strain=1e-4"]
    lem = run_scene(load_scene(None, [*base, "model.type=lattice"]))
    bp = run_scene(load_scene(None, [*base, "model.type=beam-particle"]))
    failed = bp.drop_vars([v for v in bp.variables if v.startswith("elastic_")])
    dims, shape = ("model_type",), (2,)
    coords = {"model_type": np.array(["lattice", "beam-particle"])}
    for other, finite in ((bp, True), (failed, False)):
        runs = {"lattice": lem, "beam-particle": other}
        point = {(0,): "lattice", (1,): "beam-particle"}
        dens = force_densities(dims, shape, coords, runs, point)[0]["force_density"][1]
        assert np.isfinite(dens[1]).any() == finite
        r = model_comparison(dims, shape, coords, runs, point)[0]["pearson"][1]
        assert np.isfinite(r[0]) == finite
