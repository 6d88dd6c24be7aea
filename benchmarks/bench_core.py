"""Core benchmarks: kernel throughput against memory bandwidth, the linear path on
a ~1M-element lattice, NCG against LAMMPS ``minimize cg``, first-call compile time, and the cost
of one equilibrium against N for every method with its fitted scaling exponent.

    python benchmarks/bench_core.py [--quick] [--out docs/benchmarks.md]

Medians of repeated runs, all measured side by side in one process run. LAMMPS (PyPI ``lammps``
with the ``mpich`` wheel; ``pip install -e '.[bench]'``) runs in a subprocess with the wheel's
library folder on ``LD_LIBRARY_PATH``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

from lem import load_scene, simulate
from lem.drive.grips import make_grips
from lem.elements import SpringModel
from lem.geometry.lattice import build_lattice
from lem.solve.constraints import Constraints
from lem.solve.dynamic import solve_dynamic
from lem.solve.equilibrium import solve_cg, solve_linear
from lem.solve.factor import StiffnessCache
from lem.solve.updates import LinearSystem

ROOT = Path(__file__).resolve().parents[1]


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def bandwidth(repeats):
    """Memory bandwidth of ``c = a + b`` on 200 MB arrays (read 2, write 1), GB/s."""
    n = 25_000_000
    a, b, c = np.ones(n), np.ones(n), np.empty(n)
    t = median_time(lambda: np.add(a, b, out=c), repeats)
    return 3 * 8 * n / t / 1e9


def spring_model(n, alpha=0.0, linear=False):
    net = build_lattice(n, n, 1.0, alpha, 0.0, (), 1)
    m = net.n_elements
    return SpringModel(net, np.ones(m), np.full(m, np.inf), linear=linear)


def kernel_throughput(n, repeats):
    model = spring_model(n)
    u = 1e-3 * np.random.default_rng(0).standard_normal(model.positions.shape)
    g = np.empty_like(u)
    model.energy_gradient(u, g)
    n_el = model.network.n_elements
    t = median_time(lambda: model.energy_gradient(u, g), repeats)
    n_nodes = model.positions.shape[0]
    # bytes that must cross memory once per call: stiffness and two end nodes (24 B/element),
    # positions and u read (32 B/node), gradient zeroed and accumulated (2 x 16 B/node)
    bytes_moved = 24 * n_el + 32 * n_nodes + 32 * n_nodes
    return n_el, t, bytes_moved


def linear_path(n, repeats):
    scene = load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "element.threshold=.inf",
                              "loading.steps=1", "loading.max_strain=1.0e-3",
                              "solver.method=linear"])
    runs = []
    for _ in range(repeats):
        t = time.perf_counter()
        run = simulate(scene)
        runs.append((time.perf_counter() - t, run))
    wall = statistics.median(r[0] for r in runs)
    run = runs[0][1]
    assert all(run.history.converged)
    return run.network.n_elements, wall, run.history.residual[-1]


def cg_state(n, strain, linear=False):
    """Regular lattice, frictionless grips, top row displaced: the LAMMPS comparison scene."""
    model = spring_model(n, linear=linear)
    grips = make_grips(model, "y", "frictionless")
    c = grips.constraints
    constraints = Constraints(c.fixed, c.template, strain)
    u0 = np.zeros_like(model.positions)
    u0.reshape(-1)[c.fixed] = constraints.values[c.fixed]
    return model, constraints, u0


def ours_cg(n, strain, tol, precondition, repeats):
    model, constraints, u0 = cg_state(n, strain)
    force_scale = 1.0 * 1.0 * strain
    times, eq = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        cache = StiffnessCache(model, constraints) if precondition else None
        eq = solve_cg(model, constraints, u0, cache, tol, force_scale, 200000)
        times.append(time.perf_counter() - t)
    assert eq.converged, eq.message
    gfree = eq.grad.reshape(-1)[~constraints.fixed]
    return (statistics.median(times), eq.iterations, float(np.abs(gfree).max()),
            float(np.linalg.norm(gfree)))


LAMMPS_SCRIPT = """
import sys, time, numpy as np
from lammps import lammps
data, ftol, ny, nx = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
cmds = '''
units lj
dimension 2
boundary f f p
atom_style bond
read_data {data}
mass 1 1.0
bond_style harmonic
bond_coeff 1 0.5 1.0
pair_style zero 0.5 nocoeff
pair_coeff * *
neighbor 0.1 bin
neigh_modify every 1000000 delay 1000000 check no
group bottom type 2
group top type 3
group pin type 4
fix b bottom setforce NULL 0.0 0.0
fix t top setforce NULL 0.0 0.0
fix p pin setforce 0.0 0.0 0.0
fix e all enforce2d
min_style cg
min_modify line quadratic norm inf
thermo_modify norm no
'''.format(data=data)
lmp.commands_string(cmds)
t = time.perf_counter()
lmp.command(f"minimize 0.0 {ftol} 10000000 100000000")
wall = time.perf_counter() - t
its = lmp.extract_global("niter") if hasattr(lmp, "extract_global") else -1
f = np.array(lmp.numpy.extract_atom("f"))[:, :2]
print(wall, lmp.get_thermo("step"), float(np.abs(f).max()), float(np.linalg.norm(f)))
"""


def write_lammps_data(path, model, constraints):
    """Atoms typed 1 free, 2 bottom grip, 3 top grip, 4 pinned bottom node; bonds = elements."""
    lat = model.network
    fixed = constraints.fixed.reshape(-1, 2)
    u = constraints.values.reshape(-1, 2)
    typ = np.ones(lat.n_nodes, dtype=int)
    y = lat.positions[:, 1]
    typ[fixed[:, 1] & (y < y.mean())] = 2
    typ[fixed[:, 1] & (y > y.mean())] = 3
    typ[fixed[:, 0] & fixed[:, 1] & (y < y.mean())] = 4
    pos = lat.positions + np.where(fixed, u, 0.0)
    i, j = lat.node_i, lat.node_j
    lo, hi = pos.min(axis=0) - 5.0, pos.max(axis=0) + 5.0
    with open(path, "w") as fh:
        fh.write(f"lem lattice\n\n{lat.n_nodes} atoms\n{i.size} bonds\n4 atom types\n"
                 f"1 bond types\n\n{lo[0]} {hi[0]} xlo xhi\n{lo[1]} {hi[1]} ylo yhi\n"
                 f"-0.5 0.5 zlo zhi\n\nMasses\n\n1 1\n2 1\n3 1\n4 1\n\nAtoms # bond\n\n")
        for a in range(lat.n_nodes):
            fh.write(f"{a + 1} 1 {typ[a]} {pos[a, 0]:.17g} {pos[a, 1]:.17g} 0\n")
        fh.write("\nBonds\n\n")
        for b in range(i.size):
            fh.write(f"{b + 1} 1 {i[b] + 1} {j[b] + 1}\n")


def lammps_env():
    """The LAMMPS subprocess's environment: the wheel's MPI beside it, one thread."""
    libdir = Path(sys.prefix) / "lib"
    return dict(os.environ, LD_LIBRARY_PATH=f"{libdir}:{os.environ.get('LD_LIBRARY_PATH', '')}",
                OMP_NUM_THREADS="1")


def lammps_files(tmp, model, constraints):
    """The lattice's LAMMPS data file and the minimisation script, written into ``tmp``."""
    data, script = tmp / "lattice.data", tmp / "run.py"
    write_lammps_data(data, model, constraints)
    script.write_text(LAMMPS_SCRIPT)
    return data, script


