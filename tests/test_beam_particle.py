"""The beam-particle model (sec. 7, eq. 26-30) and its LAMMPS reference.

Independent checks: a pair of particles against the closed forms of eq. 27-29 (with eq. 29's
delta term of the corrected sign), eq. 30 and its load factor, a rigid rotation of any size,
a triangular packing of equal disks against the beam lattice (same network, same matrix), and
LAMMPS's bpm/rotational bonds with matched stiffnesses on a small packing.
"""

from __future__ import annotations

import numpy as np
import pytest

from lem import run_scene
from lem.drive.grips import stabilise
from lem.drive.sample import build_sample
from lem.elements import BeamModel
from lem.elements.beam import shear_parameter
from lem.geometry.bonds import bond_network
from lem.geometry.lattice import build_lattice
from lem.geometry.packing import Packing
from lem.reference import lammps_bpm
from lem.scene import SceneError, scene_from_dict
from lem.solve.equilibrium import solve_linear
from lem.solve.updates import LinearSystem

INF = float("inf")
E_B, RATIO, NU = 2.0, 0.3, 0.0  # the paper's b = 2: E_b / G_b = 2, nu_b = 0


def pair(length=2.0, linear=True, rotation_threshold=0.01, threshold=1.0):
    """Two particles of radius l/2 touching on the x axis, one bond."""
    spec = {"spacing": 0.5, "box_x": 2 * length, "box_y": length}
    packing = Packing(np.array([[0.5, 0.5], [0.5 + length, 0.5]]), np.full(2, length / 2),
                      spec, 0.0, "given", 0.0)
    net = bond_network(packing, 0.05)
    phi = shear_parameter(RATIO, NU, "timoshenko")
    return BeamModel(net, E_B, RATIO, phi, np.full(1, threshold), linear,
                     criterion="beam-particle", rotation_threshold=rotation_threshold)


def paper_forces(model, u, printed=False):
    """Eq. 27-29 at the paper's a, b, c of eq. 26, on particle i, in the bond frame (x along
    the bond), eq. 29 with '+ delta l^2 (psi_j - psi_i)' (docs/beam-particle.md)."""
    l = model.network.lengths[0]
    b = RATIO * l
    area, inertia = b * b, b ** 4 / 12
    shear_modulus = E_B / (2 * (1 + NU))
    from lem.elements.beam import cowper

    a_ = l / (E_B * area)
    b_ = l / (cowper(NU) * shear_modulus * area)  # Timoshenko's k_c, as the lattice's beams
    c_ = l ** 3 / (E_B * inertia)
    alpha, beta = 1 / a_, 1 / (b_ + c_ / 12)
    delta = beta * (b_ / c_ + 1 / 3)
    (uxi, uyi, pi), (uxj, uyj, pj) = u
    fx = alpha * (uxj - uxi)
    fy = beta * (uyj - uyi) - beta * l / 2 * (pi + pj)
    sign = -1.0 if printed else 1.0  # eq. 29 as printed: '- delta l^2 (psi_j - psi_i)'
    mz = beta * l / 2 * (uyj - uyi - l * pj) + sign * delta * l * l * (pj - pi)
    return np.array([fx, fy, mz])


@pytest.mark.parametrize("u", [
    [[0, 0, 0], [1e-3, 0, 0]],  # axial
    [[0, 0, 0], [0, 1e-3, 0]],  # shear (eq. 28)
    [[0, 0, 0], [0, 0, 1e-3]],  # bending (eq. 29)
    [[0, 0, 2e-3], [0, 0, -1e-3]],
    [[1e-3, -2e-3, 5e-4], [-1e-3, 1e-3, 2e-4]],
])
def test_pair_against_eq_27_29(u):
    model = pair()
    u = np.asarray(u, dtype=float)
    grad = np.zeros((2, 3))
    model.energy_gradient(u, grad)
    np.testing.assert_allclose(-grad[0], paper_forces(model, u), rtol=1e-12, atol=1e-15)


def test_printed_eq_29_sign_is_wrong():
    """Eq. 29 as printed, '- delta l^2 (psi_j - psi_i)': the moment on i of a pure end rotation
    of i would turn it further (a negative rotational stiffness, the energy unbounded below).
    The frame element restores it, and equals the corrected '+ delta l^2 (psi_j - psi_i)'."""
    model = pair()
    theta = 1e-3
    u = np.array([[0, 0, theta], [0, 0, 0]])
    grad = np.zeros((2, 3))
    model.energy_gradient(u, grad)
    corrected = paper_forces(model, u)[2]
    printed = paper_forces(model, u, printed=True)[2]
    assert -grad[0, 2] == pytest.approx(corrected)
    assert corrected * theta < 0 < printed * theta
    assert corrected == pytest.approx(-model.c4[0] * theta)  # M_i = c4 psi_i


def test_rigid_rotation_breaks_nothing():
    """The exact model: a rigid rotation of 1 rad stores no energy and leaves p = 0."""
    model = pair(linear=False)
    theta = 1.0
    c = np.cos(theta) - 1.0
    x = model.positions
    centre = x.mean(axis=0)
    d = x - centre
    u = np.column_stack([c * d[:, 0] - np.sin(theta) * d[:, 1],
                         np.sin(theta) * d[:, 0] + c * d[:, 1], np.full(2, theta)])
    grad = np.zeros((2, 3))
    assert abs(model.energy_gradient(u, grad)) < 1e-20
    assert np.abs(grad).max() < 1e-12
    assert model.failure_index(u)[0] < 1e-12


