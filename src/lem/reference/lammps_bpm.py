"""The DEM references: the beam-particle network solved by LAMMPS (BPM package), bonded-particle
(``model.type: dem``) or pair-wise cohesive (``cohesive-dem``).

Each bond of a beam-particle network (geometry/bonds.py) becomes a LAMMPS ``bpm/rotational``
bond with the stiffnesses that make it the same Timoshenko beam for small displacements
(derived in docs/beam-particle.md and checked on a pair of particles):

    k_r = E_b A / l,   k_s = 12 E_b I / (l^3 (1 + Phi)) = 2 (c4 + c2) / l^2,   k_b = E_b I / l,

one bond type per bond (LAMMPS stores the coefficients per type), ``smooth no`` and ``break no``
(no force scaling near a threshold). Pair-wise bonds (``element.theory: pair``, c4 = c2) map to
``k_b = 0``: bpm/rotational's shear term alone, ``F_s = k_s r gamma`` with its torque at the
bond's midpoint, is the tangential spring of the contact (docs/beam-particle.md). The
cohesive DEM adds ``pair granular`` between particles that touch without a bond (Hooke normal
and linear-history tangential springs of the bonds' median stiffnesses, Coulomb friction
``model.friction``; ``special_bonds lj 0`` keeps it off bonded pairs). Such a contact's force
is LAMMPS's alone, not in our element's gradient: a state with any closed is reported as not
converged, never returned as the bonds' equilibrium.

The particles are ``bpm/sphere`` discs of unit mass; the grips hold the constrained dofs by
zero force and zero velocity; only the active bonds are written (a dormant one carries nothing
in our model); the sample relaxes by damped dynamics (``fix viscous`` on the velocities and
``fix viscous/sphere`` on the spins, at the same rate: without the second the rotations ring
for millions of steps) in chunks until the largest free force and torque are below ``tol`` of
the typical bond force, or the step budget is spent (then ``converged`` is False and says so).
Known traps, handled here: the bonds' reference state is stored at the first run, so the data
file is read and ``run 0`` done *before* the grips move; ``compute bond/local`` rows are matched
to bonds by their atom ids, de-duplicated and checked against the forces recomputed from the
final state by our own element, and rows that disagree are
counted (``bad_rows``), never used silently.

LAMMPS comes from the PyPI ``lammps`` wheel with the ``mpich`` wheel's MPI library, loaded from
the environment's ``lib`` folder before ``lammps`` is imported.
"""

from __future__ import annotations

import ctypes
import glob
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def unavailable() -> str | None:
    """Why LAMMPS cannot run here (None: it can)."""
    try:
        _load().close()
    except Exception as exc:  # noqa: BLE001 (any failure to load is the reason)
        return (f"LAMMPS is not usable here ({type(exc).__name__}: {exc}); install it with the "
                "project's extras: pip install -e '.[workflow]' or '.[test]' (lammps, mpich)")
    return None


def _load():
    libs = sorted(glob.glob(str(Path(sys.prefix) / "lib" / "libmpi.so.12*")))
    if libs:
        ctypes.CDLL(libs[0], mode=ctypes.RTLD_GLOBAL)
    import lammps

    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    if "BPM" not in lmp.installed_packages:
        lmp.close()
        raise RuntimeError("this LAMMPS has no BPM package")
    return lmp


TOL_FLOOR = 1e-7  # damped dynamics stalls near 5e-8 at strain 1e-4 (acos of the bond angle)
# pair-wise bonds (k_b = 0) stall higher, at 2-4e-7 on two of six 40-disk packings (seeds 4,
# 6 of the dem_variants sweep): their bond forces agree with our linear solve to 4.5e-4 and
# 9e-5 of the largest at 1e-6 as at 3e-7, so 1e-6 costs no accuracy the comparison can see
TOL_FLOOR_PAIR = 1e-6


def tol_floor(model) -> float:
    """The residual damped dynamics reaches on this network (TOL_FLOOR, TOL_FLOOR_PAIR)."""
    return TOL_FLOOR_PAIR if np.allclose(model.c4, model.c2) else TOL_FLOOR


