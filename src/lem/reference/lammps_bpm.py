"""The cohesive DEM reference: the beam-particle network solved by LAMMPS (BPM package).

Each bond of a beam-particle network (geometry/bonds.py) becomes a LAMMPS ``bpm/rotational``
bond with the stiffnesses that make it the same Timoshenko beam for small displacements
(derived in docs/beam-particle.md and checked on a pair of particles):

    k_r = E_b A / l,   k_s = 12 E_b I / (l^3 (1 + Phi)) = 2 (c4 + c2) / l^2,   k_b = E_b I / l,

one bond type per bond (LAMMPS stores the coefficients per type), ``smooth no`` and ``break no``
(no force scaling near a threshold). The particles are ``bpm/sphere`` discs of unit mass; the
grips hold the constrained dofs by zero force and zero velocity; the sample relaxes by damped
dynamics (``fix viscous`` on the velocities and ``fix viscous/sphere`` on the spins, at the
same rate: without the second the rotations ring for millions of steps) in chunks until the largest free force and torque
are below ``tol`` of the typical bond force, or the step budget is spent (then ``converged`` is
False and says so). Known traps, handled here: the bonds' reference state is stored at the
first run, so the data file is read and ``run 0`` done *before* the grips move; ``compute
bond/local`` rows are matched to bonds by their atom ids, de-duplicated and checked against
the forces recomputed from the final state by our own element, and rows that disagree are
counted (``bad_rows``), never used silently.

LAMMPS comes from the PyPI ``lammps`` wheel with the ``mpich`` wheel's MPI library, loaded from
the environment's ``lib`` folder before ``lammps`` is imported.
"""

from __future__ import annotations

import ctypes
import glob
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


@dataclass(frozen=True)
class BPMResult:
    u: np.ndarray  # (P, 3): displacement and rotation of every particle
    end_force: np.ndarray  # (M, 2): force each bond exerts on its node i (bond/local, checked)
    converged: bool
    residual: float  # largest free force (torques over the mean bond length) / force scale
    steps: int
    bad_rows: int  # bond/local rows that disagreed with the recomputed bond force
    wall_time: float


def bond_coefficients(model) -> np.ndarray:
    """(M, 3): k_r, k_s, k_b of every bond, from the model's frame-element stiffnesses."""
    length = model.network.lengths
    c4, c2 = model.c4, model.c2
    return np.column_stack([model.axial_stiffness, 2.0 * (c4 + c2) / length ** 2,
                            0.5 * (c4 - c2)])


def _data_file(path: Path, network, coef: np.ndarray) -> None:
    pos, r = network.positions, network.particles["radius"]
    lo, hi = pos.min(axis=0) - 4 * r.max(), pos.max(axis=0) + 4 * r.max()
    lines = ["lem beam-particle network", "", f"{len(pos)} atoms", "1 atom types",
             f"{network.n_elements} bonds", f"{network.n_elements} bond types", "",
             f"{lo[0]:.17g} {hi[0]:.17g} xlo xhi", f"{lo[1]:.17g} {hi[1]:.17g} ylo yhi",
             "-0.5 0.5 zlo zhi", "", "Atoms # bpm/sphere", ""]
    for k, (x, y) in enumerate(pos):
        d = 2.0 * r[k]
        lines.append(f"{k + 1} 1 1 {d:.17g} {4.0 / (np.pi * d * d):.17g} {x:.17g} {y:.17g} 0")
    lines += ["", "Bonds", ""]
    for b, (i, j) in enumerate(zip(network.node_i, network.node_j)):
        lines.append(f"{b + 1} {b + 1} {i + 1} {j + 1}")
    path.write_text("\n".join(lines) + "\n")