def lammps_cg(n, strain, ftol):
    model, constraints, _ = cg_state(n, strain)
    env = lammps_env()
    with tempfile.TemporaryDirectory() as tmp:
        data, script = lammps_files(Path(tmp), model, constraints)
        out = subprocess.run([sys.executable, str(script), str(data), repr(ftol), str(n),
                              str(n)], capture_output=True, text=True, env=env, check=True)
    wall, steps, fmax, fnorm = out.stdout.split()
    return float(wall), int(float(steps)), float(fmax), float(fnorm)


def whole_process(n, strain, tol, repeats):
    """Both codes as a user runs them, each a new process from the command line to the file:
    ``lem run`` of the scene (preconditioned NCG, exact energy) against the LAMMPS script of
    :func:`lammps_cg` (its start-up and read_data included), same lattice and stop; medians."""
    model, constraints, _ = cg_state(n, strain)
    env = lammps_env()
    with tempfile.TemporaryDirectory() as tmp:
        scene = Path(tmp) / "scene.yaml"
        scene.write_text(f"lattice: {{nx: {n}, ny: {n}}}\nelement: {{threshold: .inf}}\n"
                         f"loading: {{max_strain: {strain}, steps: 1}}\n"
                         f"solver: {{method: cg, tol: {tol}}}\n")
        data, script = lammps_files(Path(tmp), model, constraints)
        ours, theirs = [], []
        for _ in range(repeats):
            t = time.perf_counter()
            subprocess.run([sys.executable, "-m", "lem.cli", "run", str(scene), "-o",
                            str(Path(tmp) / "r.nc")], check=True, capture_output=True)
            ours.append(time.perf_counter() - t)
            t = time.perf_counter()
            subprocess.run([sys.executable, str(script), str(data), repr(tol * strain), str(n),
                            str(n)], capture_output=True, env=env, check=True)
            theirs.append(time.perf_counter() - t)
    return statistics.median(ours), statistics.median(theirs)


