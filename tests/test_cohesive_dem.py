"""Pair-wise cohesive bonds (``element.theory: pair``) and the cohesive DEM (``model.type:
cohesive-dem``, LAMMPS bpm/rotational without bending stiffness and pair granular).

Closed forms (docs/beam-particle.md, "Pair-wise bonds"): a bond of two touching particles
carries N = k_a (u_j - u_i) . n and a tangential force k_t delta_t at its midpoint,
delta_t = (u_j - u_i) . m - (phi_i + phi_j) l / 2, with k_a = E A / l and k_t = k_c G A / l;
a relative rotation (phi_i = -phi_j) costs nothing (no bending). LAMMPS's pair-wise bonds
against our solve of the same network; bare contacts that close are reported, not hidden."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene
from lem.drive.grips import stabilise
from lem.drive.sample import build_sample
from lem.elements import BeamModel
from lem.elements.beam import cowper
from lem.geometry.bonds import bond_network
from lem.geometry.packing import Packing
from lem.reference import lammps_bpm
from lem.scene import scene_from_dict
from lem.solve.equilibrium import solve_linear
from lem.solve.updates import LinearSystem

E_B, RATIO, NU = 2.0, 0.3, 0.2
KT_OVER_KA = cowper(NU) / (2 * (1 + NU))


def pair_bond(length=2.0):
    """Two particles of radius l/2 touching on the x axis, one pair-wise bond."""
    spec = {"spacing": 0.5, "box_x": 2 * length, "box_y": length}
    packing = Packing(np.array([[0.5, 0.5], [0.5 + length, 0.5]]), np.full(2, length / 2),
                      spec, 0.0, "given", 0.0)
    net = bond_network(packing, 0.05)
    return BeamModel(net, E_B, RATIO, 0.0, np.full(1, np.inf), True, tangential=KT_OVER_KA)


@pytest.mark.parametrize("u", [
    [[0, 0, 0], [1e-3, 0, 0]],  # stretch
    [[0, 0, 0], [0, 1e-3, 0]],  # slide
    [[0, 0, 1e-3], [0, 0, 1e-3]],  # both turn the same way: the contact slides
    [[0, 0, 1e-3], [0, 0, -1e-3]],  # relative rotation: nothing (no bending)
    [[1e-3, -2e-3, 5e-4], [-1e-3, 1e-3, 2e-4]],
])
def test_pair_bond_is_a_normal_and_a_tangential_spring(u):
    model = pair_bond()
    u = np.array(u, dtype=float)
    l = model.network.lengths[0]
    area = (RATIO * l) ** 2
    k_a, k_t = E_B * area / l, cowper(NU) * E_B / (2 * (1 + NU)) * area / l
    (uxi, uyi, pi), (uxj, uyj, pj) = u
    normal = k_a * (uxj - uxi)
    tangential = k_t * ((uyj - uyi) - (pi + pj) * l / 2)
    grad = np.empty_like(u)
    energy = model.energy_gradient(u, grad)
    want = np.array([[-normal, -tangential, -tangential * l / 2],
                     [normal, tangential, -tangential * l / 2]])
    assert np.allclose(grad, want, rtol=1e-12, atol=1e-18)
    assert energy == pytest.approx(0.5 * (normal ** 2 / k_a + tangential ** 2 / k_t),
                                   rel=1e-12, abs=1e-18)  # 1e-12 of k_a (1e-3 l)^2


def test_cohesive_dem_bonds_are_pair_wise_whatever_the_lattice_takes():
    """A sweep's element section is its lattice's too: cohesive-dem sets the bonds' theory to
    pair (the resolved scene says so); the beam-particle criterion needs moments, refused."""
    data = {"model": {"type": "cohesive-dem"}, "packing": {"particles": 10},
            "element": {"type": "beam", "threshold": float("inf"), "theory": "timoshenko"},
            "loading": {"steps": 1, "max_strain": 1e-4}}
    scene = scene_from_dict(data)
    assert scene.element.theory == "pair" and scene.model.friction == 0.5
    assert json.loads(json.dumps(scene.to_dict()))["element"]["theory"] == "pair"
    with pytest.raises(SceneError, match="element.criterion"):
        load_scene(None, ["element.type=beam", "element.theory=pair",
                          "element.criterion=beam-particle"])


def needs_lammps():
    reason = lammps_bpm.unavailable()
    if reason:
        pytest.skip(reason)


def test_pair_bonds_in_lammps_are_ours():
    """The pair-wise network of a 30-disk packing in compression: LAMMPS bpm/rotational with
    k_b = 0 and the bonds' k_r, k_s (pair granular on, no bare contact closed) against our linear
    solve of the same bonds. Measured: bond forces within 8.9e-5 of the largest (the bonded
    variant: 1.3e-4), displacements within 2.0e-4, no bad row."""
    needs_lammps()
    scene = scene_from_dict({
        "lattice": {"nx": 40, "ny": 46}, "model": {"type": "cohesive-dem"},
        "element": {"type": "beam", "threshold": float("inf"), "poisson": 0.0},
        "packing": {"particles": 30},
        "loading": {"mode": "compression", "max_strain": 1e-4, "steps": 1}})
    model, grips = build_sample(scene, True)
    assert np.allclose(model.c4, model.c2) and model.network.attrs["contact_friction"] == 0.5
    strain = -1e-4
    cons = stabilise(model, grips, np.zeros((model.n_nodes, 3)), strain)
    eq = solve_linear(model, cons, np.zeros((model.n_nodes, 3)), LinearSystem(model, cons),
                      1e-12, model.unit_force() * abs(strain), 1000)
    ref = lammps_bpm.run_bpm(model, cons, tol=1e-7)
    print(f"LAMMPS: {ref.steps} steps, residual {ref.residual:.2e}, {ref.wall_time:.1f} s")
    assert eq.converged and ref.converged and ref.bad_rows == 0 and ref.closed_contacts == 0
    ours = model.end_forces(eq.u)
    assert np.abs(ref.end_force - ours).max() < 1e-4 * np.abs(ours).max()  # measured 8.9e-5
    assert np.abs(ref.u - eq.u).max() < 2.5e-4 * np.abs(eq.u).max()  # measured 2.0e-4


def column_packing(path):
    """Six disks in two columns, bonded but for the right column's middle disk, smaller by
    0.1 mm: 0.1 mm from its neighbours (a rattler), touched by the top one beyond a 2.5 %
    compression of the 4 mm span."""
    rows = ["id,x,y,r", "1,1,1,1", "2,3,1,1", "3,1,3,1", "4,3,3,0.9", "5,1,5,1", "6,3,5,1"]
    path.write_text("# box: 0 0 4 6\n" + "\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("strain, closed", [(0.01, False), (0.05, True)])
def test_a_bare_contact_that_closes_is_reported(tmp_path, strain, closed):
    needs_lammps()
    ds = run_scene(load_scene(None, [
        f"packing.file={column_packing(tmp_path / 'column.csv')}", "packing.lattice=fit",
        "model.type=cohesive-dem", "element.type=beam", "element.threshold=.inf",
        "loading.mode=compression", f"loading.max_strain={strain}", "loading.steps=1"]))
    assert int(ds.attrs["converged"]) == (0 if closed else 1)
    assert ("came into contact" in ds.attrs["status"] + ds.attrs["notes"]) == closed


@pytest.mark.parametrize("model_type", ["dem", "cohesive-dem"])
def test_lammps_on_two_mpi_processes_is_the_same_equilibrium(model_type):
    """solver.processes 2: the same input script run by mpirun -np 2 lmp (LAMMPS's domain
    split in two) comes to rest at the equilibrium the library reaches in this process, to
    the relaxation tolerance (not bit for bit: the sums run in another order). 30 disks,
    compression 1e-4: measured E equal to 1.1e-8 (bonded) and 1.9e-9 (pair-wise), the contact
    forces to 3.6e-8 and 4.1e-8 of the largest."""
    needs_lammps()
    base = ["lattice.nx=40", "lattice.ny=46", f"model.type={model_type}", "element.type=beam",
            "element.threshold=.inf", "element.poisson=0.0", "packing.particles=30",
            "loading.mode=compression", "loading.max_strain=1e-4", "loading.steps=1"]
    one = run_scene(load_scene(None, base))
    two = run_scene(load_scene(None, [*base, "solver.processes=2"]))
    assert int(one.attrs["converged"]) == int(two.attrs["converged"]) == 1
    assert float(two.young_modulus) == pytest.approx(float(one.young_modulus), rel=1e-6)
    f1, f2 = one.elastic_normal_force.values, two.elastic_normal_force.values
    assert np.abs(f2 - f1).max() < 1e-6 * np.abs(f1).max()


def test_processes_are_lammps_only():
    """A sweep's solver section is every point's: the LEM's points note the key unused."""
    ds = run_scene(load_scene(None, ["lattice.nx=6", "lattice.ny=6", "solver.processes=2",
                                     "loading.steps=2", "element.threshold=.inf"]))
    assert "solver.processes 2 unused" in ds.attrs["notes"]


