"""The price of a numerical refactorisation in solves (``lem.solve.updates.FACTOR_SOLVES``):
PARDISO phase 22 (analysis kept) against phase 33 (one right-hand side) on the same factor of
an alpha = 0.3 spring lattice, both on every thread; medians of ``--rounds``, side by side.

    python benchmarks/bench_updates.py [--sizes 128 256 512] [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from lem import load_scene
from lem.drive.grips import stabilise
from lem.drive.sample import build_sample
from lem.solve.factor import Factor


def lattice_system(n):
    """The free-dof stiffness and load of an n x n alpha = 0.3 spring lattice between its
    grips (bench_threads.py reads it too)."""
    scene = load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "lattice.alpha=0.3",
                              "solver.method=linear"])
    model, grips = build_sample(scene, True)
    c = stabilise(model, grips, model.zeros(), 0.0)
    return model.stiffness_matrix(c.free_index, c.template)


def ratio(n, rounds):
    matrix, rhs = lattice_system(n)
    factor = Factor(matrix, 0, fixed_pattern=True)
    refactor, solve = [], []
    for _ in range(rounds):
        t = time.perf_counter()
        factor.refactor(matrix, 0)
        refactor.append(time.perf_counter() - t)
        t = time.perf_counter()
        x = factor.solve(rhs)
        solve.append(time.perf_counter() - t)
    assert np.abs(matrix @ x - rhs).max() <= 1e-10 * np.abs(rhs).max()
    return matrix.shape[0], factor.fill, statistics.median(refactor), statistics.median(solve)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[128, 256, 512])
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    print(f"{os.cpu_count()} cores, medians of {args.rounds}\n")
    print("| lattice | dofs | factor entries | refactor (phase 22) | solve (phase 33) | ratio |")
    print("|---|---|---|---|---|---|")
    for n in args.sizes:
        dofs, fill, t22, t33 = ratio(n, args.rounds)
        print(f"| {n}x{n} | {dofs:,} | {fill:,} | {t22:.3f} s | {t33 * 1e3:.1f} ms | "
              f"{t22 / t33:.1f} |")


if __name__ == "__main__":
    main()
