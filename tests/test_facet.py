"""Facets: a material's lattice (lem.elements.facet). The element against OOFEM's lattice2d
strain matrix, its exact energy by finite differences and rigid motions, the Voronoi facets
against explicit circumcentres, the elastic calibration in periodic cells (exact on the
regular lattice, within 1 % on random ones, the bulk modulus exact on both), the saw-tooth's
energy, and the crack-mouth opening against Tada's LEFM handbook."""

import numpy as np
import pytest

import lem
from lem import load_scene, run_scene, scene_from_dict
from lem.drive.sample import build_model, build_network
from lem.elements.calibration import RANDOM_SHEAR
from lem.elements.facet import measure_shear_curve
from lem.elements.softening import CORNERS, saw_tooth, snap_back_length, stress_at_strain
from lem.elements.softening import ripple as softening_ripple
from lem.geometry.dual import facets
from lem.geometry.random_lattice import random_lattice

# the shipped concrete beam's configuration before its scene took projected areas, stretched
# teeth and the unilateral platen: the numbers docs/materials.md quotes were made with it
FORMER = ["element.fracture_area=facet", "element.teeth_fit=ripple", "loading.platen=bonded",
          "failure.stop_stress_ratio=0.02"]

INF = float("inf")


def facet_model(kind="random", linear=True, **element):
    scene = scene_from_dict({"lattice": {"nx": 8, "ny": 8, "kind": kind, "seed": 3},
                             "element": {"type": "facet", "threshold": 3.0,
                                         "youngs_modulus": 30000.0, "poissons_ratio": 0.2,
                                         "thickness": 2.0, **element}})
    return build_model(scene, build_network(scene), linear)


def test_voronoi_facets_join_the_circumcentres():
    """h and the facet midpoint's offset e of every interior element of a random lattice,
    against the circumcentres of its two triangles computed here."""
    net = random_lattice(8, 8, 1.0, 0.6, 0.0, (), 5)
    ratio, offset = facets(net)
    pos, tri = net.positions, net.triangles
    a, b, c = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
    d = 2 * (a[:, 0] * (b[:, 1] - c[:, 1]) + b[:, 0] * (c[:, 1] - a[:, 1])
             + c[:, 0] * (a[:, 1] - b[:, 1]))
    na, nb, nc = (np.sum(p * p, axis=1) for p in (a, b, c))
    centre = np.column_stack([(na * (b[:, 1] - c[:, 1]) + nb * (c[:, 1] - a[:, 1])
                               + nc * (a[:, 1] - b[:, 1])) / d,
                              (na * (c[:, 0] - b[:, 0]) + nb * (a[:, 0] - c[:, 0])
                               + nc * (b[:, 0] - a[:, 0])) / d])
    sides = {}
    for t, corners in enumerate(tri):
        for k in range(3):
            key = tuple(sorted((corners[(k + 1) % 3], corners[(k + 2) % 3])))
            sides.setdefault(key, []).append(t)
    checked = 0
    for e, (i, j) in enumerate(zip(net.node_i, net.node_j)):
        two = sides[tuple(sorted((i, j)))]
        if len(two) != 2:
            continue
        c1, c2 = centre[two[0]], centre[two[1]]
        length = np.hypot(*(pos[j] - pos[i]))
        axis = (pos[j] - pos[i]) / length
        left = np.array([-axis[1], axis[0]])
        mid = 0.5 * (c1 + c2) - 0.5 * (pos[i] + pos[j])
        assert ratio[e] * length == pytest.approx(np.hypot(*(c2 - c1)), rel=1e-9, abs=1e-12)
        assert offset[e] * length == pytest.approx(mid @ left, abs=1e-9)
        checked += 1
    assert checked > 100


def test_the_element_is_oofems_lattice2d():
    """Each element's small-displacement stiffness is B^T D B l h t with OOFEM's B (normal
    strain with the facet's eccentricity, shear with the cells' rotations) and D = E_0 diag(1,
    alpha), in the element's frame."""
    model = facet_model()
    blocks = model.element_stiffness(np.arange(model.node_i.size))
    e0, alpha = model.normal_modulus[0], model.alpha
    for e in range(model.node_i.size):
        x = model.positions[model.node_j[e]] - model.positions[model.node_i[e]]
        length = np.hypot(*x)
        c, s = x / length
        ecc = model.eccentricity[e]
        b = np.array([[-1, 0, ecc, 1, 0, -ecc], [0, -1, -length / 2, 0, 1, -length / 2]]) / length
        rot = np.zeros((6, 6))
        rot[np.ix_([0, 1], [0, 1])] = rot[np.ix_([3, 4], [3, 4])] = [[c, s], [-s, c]]
        rot[2, 2] = rot[5, 5] = 1.0
        volume = length * model.facet[e] * model.thickness
        local = b.T @ np.diag([e0, alpha * e0]) @ b * volume
        np.testing.assert_allclose(blocks[e], rot.T @ local @ rot, rtol=1e-10,
                                   atol=1e-10 * e0 * model.facet[e])