def run_bpm(model, constraints, tol: float = 1e-6, chunk: int = 20000,
            max_steps: int = 2_000_000) -> BPMResult:
    """Equilibrium of ``model`` (a beam-particle model) under ``constraints`` (the grips at
    their imposed displacement) by LAMMPS damped dynamics."""
    from lammps import LMP_STYLE_LOCAL, LMP_TYPE_ARRAY

    start = time.perf_counter()
    net = model.network
    n = net.n_nodes
    coef = bond_coefficients(model)
    fixed = constraints.fixed.reshape(n, 3).copy()
    target = constraints.values.reshape(n, 3)
    if np.any(target[fixed[:, 2], 2] != 0):
        raise ValueError("the LAMMPS reference takes frictionless grips (no imposed rotation)")
    # rotations held at zero pin rigid modes (grips.stabilise); a zero-energy mode does not move
    # under damped dynamics from rest, so LAMMPS needs no pin for them
    fixed[:, 2] = False
    lmp = _load()
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "bonds.data"
        _data_file(data, net, coef)
        k_node = np.bincount(net.node_i, coef[:, 0] + coef[:, 1], n) + np.bincount(
            net.node_j, coef[:, 0] + coef[:, 1], n)
        r = net.particles["radius"]
        k_rot = np.bincount(net.node_i, model.c4, n) + np.bincount(net.node_j,
                                                                         model.c4, n)
        inertia = 0.5 * r ** 2
        dt = 0.1 * min(1.0 / np.sqrt(k_node.max()), np.sqrt((inertia / np.maximum(
            k_rot, 1e-300)).min()))
        gamma = 2.0 * np.sqrt(np.median(k_node)) / np.sqrt(n)  # about the slow modes
        lmp.commands_string(f"""
units lj
dimension 2
boundary f f p
atom_style bpm/sphere
newton on off
comm_modify vel yes
read_data {data}
bond_style bpm/rotational smooth no break no
special_bonds lj 0 1 1 coul 1 1 1
pair_style zero {2.5 * r.max():.17g} nocoeff
pair_coeff * *
neighbor {r.max():.17g} bin
timestep {dt:.17g}
fix integrate all nve/bpm/sphere disc
fix damp all viscous {gamma:.17g}
fix spin all viscous/sphere {gamma * np.median(inertia):.17g}
""")
        lmp.commands_list([f"bond_coeff {b + 1} {kr:.17g} {ks:.17g} 0 {kb:.17g} 1 1 1 1 0 0 0 0"
                           for b, (kr, ks, kb) in enumerate(coef)])
        for c, name in ((0, "hx"), (1, "hy")):
            ids = np.flatnonzero(fixed[:, c]) + 1
            if ids.size:
                lmp.command(f"group {name} id " + " ".join(map(str, ids)))
                args = "0.0 NULL NULL" if c == 0 else "NULL 0.0 NULL"
                lmp.command(f"fix hold_{name} {name} setforce {args}")
        lmp.command("run 0")  # the bonds store their reference state here
        x = lmp.numpy.extract_atom("x")
        ids = lmp.numpy.extract_atom("id")
        order = np.argsort(ids[:n])
        x_ref = x[order, :2].copy()
        for c in range(2):
            rows = order[np.flatnonzero(fixed[:, c])]
            x[rows, c] = x_ref[np.flatnonzero(fixed[:, c]), c] + target[fixed[:, c], c]
        lmp.command("compute bl all bond/local b5 b6")
        lmp.command("compute pl all property/local batom1 batom2")
        force_scale = float(np.median(coef[:, 0]) * net.spacing) * max(
            np.abs(target[fixed]).max() / net.spacing, 1e-300)
        free = ~fixed
        steps, residual = 0, np.inf
        while steps < max_steps:
            lmp.command(f"run {chunk}")
            steps += chunk
            ids = lmp.numpy.extract_atom("id")[:n]
            order = np.argsort(ids)
            f = lmp.numpy.extract_atom("f")[order, :2]
            t = lmp.numpy.extract_atom("torque")[order, 2] / net.spacing
            g = np.column_stack([f, t])
            residual = float(np.abs(g[free]).max() / force_scale)
            if residual <= tol:
                break
        x = lmp.numpy.extract_atom("x")[order, :2]
        q = lmp.numpy.extract_atom("quat")[order]
        u = np.column_stack([x - x_ref, 2.0 * np.arctan2(q[:, 3], q[:, 0])])
        rows = np.array(lmp.numpy.extract_compute("bl", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY))
        atoms = np.array(lmp.numpy.extract_compute("pl", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY))
    lmp.close()
    end_force, bad = _match_rows(model, u, rows.reshape(-1, 2), atoms.reshape(-1, 2))
    return BPMResult(u, end_force, residual <= tol, residual, steps, bad,
                     time.perf_counter() - start)


def _match_rows(model, u, rows, atoms):
    """Bond/local rows (force on atom batom1) by bond: de-duplicated by atom ids and checked
    against our element's force at LAMMPS's final state (small displacements: the two agree to
    second order); a row off by more than 1e-3 of the largest bond force is a bad row."""
    net = model.network
    ours = model.end_forces(u)
    index = {(int(i), int(j)): e for e, (i, j) in enumerate(zip(net.node_i, net.node_j))}
    out = np.full((net.n_elements, 2), np.nan)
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