def one_equilibrium(method, n, strain, tol, repeats):
    """Wall time (median) of one equilibrium from rest at ``strain``, everything included
    (matrix assembly and factorisation where the method uses them); returns (t, iterations)."""
    model, constraints, u0 = cg_state(n, strain, linear=(method == "linear"))
    force_scale = strain
    times, eq = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        cache = (LinearSystem if method == "linear" else StiffnessCache)(model, constraints)
        if method == "linear":
            eq = solve_linear(model, constraints, u0, cache, tol, force_scale, 10000)
        elif method == "cg":
            eq = solve_cg(model, constraints, u0, cache, tol, force_scale, 200000)
        elif method == "cg, plain":
            eq = solve_cg(model, constraints, u0, None, tol, force_scale, 200000)
        else:
            eq = solve_dynamic(model, constraints, u0, cache, tol, force_scale, 2000000, 0.5,
                               0.1, 1.0)
        times.append(time.perf_counter() - t)
    assert eq.converged, eq.message
    return statistics.median(times), eq.iterations


SCALING = {"linear": (32, 64, 128, 256, 512), "cg": (32, 64, 128, 256, 512),
           "cg, plain": (32, 64, 128, 256), "dynamic": (32, 64, 128)}


def scaling_table(quick, repeats):
    """One equilibrium (regular lattice, strain 1e-3, tol 1e-6) against the number of free
    dofs, each method side by side; exponent p of t ~ n_dofs^p fitted by least squares."""
    rows = ["| method | " + " | ".join(f"{n}x{n}" for n in SCALING["linear"]) +
            " | fitted exponent p (t ~ n^p) |", "|---" * (len(SCALING["linear"]) + 2) + "|"]
    for method, sizes in SCALING.items():
        sizes = [n for n in sizes if not quick or n <= 64]
        cells, dofs, times = [], [], []
        for n in SCALING["linear"]:
            if n not in sizes:
                cells.append("")
                continue
            t, its = one_equilibrium(method, n, 1e-3, 1e-6, repeats if n <= 64 else 1)
            cells.append(f"{t:.3g} s ({its} it)")
            dofs.append(2 * n * n)
            times.append(t)
            print(method, n, cells[-1], flush=True)
        p = np.polyfit(np.log(dofs), np.log(times), 1)[0] if len(dofs) > 1 else float("nan")
        rows.append(f"| {method} | " + " | ".join(cells) + f" | {p:.2f} |")
    return rows