def test_exact_energy_gradient_and_rigid_motions():
    """The co-rotational energy: its gradient by central differences, and a rigid motion of any
    size (a translation and a rotation of 1 rad, the cells turned with it) stores nothing."""
    model = facet_model(linear=False)
    rng = np.random.default_rng(1)
    u = 1e-3 * rng.standard_normal(model.zeros().shape)
    grad = model.zeros()
    model.energy_gradient(u, grad)
    for node, c in [(3, 0), (17, 1), (30, 2), (41, 2)]:
        h = 1e-7
        up, down = u.copy(), u.copy()
        up[node, c] += h
        down[node, c] -= h
        g = model.zeros()
        slope = (model.energy_gradient(up, g) - model.energy_gradient(down, g)) / (2 * h)
        assert slope == pytest.approx(grad[node, c], rel=1e-6, abs=1e-6 * np.abs(grad).max())
    turn = 1.0
    x = model.positions - model.positions.mean(axis=0)
    rigid = np.column_stack([x[:, 0] * (np.cos(turn) - 1) - x[:, 1] * np.sin(turn) + 0.3,
                             x[:, 0] * np.sin(turn) + x[:, 1] * (np.cos(turn) - 1) - 0.2,
                             np.full(x.shape[0], turn)])
    energy = model.energy_gradient(rigid, model.zeros())
    assert abs(energy) < 1e-18 * model.normal_modulus.max()


def cell(kind, poisson, seed=1, size=12, **lattice):
    ds = run_scene(scene_from_dict({
        "lattice": {"nx": size, "ny": size, "periodic": "xy", "kind": kind, "seed": seed,
                    **lattice},
        "element": {"type": "facet", "threshold": INF, "youngs_modulus": 2.0,
                    "poissons_ratio": poisson}}))
    return {n: float(ds[n]) for n in ("young_modulus", "poisson_ratio", "shear_modulus",
                                      "bulk_modulus")}


@pytest.mark.parametrize("poisson", [0.0, 0.1, 0.2, 0.3])
def test_the_regular_cell_is_the_material_exactly(poisson):
    m = cell("triangular", poisson)
    assert m["young_modulus"] == pytest.approx(2.0, rel=1e-12)
    assert m["poisson_ratio"] == pytest.approx(poisson, abs=1e-12)
    assert m["shear_modulus"] == pytest.approx(2.0 / (2 * (1 + poisson)), rel=1e-12)


def test_random_cells_are_the_material_within_1_percent():
    """Random cells of seeds outside the calibration's (11-14, 40^2): E and nu each within
    1 % (measured: E 0.9997, 0.9987, 0.9974 and nu 0.1003, 0.2011, 0.3019 of 1 and the
    target at nu = 0.1, 0.2, 0.3); the bulk modulus E / (2 (1 - nu)) exact in every cell,
    the affine field's (the calibration's one exact fact)."""
    for poisson in (0.1, 0.2, 0.3):
        cells = [cell("random", poisson, seed, 40) for seed in range(11, 15)]
        young = np.mean([c["young_modulus"] for c in cells]) / 2.0
        nu = np.mean([c["poisson_ratio"] for c in cells])
        assert abs(young - 1) < 0.01 and abs(nu / poisson - 1) < 0.01, (poisson, young, nu)
        for c in cells:
            assert c["bulk_modulus"] == pytest.approx(2.0 / (2 * (1 - poisson)), rel=1e-9)


def test_the_random_shear_table_is_what_the_cells_measure():
    """lem.elements.calibration.RANDOM_SHEAR re-measured at three of its points (40^2, seeds
    1-8): the table is this code's measurement, not a number typed in."""
    table = dict(RANDOM_SHEAR)
    for alpha, g in measure_shear_curve("random", 0.0, 0.6, (0.1, 0.3, 0.6), 40,
                                        range(1, 9)):
        assert g == pytest.approx(table[alpha], abs=6e-6), alpha


def test_another_geometry_is_calibrated_on_its_own_cells():
    """A disordered triangular lattice (alpha 0.3) relaxes in shear: the affine alpha would
    give G 9 % low; calibrated on its own cells (measured on the spot) E and nu land within
    1.5 % for a cell of another seed."""
    affine = run_scene(scene_from_dict({
        "lattice": {"nx": 40, "ny": 40, "periodic": "xy", "alpha": 0.3, "seed": 5},
        "element": {"type": "facet", "threshold": INF, "poissons_ratio": 0.2,
                    "calibration": "affine"}}))
    assert float(affine.shear_modulus) == pytest.approx(1 / 2.4 * 0.91, rel=0.02)
    m = cell("triangular", 0.2, 5, 40, alpha=0.3)
    assert m["young_modulus"] / 2.0 == pytest.approx(1.0, abs=0.015)
    assert m["poisson_ratio"] == pytest.approx(0.2, abs=0.003)