@dataclass(frozen=True)
class BPMResult:
    u: np.ndarray  # (P, 3): displacement and rotation of every particle
    end_force: np.ndarray  # (M, 2): force each bond exerts on its node i (bond/local, checked)
    converged: bool
    residual: float  # largest free force (torques over the mean bond length) / force scale
    steps: int
    closed_contacts: int  # unbonded pairs in contact at the end (cohesive DEM)
    bad_rows: int  # bond/local rows that disagreed with the recomputed bond force
    wall_time: float


def bond_coefficients(model) -> np.ndarray:
    """(M, 3): k_r, k_s, k_b of every bond, from the model's frame-element stiffnesses."""
    length = model.network.lengths
    c4, c2 = model.c4, model.c2
    return np.column_stack([model.axial_stiffness, 2.0 * (c4 + c2) / length ** 2,
                            0.5 * (c4 - c2)])


def _data_file(path: Path, network, coef: np.ndarray, active: np.ndarray) -> None:
    """The particles and the ``active`` bonds (bond type = element + 1): a dormant bond (one
    the pruning of grips.stabilise left a dangling particle on, held where it is) carries no
    force in our model and must not in LAMMPS, where it would pull the held particle's
    neighbour."""
    pos, r = network.positions, network.particles["radius"]
    lo, hi = pos.min(axis=0) - 4 * r.max(), pos.max(axis=0) + 4 * r.max()
    lines = ["lem beam-particle network", "", f"{len(pos)} atoms", "1 atom types",
             f"{int(active.sum())} bonds", f"{network.n_elements} bond types", "",
             f"{lo[0]:.17g} {hi[0]:.17g} xlo xhi", f"{lo[1]:.17g} {hi[1]:.17g} ylo yhi",
             "-0.5 0.5 zlo zhi", "", "Atoms # bpm/sphere", ""]
    for k, (x, y) in enumerate(pos):
        d = 2.0 * r[k]
        lines.append(f"{k + 1} 1 1 {d:.17g} {4.0 / (np.pi * d * d):.17g} {x:.17g} {y:.17g} 0")
    lines += ["", "Bonds", ""]
    for k, b in enumerate(np.flatnonzero(active)):
        lines.append(f"{k + 1} {b + 1} {network.node_i[b] + 1} {network.node_j[b] + 1}")
    path.write_text("\n".join(lines) + "\n")


def closed_contacts(network, u: np.ndarray) -> int:
    """Particle pairs without a bond whose disks overlap in the state ``u``."""
    from scipy.spatial import cKDTree

    x, r = network.positions + u[:, :2], network.particles["radius"]
    pairs = cKDTree(x).query_pairs(2.0 * r.max(), output_type="ndarray")
    if not len(pairs):
        return 0
    i, j = pairs[:, 0], pairs[:, 1]
    touching = np.linalg.norm(x[j] - x[i], axis=1) < r[i] + r[j]
    bonded = set(zip(network.node_i.tolist(), network.node_j.tolist()))
    return int(sum((a, b) not in bonded and (b, a) not in bonded
                   for a, b in zip(i[touching].tolist(), j[touching].tolist())))


def contact_law(coef: np.ndarray, friction: float) -> str:
    """``pair_coeff`` of the bare contacts: Hooke normal and linear-history tangential springs
    of the bonds' median k_r and k_s, Coulomb friction ``friction``, no damping of their own
    (the global viscous fixes bring the sample to rest)."""
    k_n, k_t = float(np.median(coef[:, 0])), float(np.median(coef[:, 1]))
    return (f"pair_coeff * * hooke {k_n:.17g} 0.0 tangential linear_history {k_t:.17g} 0.0 "
            f"{friction:.17g} damping mass_velocity")


