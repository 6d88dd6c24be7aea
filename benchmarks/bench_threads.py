"""PARDISO on one thread against all, by size (``lem.solve.factor.SERIAL_BELOW``): the
factorisation and one solve of an alpha = 0.3 spring lattice's stiffness, both thread counts
alternating round by round; medians and the ratio one/all, side by side.

    python benchmarks/bench_threads.py [--sizes 16 32 48 64 96 128 256] [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from bench_updates import lattice_system  # the same lattice, one way to build it
from lem.solve.factor import SERIAL_BELOW, Factor


def timings(n, rounds):
    matrix, rhs = lattice_system(n)
    solves = max(10, int(2e6 / matrix.shape[0]))  # a few ms of solves at every size
    times = {1: ([], []), 0: ([], [])}
    for _ in range(rounds):
        for threads in (1, 0):
            t = time.perf_counter()
            factor = Factor(matrix, 0, threads=threads)
            times[threads][0].append(time.perf_counter() - t)
            x = np.empty_like(rhs)
            t = time.perf_counter()
            for _ in range(solves):
                factor.solve_into(rhs, x)
            times[threads][1].append((time.perf_counter() - t) / solves)
            assert np.abs(matrix @ x - rhs).max() <= 1e-10 * np.abs(rhs).max()
            del factor
    med = {k: (statistics.median(f), statistics.median(s)) for k, (f, s) in times.items()}
    return matrix.shape[0], med


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[16, 32, 48, 64, 96, 128, 256])
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    print(f"{os.cpu_count()} cores, medians of {args.rounds}, SERIAL_BELOW = {SERIAL_BELOW}\n")
    print("| lattice | dofs | factor 1 thread | factor all | ratio | solve 1 thread | solve all "
          "| ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for n in args.sizes:
        dofs, med = timings(n, args.rounds)
        (f1, s1), (fa, sa) = med[1], med[0]
        print(f"| {n}x{n} | {dofs:,} | {f1 * 1e3:.2f} ms | {fa * 1e3:.2f} ms | {f1 / fa:.2f} "
              f"| {s1 * 1e3:.3f} ms | {sa * 1e3:.3f} ms | {s1 / sa:.2f} |")


if __name__ == "__main__":
    main()