@pytest.mark.parametrize("poisson", [0.0, 0.2])
@pytest.mark.parametrize("axis", ["x", "y"])
def test_the_regular_cells_brittle_strength_is_its_facets_closed_form(axis, poisson):
    """What f_t means on the facets (docs/materials.md, "What the facets' f_t is"): under a
    uniaxial stress s along the load the affine strain (exact on the regular lattice's cell)
    gives a facet of normal n and tangent m the strains e_n = n.e.n, g = m.e.n, and it fails
    where E_0^2 (e_n^2 + alpha g^2) = f_t^2 (E_0 = E / (1 - nu), alpha = (1 - 3 nu) /
    (1 + nu)). Along x the facets normal to the load fail first, at s = (1 - nu) f_t; along y
    the facets at 60 degrees, at 2/sqrt(3) f_t for nu = 0 (a crack across inclined facets is
    stronger by their inclination) and 1.0505 f_t for nu = 0.2. Brittle facets: the first
    break is the peak."""
    alpha, e0 = (1 - 3 * poisson) / (1 + poisson), 1 / (1 - poisson)
    strain = np.diag([1.0, -poisson] if axis == "x" else [-poisson, 1.0])
    largest = 0.0
    for angle in (0.0, np.pi / 3, 2 * np.pi / 3):  # the lattice's three directions
        n, m = np.array([np.cos(angle), np.sin(angle)]), np.array([-np.sin(angle), np.cos(angle)])
        e_n, g = n @ strain @ n, m @ strain @ n
        if e_n > 0:  # the tension branch
            largest = max(largest, e0 * np.sqrt(e_n ** 2 + alpha * g ** 2))
    scene = scene_from_dict({
        "lattice": {"nx": 12, "ny": 14, "periodic": "xy"},
        "element": {"type": "facet", "youngs_modulus": 30000.0, "poissons_ratio": poisson,
                    "threshold": 3.0, "softening": "brittle", "thickness": 1.0},
        "loading": {"mode": "tension", "axis": axis, "max_strain": 0.001},
        "failure": {"rule": "most-critical"}, "solver": {"method": "event"}})
    strength = float(run_scene(scene).failure_stress) / 3.0
    assert strength == pytest.approx(1 / largest, rel=1e-9)
    expected = {("x", 0.0): 1.0, ("y", 0.0): 2 / np.sqrt(3), ("x", 0.2): 0.8, ("y", 0.2): 1.0505}
    assert strength == pytest.approx(expected[axis, poisson], abs=5e-5)


def test_a_softening_cell_breaks_its_facets_tooth_by_tooth():
    """A periodic cell's fracture follows the facets' saw-tooth (it broke them whole, as if
    brittle, before): every event is a tooth, an element breaks after its last, and the cell
    carries more than the brittle one (12^2 random cell, nu = 0.2, seed 1: 0.8389 f_t with 6
    teeth against 0.7196 f_t brittle)."""
    out = {}
    for law, teeth in (("brittle", 1), ("linear", 6)):
        element = {"type": "facet", "youngs_modulus": 30000.0, "poissons_ratio": 0.2,
                   "threshold": 3.0, "thickness": 50.0, "softening": law}
        if teeth > 1:
            element.update({"fracture_energy": 0.1, "teeth": teeth, "teeth_fit": "stretch"})
        ds = run_scene(scene_from_dict({
            "lattice": {"kind": "random", "nx": 12, "ny": 12, "seed": 1, "periodic": "xy"},
            "element": element, "loading": {"mode": "tension", "axis": "x", "max_strain": 0.01},
            "failure": {"rule": "most-critical", "stop_stress_ratio": 0.01},
            "solver": {"method": "event"}}))
        events = np.bincount(ds.break_element.values)
        assert events.max() == teeth  # no element has more events than teeth
        assert np.count_nonzero(events == teeth) == int(ds.n_broken[-1])  # broken: all of them
        out[law] = float(ds.failure_stress) / 3.0
    assert ds.sizes["break"] > int(ds.n_broken[-1])  # teeth before breaks
    assert out == pytest.approx({"brittle": 0.7196, "linear": 0.8389}, abs=5e-5)


def test_poisson_ratios_past_the_lattice_are_refused():
    with pytest.raises(lem.SceneError, match="element.poissons_ratio.*nu <= 0.333"):
        run_scene(scene_from_dict({"lattice": {"nx": 6, "ny": 6},
                                   "element": {"type": "facet", "poissons_ratio": 0.4}}))


@pytest.mark.parametrize("law", ["linear", "bilinear"])
@pytest.mark.parametrize("length", [1.0, 5.0, 50.0])
def test_the_saw_tooth_dissipates_g_f_per_facet_area(law, length):
    """Each tooth's drop at fixed strain dissipates 1/2 (E_k - E_k+1) eps_k^2 per volume; their
    sum times l is G_F, whatever the element's length and the number of teeth; the first
    breaks at f_t, the secants fall, the teeth's strengths lie within the ripple of the
    curve."""
    young, f_t, g_f = np.array([30000.0]), np.array([3.0]), np.array([0.1])
    for teeth in (12, 40):
        weight, strength = saw_tooth(law, teeth, young, f_t, g_f, np.array([length]))
        secant = weight[0] * young[0]
        strain = strength[0] * f_t[0] / secant
        drops = 0.5 * (secant - np.append(secant[1:], 0.0)) * strain ** 2
        assert length * drops.sum() == pytest.approx(g_f[0], rel=1e-12)
        assert strength[0, 0] == 1.0 and np.all(np.diff(weight[0]) < 0)
        # the teeth's strains on the curve, geometric from f_t / E to the curve's end, raised
        # by one factor s (the ripple), their stresses the curve's there times s
        first, end = f_t[0] / young[0], CORNERS[law][-1][0] * g_f[0] / f_t[0] / length
        on_curve = first * (end / first) ** (np.arange(1, teeth) / teeth)
        ripple = strain[1:] / on_curve
        assert np.allclose(ripple, ripple[0], rtol=1e-9) and 1.0 < ripple[0] < 1.4
        # softening.ripple is that factor; ~ (w_c E / (f_t l))^(1/(2N)) (the peaks' sum short
        # of G_F by about 1/q, q = (eps_c / eps_0)^(1/N), made up by s^2 ~ q): within 1.1 %
        s = softening_ripple(law, teeth, young, f_t, g_f, np.array([length]))[0]
        assert s == pytest.approx(ripple[0], rel=1e-12)
        wc = CORNERS[law][-1][0] * g_f[0] / f_t[0]
        assert s == pytest.approx((wc * young[0] / (f_t[0] * length)) ** (0.5 / teeth), rel=0.011)
        stress = stress_at_strain(law, on_curve, young[0], f_t[0], g_f[0], length)
        np.testing.assert_allclose(strength[0, 1:] * f_t[0], ripple[0] * stress, rtol=1e-9)
    assert CORNERS[law][-1][1] == 0.0