def compile_time():
    """First call of the kernels in a fresh process with an empty numba cache, then cached."""
    code = textwrap.dedent("""
        import time, numpy as np
        t = time.perf_counter()
        from lem import load_scene, simulate
        sc = load_scene(None, ["lattice.nx=8", "lattice.ny=8", "loading.steps=3",
                               "solver.method=cg"])
        simulate(sc)
        sc = load_scene(None, ["lattice.nx=8", "lattice.ny=8", "loading.steps=3",
                               "solver.method=linear"])
        simulate(sc)
        print(time.perf_counter() - t)
    """)
    out = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for _ in range(2):  # cold cache, then warm cache
            r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               env=env, check=True)
            out.append(float(r.stdout.strip().splitlines()[-1]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, few repeats (smoke)")
    ap.add_argument("--out", default=None, help="write the markdown table here")
    args = ap.parse_args()
    big, cg_n, reps = (120, 60, 2) if args.quick else (580, 200, 5)
    rows = []
    cold, warm = compile_time()
    rows.append(("first call, empty numba cache (import + compile + 2 tiny runs)", f"{cold:.1f} s"))
    rows.append(("same, cache warm (`cache=True`)", f"{warm:.1f} s"))
    bw = bandwidth(reps)
    n_el, t, nbytes = kernel_throughput(big, 4 * reps)
    rows.append((f"energy+gradient kernel, {n_el:,} elements", f"{t * 1e3:.2f} ms = "
                 f"{n_el / t / 1e6:.0f} M elements/s"))
    rows.append(("memory bandwidth (numpy a+b, 3 x 200 MB)", f"{bw:.1f} GB/s"))
    rows.append(("kernel bytes / call (lower bound) / bandwidth-bound rate",
                 f"{nbytes / 1e6:.0f} MB, {bw * 1e9 / nbytes * n_el / 1e6:.0f} M elements/s "
                 f"({t / (nbytes / (bw * 1e9)):.1f}x the bound)"))
    n_el, wall, res = linear_path(big, max(2, reps // 2))
    rows.append((f"linear path, {big}x{big} ({n_el:,} elements): build + assemble + factor + "
                 "solve one step", f"{wall:.2f} s (residual {res:.1e})"))
    # One stopping criterion for both codes: the largest force component on a free dof,
    # max |f| <= ftol = tol k a strain (lem's residual; LAMMPS: min_modify norm inf)
    strain, tol = 1e-3, 1e-6
    ftol = tol * 1.0 * 1.0 * strain
    t_pre, it_pre, fm_pre, fn_pre = ours_cg(cg_n, strain, tol, True, reps)
    t_plain, it_plain, fm_plain, fn_plain = ours_cg(cg_n, strain, tol, False, max(1, reps // 2))
    rows.append((f"lem NCG, stiffness-preconditioned, {cg_n}x{cg_n}, stop at max abs(f) <= "
                 f"{ftol:.0e}: reached {fm_pre:.2e} (2-norm {fn_pre:.2e})",
                 f"{t_pre:.3f} s, {it_pre} iterations"))
    rows.append((f"lem NCG, plain (as LAMMPS), same stop: reached {fm_plain:.2e} (2-norm "
                 f"{fn_plain:.2e})", f"{t_plain:.2f} s, {it_plain} iterations"))
    try:
        lt, lsteps, lfm, lfn = lammps_cg(cg_n, strain, ftol)
        rows.append((f"LAMMPS minimize cg (`min_modify norm inf`), same lattice, same stop: "
                     f"reached {lfm:.2e} (2-norm {lfn:.2e})", f"{lt:.2f} s, {lsteps} iterations"))
        rows.append(("speed-up of lem NCG (preconditioned / plain) over LAMMPS",
                     f"{lt / t_pre:.0f}x / {lt / t_plain:.1f}x"))
        ours, theirs = whole_process(cg_n, strain, tol, max(1, reps // 2))
        rows.append((f"whole process, command line to result file: `lem run` ({cg_n}x{cg_n}, "
                     "cg, same stop) / the LAMMPS script (start-up, read_data, minimize)",
                     f"{ours:.2f} s / {theirs:.2f} s: lem **{theirs / ours:.1f}x** as fast"))
    except Exception as exc:  # LAMMPS not installed: say so in the table
        rows.append(("LAMMPS minimize cg", f"not run: {type(exc).__name__}: {exc}"[:120]))
    table = ["| measurement | result |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows]
    head = (f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}; medians of {reps} runs; "
            f"`python benchmarks/bench_core.py{' --quick' if args.quick else ''}`.")
    scaling = scaling_table(args.quick, reps)
    text = (head + "\n\n" + "\n".join(table) + "\n\nOne equilibrium from rest (regular "
            "lattice, frictionless grips, strain 1e-3, residual tol 1e-6), everything included "
            "(assembly, factorisation); medians of " + str(reps) + " runs up to 64x64, one "
            "run above:\n\n" + "\n".join(scaling) + "\n")
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