def run_bpm(model, constraints, tol: float = 1e-6, chunk: int = 20000,
            max_steps: int = 2_000_000, processes: int = 1) -> BPMResult:
    """Equilibrium of ``model`` (a beam-particle model) under ``constraints`` (the grips at
    their imposed displacement) by LAMMPS damped dynamics; bare contacts where the network
    carries a ``contact_friction`` (the cohesive DEM). One input script (``bpm_script``) run
    by the library in this process (``processes`` 1) or by ``mpirun -np processes lmp`` (LAMMPS's
    own MPI: its domain split over the processes); the state is read back from its dumps."""
    start = time.perf_counter()
    net = model.network
    n = net.n_nodes
    fixed = constraints.fixed.reshape(n, 3).copy()
    target = constraints.values.reshape(n, 3)
    if np.any(target[fixed[:, 2], 2] != 0):
        raise ValueError("the LAMMPS reference takes frictionless grips (no imposed rotation)")
    # rotations held at zero pin rigid modes (grips.stabilise); a zero-energy mode does not move
    # under damped dynamics from rest, so LAMMPS needs no pin for them
    fixed[:, 2] = False
    force_scale = float(np.median(model.axial_stiffness) * net.spacing) * max(
        np.abs(target[fixed]).max() / net.spacing, 1e-300)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        _data_file(tmp / "bonds.data", net, bond_coefficients(model), model.active)
        script = tmp / "in.lem"
        script.write_text(bpm_script(model, fixed, target, tmp, tol, force_scale, chunk,
                                     max_steps))
        if processes == 1:
            lmp = _load()
            try:
                lmp.file(str(script))
            finally:
                lmp.close()
        else:
            _mpirun(script, processes)
        steps = int(float((tmp / "status.txt").read_text().split()[0]))
        atoms = np.loadtxt(tmp / "atoms.dump", skiprows=9, ndmin=2)
        bonds = np.loadtxt(tmp / "bonds.dump", skiprows=9, ndmin=2)
    atoms = atoms[np.argsort(atoms[:, 0])]
    u = np.column_stack([atoms[:, 1:3] - net.positions,
                         2.0 * np.arctan2(atoms[:, 4], atoms[:, 3])])  # about z
    g = np.column_stack([atoms[:, 5:7], atoms[:, 7] / net.spacing])
    residual = float(np.abs(g[~fixed]).max() / force_scale)
    end_force, bad = _match_rows(model, u, bonds[:, 2:4], bonds[:, 0:2])
    closed = closed_contacts(net, u) if "contact_friction" in net.attrs else 0
    return BPMResult(u, end_force, residual <= tol and not closed, residual, steps, closed,
                     bad, time.perf_counter() - start)