@pytest.mark.parametrize("law", ["linear", "bilinear"])
@pytest.mark.parametrize("length", [1.0, 5.0, 50.0])
def test_the_stretched_saw_tooth_dissipates_g_f_with_no_tooth_above_f_t(law, length):
    """teeth_fit stretch: the teeth's peaks on the law with its openings stretched by c
    (G_F c in its corners), c found so that the drops sum to G_F; every tooth k >= 1 weaker
    than f_t (ripple's first ones are s f_t), c > 1 and falling with the teeth as the ripple's
    s^2 ~ q does."""
    young, f_t, g_f = np.array([30000.0]), np.array([3.0]), np.array([0.1])
    stretch = []
    for teeth in (12, 40):
        weight, strength = saw_tooth(law, teeth, young, f_t, g_f, np.array([length]), "stretch")
        secant = weight[0] * young[0]
        strain = strength[0] * f_t[0] / secant
        drops = 0.5 * (secant - np.append(secant[1:], 0.0)) * strain ** 2
        assert length * drops.sum() == pytest.approx(g_f[0], rel=1e-12)
        assert strength[0, 0] == 1.0 and np.all(strength[0, 1:] < 1.0)
        assert np.all(np.diff(weight[0]) < 0) and np.all(np.diff(strength[0]) < 0)
        c = softening_ripple(law, teeth, young, f_t, g_f, np.array([length]), "stretch")[0]
        # the teeth lie on the stretched law: its stress at their strains
        np.testing.assert_allclose(
            strength[0, 1:] * f_t[0],
            stress_at_strain(law, strain[1:], young[0], f_t[0], c * g_f[0], length), rtol=1e-9)
        q = (CORNERS[law][-1][0] * c * g_f[0] / f_t[0] * young[0] / (f_t[0] * length)) ** (
            1 / teeth)
        # the law's end over eps_0 to the power 1/N: c = q for the linear law (found, to
        # round-off: c^(N - 1) = w_c E / (f_t l)), below it for the bilinear one
        assert 1.0 < c <= q * (1 + 1e-12)
        assert (c == pytest.approx(q, rel=1e-12)) == (law == "linear")
        stretch.append(c)
        ripple_first = saw_tooth(law, teeth, young, f_t, g_f, np.array([length]))[1][0, 1]
        assert ripple_first > 1.0  # the ripple's first softened tooth is stronger than f_t
    assert stretch[1] < stretch[0]


def pulled_facet(model, angle: float):
    """The model's largest facet alone, its second node pulled 1e-4 along ``angle`` off the
    element's axis (opening and sliding mixed): the element and the displacements."""
    e = int(np.argmax(model.facet))
    model.set_dormant(np.arange(model.network.n_elements) != e)
    pos = model.network.positions
    i, j = model.node_i[e], model.node_j[e]
    axis = (pos[j] - pos[i]) / np.linalg.norm(pos[j] - pos[i])
    u = model.zeros()
    turn = np.radians(angle)
    u[j, :2] = 1e-4 * (np.cos(turn) * axis + np.sin(turn) * np.array([-axis[1], axis[0]]))
    return e, u


def tooth_by_tooth(model, e: int, u: np.ndarray) -> tuple[float, int]:
    """The facet broken tooth after tooth at fixed ends, each at the criterion's load factor
    along u: the elastic energy the drops release, and the number of teeth."""
    grad, released, teeth = np.zeros_like(u), 0.0, 0
    while model.intact[e]:
        state = model.load_factors(u)[e] * u
        before = model.energy_gradient(state, grad)
        model.fail(np.array([e]))
        released += before - (model.energy_gradient(state, grad) if model.intact[e] else 0.0)
        teeth += 1
    return released, teeth


