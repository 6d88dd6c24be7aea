"""PARDISO with its own ordering (parallel METIS) against the lattice's geometric nested
dissection (lem.geometry.ordering), on the free-dof stiffness of an n^2 spring lattice:
analysis, numerical factorisation, one solve, factor entries and the residual.

    python benchmarks/bench_ordering.py [--sizes 256 580 1024] [--rounds 3] [--out FILE]

Both sides use lem's own ``Factor``: the constructor runs PARDISO's analysis and factorisation
(phase 12), ``refactor`` the factorisation alone (phase 22), so analysis = construction minus
refactorisation. Medians of ``--rounds``, the two orderings alternating; the geometric order's
own time (numba, cache warm) is counted in its analysis.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from lem import load_scene
from lem.drive.grips import stabilise
from lem.drive.sample import build_sample
from lem.geometry.ordering import free_dof_order
from lem.solve.factor import Factor


def system(n: int):
    scene = load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "lattice.alpha=0.3",
                              "loading.steps=1", "solver.method=linear"])
    model, grips = build_sample(scene, True)
    cons = stabilise(model, grips, model.zeros(), 1e-3)
    matrix, rhs = model.stiffness_matrix(cons.free_index, cons.template)
    return model, cons, matrix, rhs


def time_side(model, cons, matrix, rhs, geometric: bool) -> dict:
    t0 = time.perf_counter()
    order = free_dof_order(model.network, model.dofs, cons.free_index) if geometric else None
    t1 = time.perf_counter()
    f = Factor(matrix, 0, fixed_pattern=True, order=order)
    t2 = time.perf_counter()
    f.refactor(matrix, 1)
    t3 = time.perf_counter()
    x = f.solve(rhs)
    t4 = time.perf_counter()
    residual = float(np.abs(matrix @ x - rhs).max() / np.abs(rhs).max())
    return {"analysis": (t2 - t1) - (t3 - t2) + (t1 - t0), "factor": t3 - t2, "solve": t4 - t3,
            "fill": f.fill, "residual": residual}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[256, 580, 1024])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    model, cons, matrix, rhs = system(8)
    time_side(model, cons, matrix, rhs, True)  # numba cache loaded before timing
    rows = ["| lattice | free dofs | ordering | analysis | factorisation | solve | factor entries "
            "| residual |", "|" + "---|" * 8]
    for n in args.sizes:
        model, cons, matrix, rhs = system(n)
        runs = {False: [], True: []}
        for _ in range(args.rounds):
            for geometric in (False, True):
                runs[geometric].append(time_side(model, cons, matrix, rhs, geometric))
        for geometric, label in ((False, "PARDISO (parallel METIS)"),
                                 (True, "geometric nested dissection")):
            med = {k: statistics.median(r[k] for r in runs[geometric])
                   for k in ("analysis", "factor", "solve")}
            last = runs[geometric][-1]
            rows.append(f"| {n}x{n} | {matrix.shape[0]:,} | {label} | {med['analysis']:.3f} s | "
                        f"{med['factor']:.3f} s | {med['solve'] * 1e3:.1f} ms | "
                        f"{last['fill'] / 1e6:.1f} M | {last['residual']:.1e} |")
            print(rows[-1], flush=True)
    text = "\n".join(rows) + "\n"
    if args.out:
        Path(args.out).write_text(
            f"`python benchmarks/bench_ordering.py --sizes {' '.join(map(str, args.sizes))} "
            f"--rounds {args.rounds}`, {platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}; springs, alpha = 0.3, seed 1; medians of "
            f"{args.rounds}, the two orderings alternating.\n\n" + text)


if __name__ == "__main__":
    main()