def bpm_script(model, fixed, target, folder: Path, tol: float, force_scale: float,
               chunk: int, max_steps: int) -> str:
    """The LAMMPS input: the bonds (one type each), the grips held by ``fix setforce`` and moved
    only after ``run 0`` has stored the bonds' reference state, damped dynamics in chunks until
    the largest free force (torques over the mean bond length) is below ``tol`` of
    ``force_scale`` or ``max_steps`` are spent, then the state dumped (atoms by id; bond/local
    rows with their atom ids)."""
    net = model.network
    n = net.n_nodes
    coef = bond_coefficients(model)
    k_node = np.bincount(net.node_i, coef[:, 0] + coef[:, 1], n) + np.bincount(
        net.node_j, coef[:, 0] + coef[:, 1], n)
    r = net.particles["radius"]
    k_rot = np.bincount(net.node_i, model.c4, n) + np.bincount(net.node_j, model.c4, n)
    inertia = 0.5 * r ** 2
    dt = 0.1 * min(1.0 / np.sqrt(k_node.max()), np.sqrt((inertia / np.maximum(
        k_rot, 1e-300)).min()))
    gamma = 2.0 * np.sqrt(np.median(k_node)) / np.sqrt(n)  # about the slow modes
    friction = net.attrs.get("contact_friction")
    pairs = (f"pair_style zero {2.5 * r.max():.17g} nocoeff\npair_coeff * *"
             if friction is None else "pair_style granular\n" + contact_law(coef, friction))
    lines = [
        "units lj", "dimension 2", "boundary f f p", "atom_style bpm/sphere", "newton on off",
        "comm_modify vel yes", f"read_data {folder / 'bonds.data'}",
        "bond_style bpm/rotational smooth no break no", "special_bonds lj 0 1 1 coul 1 1 1",
        pairs, f"neighbor {r.max():.17g} bin", f"timestep {dt:.17g}",
        "fix integrate all nve/bpm/sphere disc", f"fix damp all viscous {gamma:.17g}",
        f"fix spin all viscous/sphere {gamma * np.median(inertia):.17g}"]
    lines += [f"bond_coeff {b + 1} {kr:.17g} {ks:.17g} 0 {kb:.17g} 1 1 1 1 0 0 0 0"
              for b, (kr, ks, kb) in enumerate(coef)]
    for c, name in ((0, "hx"), (1, "hy")):
        ids = np.flatnonzero(fixed[:, c]) + 1
        if ids.size:
            lines.append(f"group {name} id " + " ".join(map(str, ids)))
            lines.append(f"fix hold_{name} {name} setforce "
                         + ("0.0 NULL NULL" if c == 0 else "NULL 0.0 NULL"))
    lines.append("run 0")  # the bonds store their reference state here
    for node, c in zip(*np.nonzero(fixed[:, :2] & (target[:, :2] != 0))):
        value = net.positions[node, c] + target[node, c]
        lines.append(f"set atom {node + 1} {'xy'[c]} {value:.17g}")
    chunks = max(1, -(-max_steps // chunk))
    lines += [
        "compute torque all property/atom tqz", "variable afx atom abs(fx)",
        "variable afy atom abs(fy)", "variable atq atom abs(c_torque)",
        "compute fmax all reduce max v_afx v_afy v_atq",
        # max(a, b) = (a + b + |a - b|) / 2: max() is a vector function in LAMMPS formulas
        "variable fxy equal 0.5*(c_fmax[1]+c_fmax[2]+abs(c_fmax[1]-c_fmax[2]))",
        f"variable tq equal c_fmax[3]/{net.spacing:.17g}",
        f"variable residual equal 0.5*(v_fxy+v_tq+abs(v_fxy-v_tq))/{force_scale:.17g}",
        "thermo_style custom step v_residual", f"thermo {chunk}",
        f"variable chunk loop {chunks}", "label relax", f"run {chunk}",
        f'if "${{residual}} <= {tol:.17g}" then "jump SELF rested"', "next chunk",
        "jump SELF relax", "label rested", "variable steps equal step",
        f'print "${{steps}}" file {folder / "status.txt"}',
        "compute bl all bond/local b5 b6", "compute pl all property/local batom1 batom2",
        "compute quat all property/atom quatw quatk",
        f"dump atoms all custom 1 {folder / 'atoms.dump'} id x y c_quat[1] c_quat[2] fx fy "
        "tqz", "dump_modify atoms sort id format float %.17g",
        f"dump bonds all local 1 {folder / 'bonds.dump'} c_pl[1] c_pl[2] c_bl[1] c_bl[2]",
        "dump_modify bonds format float %.17g", "run 0"]
    return "\n".join(lines) + "\n"


def _mpirun(script: Path, processes: int) -> None:
    """``mpirun -np processes lmp -in script`` from this environment's bin folder."""
    folder = Path(sys.prefix) / "bin"
    mpirun, lmp = folder / "mpirun", folder / "lmp"
    for tool in (mpirun, lmp):
        if not tool.is_file():
            raise RuntimeError(f"{tool} not found: LAMMPS on MPI needs the project's extras "
                               "(pip install -e '.[workflow]': lammps, mpich)")
    done = subprocess.run([str(mpirun), "-np", str(processes), str(lmp), "-in", str(script),
                           "-log", "none", "-screen", "none", "-nocite"],
                          capture_output=True, text=True, cwd=script.parent)
    if done.returncode:
        raise RuntimeError(f"mpirun -np {processes} lmp failed ({done.returncode}): "
                           f"{(done.stdout + done.stderr)[-2000:]}")


def _match_rows(model, u, rows, atoms):
    """Bond/local rows (force on atom batom1) by bond: de-duplicated by atom ids and checked
    against our element's force at LAMMPS's final state (small displacements: the two agree to
    second order); a row off by more than 1e-3 of the largest bond force is a bad row."""
    net = model.network
    ours = model.end_forces(u)
    index = {(int(i), int(j)): e for e, (i, j) in enumerate(zip(net.node_i, net.node_j))}
    out = np.full((net.n_elements, 2), np.nan)
    out[~model.active] = 0.0  # not in LAMMPS: no force, as in our model
    scale = np.abs(ours).max() if ours.size else 1.0
    bad = 0
    for (a, b), f in zip(atoms.astype(np.int64) - 1, rows):
        if (a, b) in index:
            e, sign = index[(a, b)], 1.0
        elif (b, a) in index:
            e, sign = index[(b, a)], -1.0
        else:
            bad += 1
            continue
        value = sign * f
        if np.abs(value - ours[e]).max() > 1e-3 * scale:
            bad += 1
            continue
        out[e] = value
    return out, bad