@pytest.mark.parametrize("angle", [0.0, 30.0, 60.0, 80.0])
def test_a_facet_dissipates_g_f_per_area_in_mixed_mode(angle):
    """One facet pulled at fixed ends along a direction ``angle`` off its axis (opening and
    sliding mixed), tooth after tooth at the criterion's load factor: the elastic energy each
    drop releases sums to G_F h t. A tension cut-off sigma_n <= f_t gave 1.14, 2.27 and 8.64
    of it at 30, 60 and 80 degrees (the shear spring's energy lost with every tooth)."""
    model = facet_model(fracture_energy=0.1, softening="linear", teeth=12)
    e, u = pulled_facet(model, angle)
    released, teeth = tooth_by_tooth(model, e, u)
    assert teeth == 12
    assert released == pytest.approx(0.1 * model.facet[e] * model.thickness, rel=1e-12)


@pytest.mark.parametrize("angle", [0.0, 30.0, 60.0, 90.0])
def test_the_strength_surface_is_continuous_and_dissipates_more_in_sliding(angle):
    """tension_surface: strength, sigma_n^2 + tau^2 / s^2 <= f_t^2 (s = shear_strength = 2):
    the first tooth at that surface (a facet pulled off its axis, opening and sliding; at 90
    degrees it slides alone, sigma_n ~ 0, and breaks at tau = c, Mohr-Coulomb's cohesion),
    and the teeth together release G_F h t times (sigma_n^2 + tau^2 / alpha) /
    (sigma_n^2 + tau^2 / s^2), the state's own ratio: 1 in opening, up to s^2 / alpha in
    sliding."""
    model = facet_model(fracture_energy=0.1, softening="linear", teeth=12,
                        tension_surface="strength")
    e, u = pulled_facet(model, angle)
    first = model.load_factors(u)[e] * u
    model.energy_gradient(first, np.zeros_like(u))
    normal, tau = (v[e] for v in model.stresses(model.forces(first)))
    alpha = float(np.broadcast_to(model.alpha, model.facet.shape)[e])
    if normal > 0:
        assert np.hypot(normal, tau / 2.0) == pytest.approx(3.0, rel=1e-9)
    else:  # Mohr-Coulomb: |tau| = c - mu sigma_n
        assert abs(tau) == pytest.approx(2.0 * 3.0 - 0.2 * normal, rel=1e-9)
    ratio = (normal ** 2 + tau ** 2 / alpha) / (max(normal, 0) ** 2 + tau ** 2 / 4.0)
    released, _ = tooth_by_tooth(model, e, u)
    if normal > 0:
        assert released == pytest.approx(0.1 * model.facet[e] * model.thickness * ratio,
                                         rel=1e-9)
    assert (ratio == pytest.approx(1.0, abs=1e-9)) == (angle == 0.0)


def test_a_brazilian_disk_of_facets_keeps_its_bearing_strips_elastic():
    """A bearing strip's facets never break (f_t = inf): their saw-tooth is the elastic tooth
    alone (it was NaN, and the scene refused as a snap-back); the disk splits around them."""
    ds = run_scene(scene_from_dict({
        "units": {"length": "mm", "force": "N"},
        "lattice": {"kind": "random", "width": 60.0, "height": 60.0, "spacing": 5.0,
                    "shape": "disk"},
        "element": {"type": "facet", "youngs_modulus": 30000.0, "thickness": 50.0,
                    "threshold": 3.0, "fracture_energy": 0.1, "teeth": 12},
        "loading": {"mode": "brazilian", "contact": 2.0, "strip": 2.0, "max_strain": 0.01},
        "failure": {"rule": "most-critical", "max_cycles": 100000},
        "solver": {"method": "event"}}))
    strips = ~np.isfinite(ds.threshold.values)
    assert strips.sum() > 10 and ds.attrs["reason"] == "sample_failed"
    assert np.all(ds.element_damage.values[strips] == 0)
    assert ds.element_damage.values[~strips].max() == 1.0


def test_snap_back_is_refused_by_name():
    """An element longer than E_0 |dw/dsigma| on its law's steepest piece snaps back: 2 l_ch
    for the linear law, 1.2 l_ch for the bilinear one (its first piece; l_ch = E_0 G_F / f_t^2
    = 41.67 here), the allowed length named."""
    with pytest.raises(lem.SceneError, match=r"lattice.spacing.*allows 83\.33.*fracture_energy"):
        run_scene(scene_from_dict({"lattice": {"nx": 6, "ny": 6, "spacing": 100.0},
                                   "element": {"type": "facet", "youngs_modulus": 30000.0,
                                               "threshold": 3.0, "fracture_energy": 0.01}}))
    assert snap_back_length("bilinear", 37500.0, 3.0, 0.01) == pytest.approx(50.0)
    with pytest.raises(lem.SceneError, match=r"allows 50(\.0)?[ :(]"):
        run_scene(scene_from_dict({"lattice": {"nx": 6, "ny": 6, "spacing": 70.0},
                                   "element": {"type": "facet", "youngs_modulus": 30000.0,
                                               "threshold": 3.0, "fracture_energy": 0.01,
                                               "softening": "bilinear"}}))