def test_eq_30_and_its_load_factor():
    """p = (N+ / F_c)^2 + max|psi| / psi_max; the load factor is the root of the quadratic;
    a compressed bond fails by rotation only."""
    model = pair(rotation_threshold=0.02, threshold=0.05)
    u = np.array([[0, 0, 0], [1e-3, 0, 4e-3]])
    f = model.forces(u)[0]
    psi = model.criterion.chord_rotations(model.forces(u))[0]
    assert psi == pytest.approx([0.0, 4e-3])
    p = (f[0] / 0.05) ** 2 + 4e-3 / 0.02
    assert model.failure_index(u)[0] == pytest.approx(p)
    lam = model.load_factors(u)[0]
    assert model.failure_index(lam * u)[0] == pytest.approx(1.0)
    squeezed = np.array([[0, 0, 0], [-1e-3, 0, 4e-3]])
    assert model.failure_index(squeezed)[0] == pytest.approx(4e-3 / 0.02)


def test_triangular_packing_is_the_beam_lattice():
    """Equal disks on the regular lattice's nodes, touching: the bonds are the lattice's
    elements and the stiffness is the beam lattice's, entry by entry."""
    nx = ny = 8
    lat = build_lattice(nx, ny, 1.0, 0.0, 0.0, (), 1)
    spec = {"spacing": 0.5, "box_x": nx + 1.0, "box_y": ny}
    packing = Packing(lat.positions.copy(), np.full(lat.n_nodes, 0.5), spec, 0.0, "given", 0.0)
    bonds = bond_network(packing, 0.05)
    assert bonds.n_elements == lat.n_elements
    phi = shear_parameter(RATIO, 0.2, "timoshenko")
    k_lat = BeamModel(lat, 1.0, RATIO, phi, np.full(lat.n_elements, INF), True).full_stiffness()
    k_bond = BeamModel(bonds, 1.0, RATIO, phi, np.full(bonds.n_elements, INF), True,
                       criterion="beam-particle", rotation_threshold=INF).full_stiffness()
    assert abs(k_lat - k_bond).max() < 1e-13 * abs(k_lat).max()


def beam_particle_scene(**extra):
    data = {"lattice": {"nx": 40, "ny": 46}, "model": {"type": "beam-particle"},
            "element": {"type": "beam", "threshold": INF, "poisson": 0.0},
            "packing": {"particles": 30},
            "loading": {"mode": "compression", "max_strain": 1e-4, "steps": 1},
            "solver": {"method": "linear"}}
    for section, keys in extra.items():
        data.setdefault(section, {}).update(keys)
    return scene_from_dict(data)


def test_result_contacts_line_up_with_the_lem():
    """The beam-particle run's contacts are its bonds, in the LEM's contact layout; on the same
    packing most LEM contacts are bonds too (same particle pairs)."""
    bp = run_scene(beam_particle_scene())
    assert bp.sizes["contact"] == bp.attrs["bonds"] == bp.sizes["element"]
    assert np.all(bp.particle_i < bp.particle_j)
    assert np.all(bp.contact_length > 0)
    assert float(bp.young_modulus) > 0
    lem = run_scene(scene_from_dict({"lattice": {"nx": 40, "ny": 46},
                                     "element": {"threshold": INF},
                                     "packing": {"particles": 30},
                                     "matrix": {"fraction": 0.1},
                                     "loading": {"mode": "compression", "max_strain": 1e-4,
                                                 "steps": 1}, "solver": {"method": "linear"}}))
    pairs = lambda ds: set(zip(ds.particle_i.values.tolist(), ds.particle_j.values.tolist()))  # noqa: E731
    common = pairs(bp) & pairs(lem)
    assert len(common) > 0.7 * len(pairs(bp))


def test_beam_particle_keys_checked():
    with pytest.raises(SceneError, match=r"model\.type"):
        scene_from_dict({"model": {"type": "beam-particle"}, "packing": {"particles": 5}})
    with pytest.raises(SceneError, match=r"model\.type"):
        scene_from_dict({"model": {"type": "beam-particle"}, "element": {"type": "beam"}})
    with pytest.raises(SceneError, match=r"element\.rotation_threshold"):
        scene_from_dict({"element": {"rotation_threshold": 0.1}})


def test_against_lammps_bpm():
    """The beam-particle network of a 30-disk packing in compression: LAMMPS bpm/rotational
    (matched k_r, k_s, k_b per bond, damped dynamics to rest) against our linear solve. Measured:
    bond forces within 1.3e-4 of the largest, displacements within 2e-4, no bad bond/local row."""
    reason = lammps_bpm.unavailable()
    if reason:
        pytest.skip(reason)
    scene = beam_particle_scene()
    model, grips = build_sample(scene, True)
    strain = -1e-4
    cons = stabilise(model, grips, np.zeros((model.n_nodes, 3)), strain)
    eq = solve_linear(model, cons, np.zeros((model.n_nodes, 3)), LinearSystem(model, cons),
                      1e-12, model.unit_force() * abs(strain), 1000)
    assert eq.converged
    ref = lammps_bpm.run_bpm(model, cons, tol=1e-7)
    print(f"LAMMPS: {ref.steps} steps, residual {ref.residual:.2e}, {ref.wall_time:.1f} s, "
          f"{ref.bad_rows} bad bond/local rows")
    assert ref.converged and ref.bad_rows == 0
    ours = model.end_forces(eq.u)
    scale = np.abs(ours).max()
    assert np.abs(ref.end_force - ours).max() < 5e-4 * scale
    assert np.abs(ref.u - eq.u).max() < 1e-3 * np.abs(eq.u).max()