def test_dormant_bonds_stay_out_of_lammps():
    """A particle held by one bond is pruned (grips.stabilise: its bond dormant, the particle
    held where it is). LAMMPS must not see that bond, or the held particle pulls its neighbour
    out of the equilibrium our model solves: on this packing (60^2, 40 disks, seed 2), where a
    dormant bond exists, the bonded DEM and the beam-particle model of the same active bonds
    agree to Pearson 0.9999999 (0.982 with the dormant bond given to LAMMPS)."""
    needs_lammps()
    from lem.studies.granular import pair_forces, pearson

    base = ["lattice.nx=60", "lattice.ny=60", "lattice.seed=2", "packing.seed=2",
            "packing.particles=40",
            "element.type=beam", "element.threshold=.inf", "element.poisson=0.0",
            "loading.mode=compression", "loading.max_strain=1e-4", "loading.steps=1"]
    scene = load_scene(None, [*base, "model.type=beam-particle"])
    model, grips = build_sample(scene, True)
    stabilise(model, grips, np.zeros((model.n_nodes, 3)), -1e-4)
    assert model.dormant.any()  # the case: a pruned bond
    ours = run_scene(scene)
    dem = run_scene(load_scene(None, [*base, "model.type=dem"]))
    assert "0 bad bond/local rows" in dem.attrs["notes"]
    assert pearson(pair_forces(ours), pair_forces(dem))[0] > 0.99999