def test_the_crack_mouth_opens_as_tadas_handbook_says():
    """A notched beam (S/D = 4, a/D = 0.3, E = 30 GPa, plane stress) on a random lattice of
    facets, elastic: CMOD = 4 sigma_N a V(a/D) / E with Tada's V for S/D = 4 and sigma_N =
    6 M / (t D^2); measured 1.034, 1.041, 1.039 of it at a = D/20, D/40, D/80 (the lattice's
    notch a spacing wide)."""
    ratios = []
    for spacing in (5.0, 2.5):
        ds = run_scene(scene_from_dict({
            "lattice": {"width": 400.0, "height": 100.0, "spacing": spacing, "kind": "random",
                        "notch": [0.5, 0, 0.5, 0.3]},
            "element": {"type": "facet", "youngs_modulus": 30000.0, "threshold": INF},
            "loading": {"mode": "bending", "span": 1.0, "contact": 0.1, "max_strain": 1e-4,
                        "steps": 1}, "solver": {"method": "linear"}}))
        load, cmod = abs(float(ds.bending_load[-1])), float(ds.cmod[-1])
        a = 0.3
        tada = 0.76 - 2.28 * a + 3.87 * a ** 2 - 2.04 * a ** 3 + 0.66 / (1 - a) ** 2
        sigma = 6 * load * ds.attrs["span"] / 4 / 100.0 ** 2
        ratios.append(cmod / (4 * sigma * a * 100.0 * tada / 30000.0))
    assert ratios == pytest.approx([1.034, 1.041], abs=5e-4)


def test_an_off_centre_notch_opens_by_its_local_bending_moment():
    """A beam notched off mid-span (a mixed-mode test's geometry; S/D = 8, a/D = 0.3, the
    regular lattice, elastic): the gauge straddles the notch's own mouth on the supports'
    face, and the notch at 0.3 S opens 0.75 times the one at 0.4 S, the ratio of the bending
    moments there (P/2 (S/2 - e)); measured 0.7459 on both sides of mid-span. The mid-span
    section is uncut: notch_depth 0."""
    from lem.drive.sample import build_sample
    from lem.loading.bending import mouth_gauge

    per_load = {}
    for x in (0.3, 0.4, 0.6, 0.7):
        scene = scene_from_dict({
            "lattice": {"width": 800.0, "height": 100.0, "spacing": 5.0, "kind": "triangular",
                        "notch": [x, 0, x, 0.3]},
            "element": {"type": "facet", "youngs_modulus": 30000.0, "threshold": INF},
            "loading": {"mode": "bending", "span": 1.0, "contact": 0.1, "max_strain": 1e-4,
                        "steps": 1}, "solver": {"method": "linear"}})
        ds = run_scene(scene)
        assert ds.attrs["notch_depth"] == 0.0
        per_load[x] = float(ds.cmod[-1]) / abs(float(ds.bending_load[-1]))
        model, _ = build_sample(scene, True)
        gauge = mouth_gauge(model, scene)
        ends = model.network.positions[[gauge.node_a, gauge.node_b]]
        mouth = x * model.network.positions[:, 0].max()
        assert (ends[:, 1] == 0.0).all() and ends[0, 0] < mouth < ends[1, 0]
        assert ends[1, 0] - ends[0, 0] <= 2 * 5.0
    ratios = [per_load[0.3] / per_load[0.4], per_load[0.7] / per_load[0.6]]
    assert ratios == pytest.approx([0.75, 0.75], rel=1e-2)  # the moments'
    assert ratios == pytest.approx([0.7459, 0.7459], abs=5e-5)  # as measured, docs


@pytest.mark.slow
def test_the_concrete_beam_at_two_spacings_the_docs_quote():
    """docs/materials.md's objectivity table (benchmarks/bench_objectivity.py) at D/10 and
    D/20: peaks 3942 and 3928 N, 1.386 and 1.348 G_F per ligament area; the beam's run ends by
    its failure, its cmod grows past the peak, the exact models take the same saw-tooth."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    peaks, energies = [], []
    for spacing in (10.0, 5.0):
        ds = run_scene(load_scene(root / "scenes" / "concrete_beam.yaml",
                                  [*FORMER, f"lattice.spacing={spacing}",
                                   f"loading.contact={20 / spacing}"]))
        assert ds.attrs["reason"] == "sample_failed" and ds.bending_load.attrs["units"] == "N"
        peaks.append(abs(float(ds.peak_bending_load)))
        energies.append(float(ds.dissipated_energy[-1]) / (0.1 * 80 * 50))
        at = int(np.nanargmax(np.abs(ds.elastic_bending_load.values)))
        assert float(ds.cmod[-1]) > 10 * float(ds.cmod[at])
    assert peaks == pytest.approx([3942.1, 3927.8], abs=0.5)
    assert energies == pytest.approx([1.386, 1.348], abs=5e-4)


@pytest.mark.slow
def test_the_concrete_beam_with_projected_fracture_areas_the_docs_quote():
    """docs/materials.md's objectivity table with element.fracture_area projected, D/10 and
    D/20: peaks 3881.7 and 3841.2 N (3942 and 3928 with the facets' own areas), 1.168 and 1.062
    G_F per ligament area (1.386, 1.348); the broken facets' projected area 0.991 and 0.869 of
    the ligament (their own 1.183 and 1.074)."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    peaks, energies, shares = [], [], []
    for spacing in (10.0, 5.0):
        scene = load_scene(root / "scenes" / "concrete_beam.yaml",
                           [*FORMER, f"lattice.spacing={spacing}",
                            f"loading.contact={20 / spacing}", "element.fracture_area=projected"])
        ds = run_scene(scene)
        assert ds.attrs["reason"] == "sample_failed"
        peaks.append(abs(float(ds.peak_bending_load)))
        energies.append(float(ds.dissipated_energy[-1]) / (0.1 * 80 * 50))
        network = build_network(scene)
        broken = ds.element_damage.values >= 1.0
        area = (facets(network)[0] * network.lengths)[broken]
        shares.append(float((area * ds.element_fracture_area_ratio.values[broken]).sum()) / 80)
    assert peaks == pytest.approx([3881.7, 3841.2], abs=0.5)
    assert energies == pytest.approx([1.168, 1.062], abs=5e-4)
    assert shares == pytest.approx([0.991, 0.869], abs=5e-4)


@pytest.mark.slow
def test_the_saw_tooths_ripple_is_the_strips_strength_above_f_t():
    """The teeth's strengths ride the ripple s = (w_c E_0 / (f_t l))^(1/(2N)) above the
    softening curve (1.057 at 40 teeth, 1.014 at 160 for the 10 mm facets), and the peaks with
    them (benchmarks/bench_teeth.py): the unnotched strip at 10 mm (projected areas) carries
    1.0456 f_t with 40 teeth, 1.0170 with 160 (1.0089 by Richardson from 160 and 320); the
    beam 3799.2 N with 160 (3881.7 with 40)."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    strengths = []
    for teeth in (40, 160):
        scene = load_scene(root / "scenes" / "concrete_beam.yaml", [*FORMER,
            "lattice.spacing=10", "lattice.width=100", "lattice.height=100",
            "loading.mode=tension", "loading.grips=clamped", "failure.stop_stress_ratio=0.01",
            "lattice.notch=null", "element.fracture_area=projected", f"element.teeth={teeth}"])
        strengths.append(float(run_scene(scene).failure_stress) / 3.0)
    assert strengths == pytest.approx([1.0456, 1.0170], abs=5e-5)
    ds = run_scene(load_scene(root / "scenes" / "concrete_beam.yaml", [*FORMER,
        "lattice.spacing=10", "loading.contact=2", "element.fracture_area=projected",
        "element.teeth=160"]))
    assert abs(float(ds.peak_bending_load)) == pytest.approx(3799.2, abs=0.5)
    # the run says how large its ripple is (its shortest facets': the largest s)
    assert ds.attrs["saw_tooth_ripple"] == pytest.approx(1.0155, abs=5e-5)


@pytest.mark.slow
def test_the_stretched_teeth_reach_the_peaks_in_fewer_teeth():
    """teeth_fit stretch (benchmarks/bench_teeth.py): with 40 teeth the concrete beam at 10 mm
    (projected areas) peaks at 3780.4 N, where the ripple needs 320 (its 40 teeth:
    3881.7 N; Richardson's limit from 160 and 320: 3774.2 N); the unnotched strip at
    0.9932 f_t (the ripple's 40: 1.0456)."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    ds = run_scene(load_scene(root / "scenes" / "concrete_beam.yaml", [*FORMER,
        "lattice.spacing=10", "loading.contact=2", "element.fracture_area=projected",
        "element.teeth_fit=stretch"]))
    assert abs(float(ds.peak_bending_load)) == pytest.approx(3780.4, abs=0.5)
    assert ds.attrs["saw_tooth_ripple"] == pytest.approx(1.1349, abs=5e-5)  # c, not s
    scene = load_scene(root / "scenes" / "concrete_beam.yaml", [*FORMER,
        "lattice.spacing=10", "lattice.width=100", "lattice.height=100", "loading.mode=tension",
        "loading.grips=clamped", "failure.stop_stress_ratio=0.01", "lattice.notch=null",
        "element.fracture_area=projected", "element.teeth_fit=stretch"])
    assert float(run_scene(scene).failure_stress) / 3.0 == pytest.approx(0.9932,
                                                                          abs=5e-5)


def test_a_cells_moduli_and_strength_are_per_area_whatever_its_thickness():
    """A facet cell's stresses are per area, as its uniaxial tests' are: the regular cell of
    E = 30 GPa gives E = 30000 N/mm^2 and the same strength at t = 1 and 2 mm (before, the
    cell's mean stress was per unit thickness: E t)."""
    out = []
    for t in (1.0, 2.0):
        ds = run_scene(scene_from_dict({
            "units": {"length": "mm", "force": "N"},
            "lattice": {"nx": 12, "ny": 12, "periodic": "xy"},
            "element": {"type": "facet", "youngs_modulus": 30000.0, "poissons_ratio": 0.2,
                        "thickness": t, "threshold": 3.0, "fracture_energy": 0.1,
                        "softening": "linear"},
            "loading": {"max_strain": 0.01}}))
        assert ds.young_modulus.attrs["units"] == "N / mm^2"
        out.append((float(ds.young_modulus), float(ds.failure_stress)))
    assert out[0][0] == pytest.approx(30000.0, rel=1e-12)
    assert out[1] == pytest.approx(out[0], rel=1e-12)


@pytest.mark.parametrize("turn", [0.0, 30.0, 90.0])
def test_the_projected_fracture_area_is_the_facets_share_of_the_crack_plane(turn):
    """element.fracture_area projected: at its onset a facet's G_F becomes G_F |n . p|, p the
    major principal direction at its nodes. Under a uniform stress of principal axes turned by
    ``turn`` (sigma_1 = 1, sigma_2 = -0.3, the affine field that is the regular lattice's exact
    equilibrium), every interior facet's ratio is |n . p| (floored at twice the snap-back
    limit's share), and its saw-tooth dissipates G_F h t times it."""
    model = facet_model(kind="triangular", fracture_energy=0.1, softening="linear", teeth=12,
                        fracture_area="projected")
    net = model.network
    theta = np.radians(turn)
    p = np.array([np.cos(theta), np.sin(theta)])
    rotation = np.array([[p[0], -p[1]], [p[1], p[0]]])
    sigma = rotation @ np.diag([1.0, -0.3]) @ rotation.T
    nu = 0.2
    strain = ((1 + nu) * sigma - nu * np.trace(sigma) * np.eye(2)) / 30000.0
    u = model.zeros()
    u[:, :2] = net.positions[:, :2] @ strain.T
    degree = np.bincount(net.node_i, minlength=net.n_nodes) + np.bincount(net.node_j,
                                                                          minlength=net.n_nodes)
    inner = np.flatnonzero((degree[net.node_i] == 6) & (degree[net.node_j] == 6))
    assert inner.size > 50
    model.onset(inner, u)
    axis = net.vectors[inner, :2] / net.lengths[inner, None]
    floor = 2.0 * net.lengths[inner] / snap_back_length("linear", model.normal_modulus[inner],
                                                          3.0, 0.1)
    expected = np.maximum(np.abs(axis @ p), floor)
    np.testing.assert_allclose(model.fracture_area_ratio()[inner], expected, rtol=1e-9)
    assert np.isnan(np.delete(model.fracture_area_ratio(), inner)).all()
    # the saw-tooth of each: G_F |n . p| per unit facet area (the unit test's sum of drops)
    secant = model.teeth_weight[inner] * model.normal_modulus[inner, None]
    strains = model.teeth_strength[inner] * 3.0 / secant
    drops = 0.5 * (secant - np.hstack([secant[:, 1:], np.zeros((inner.size, 1))])) * strains ** 2
    np.testing.assert_allclose(net.lengths[inner] * drops.sum(axis=1), 0.1 * expected, rtol=1e-9)
    # a second onset of the same facets changes nothing (it is the first tooth's only)
    before = model.teeth_strength.copy()
    model.onset(inner, 2.0 * u[:, ::-1])
    np.testing.assert_array_equal(model.teeth_strength, before)


def notched_strip(spacing: float, area: str):
    """The 100 x 100 mm concrete strip of docs/materials.md's objectivity table, two 20 mm
    notches (ligament 60 mm), pulled by clamped grips to separation."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    return load_scene(root / "scenes" / "concrete_beam.yaml", [*FORMER,
        f"lattice.spacing={spacing}", "lattice.width=100", "lattice.height=100",
        "loading.mode=tension", "loading.grips=clamped", "failure.stop_stress_ratio=0.01",
        "lattice.notch=[[0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]",
        f"element.fracture_area={area}"])


def where_the_energy_went(scene, ds) -> tuple[float, float, float]:
    """Per G_F x ligament area: the energy dissipated, the broken facets' projected area (their
    area times their ratio) and the energy their events released."""
    network = build_network(scene)
    facet = facets(network)[0] * network.lengths * 50.0
    per = np.zeros(network.n_elements)
    np.add.at(per, ds.break_element.values, ds.break_energy_released.values)
    broken = ds.element_damage.values >= 1.0
    ligament = 0.1 * 60.0 * 50.0
    projected = facet[broken] * ds.element_fracture_area_ratio.values[broken]
    return (float(ds.dissipated_energy[-1]) / ligament, float(projected.sum()) * 0.1 / ligament,
            float(per[broken].sum()) / ligament)


def test_a_tortuous_crack_dissipates_g_f_per_unit_of_its_mean_plane():
    """The notched strip at 10 mm: with each facet's own area the crack dissipates 1.333 G_F
    per ligament area (docs/materials.md); projected, 1.174: the broken facets' projected area
    is 1.072 of the ligament and they release G_F times it within 2 % (the saw-tooth's
    redistribution, as with their own areas); the peak moves by 0.5 %."""
    own = run_scene(notched_strip(10.0, "facet"))
    scene = notched_strip(10.0, "projected")
    ds = run_scene(scene)
    total, projected, broken = where_the_energy_went(scene, ds)
    assert float(own.dissipated_energy[-1]) / (0.1 * 60 * 50) == pytest.approx(1.333, abs=5e-4)
    assert (total, projected) == pytest.approx((1.174, 1.072), abs=5e-4)
    assert 1.0 < broken / projected < 1.02
    assert np.all(ds.element_fracture_area_ratio.values[ds.element_damage.values > 0] <= 1.0)
    assert float(ds.failure_stress) / float(own.failure_stress) == pytest.approx(1.0, abs=0.01)
