"""Complete fracture to failure of large lattices, per family and method, side by side in one
run (the goals: 256x256 at alpha = 0.3 in <= 30 s, 512x512 in <= 5 min, event included),
and the cost against the lattice size with its fitted exponent.

    python benchmarks/bench_fracture.py [--sizes 256 512] [--families spring beam fuse]
                                        [--out docs/bench_fracture.md]

Every row is one `simulate` of the whole scene (lattice, model, every equilibrium, failure
rule, to the stop criterion), wall time in this process after a warm-up run that loads the
numba cache; solver.tol 1e-8 (residual over k a |strain|), residual_stiffness 1e-10. Peak RSS
is the process's high-water mark after the row (``ru_maxrss``): with sizes ascending, the
largest run's own peak.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import time
from pathlib import Path

import numpy as np

from lem import load_scene, simulate
from lem.post.measure import measure

METHODS = {
    "linear, 200 strain steps, all-above": ["solver.method=linear", "loading.steps=200"],
    "event": ["solver.method=event"],
}
# f_c such that each family breaks well before loading.max_strain = 0.02
FAMILIES = {"spring": [], "beam": ["element.type=beam", "element.threshold=0.001"],
            "fuse": ["element.type=fuse"]}


def scene_for(n, family, method):
    return load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "lattice.alpha=0.3",
                             "loading.max_strain=0.02", *FAMILIES[family], *METHODS[method]])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[256, 512])
    ap.add_argument("--families", nargs="+", default=["spring"], choices=list(FAMILIES))
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS))
    ap.add_argument("--family-max", type=int, default=256,
                    help="largest size the beam and fuse families run at")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    header = ("| lattice | family | elements | dofs | method | wall time | sigma_Y | "
              "failure strain | broken | factorisations | low-rank terms | peak RSS | status |")
    rows = [header, "|" + "---|" * 13]
    times = {}
    for family in args.families:
        for method in args.methods:
            simulate(scene_for(8, family, method))  # numba cache loaded before timing
    for n in args.sizes:
        for family in args.families:
            if family != "spring" and n > args.family_max:
                continue
            for method in args.methods:
                t = time.perf_counter()
                run = simulate(scene_for(n, family, method))
                wall = time.perf_counter() - t
                times.setdefault((family, method), []).append((n, wall))
                m = measure(run)
                rss_gb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6  # KiB on Linux
                rows.append(
                    f"| {n}x{n} | {family} | {run.network.n_elements:,} | "
                    f"{run.dofs * run.network.n_nodes:,} | {method} | {wall:.1f} s | {m.failure_stress:.5f} | "
                    f"{m.failure_strain:.5f} | {int((run.broken_step >= 0).sum())} | "
                    f"{run.factorisations} | {run.updates} | {rss_gb:.2f} GB | {run.status} |")
                print(rows[-1], flush=True)
    fits = []
    for (family, method), pts in times.items():
        if len(pts) >= 2:
            n, t = np.array(pts, dtype=float).T
            p = np.polyfit(np.log(n * n), np.log(t), 1)[0]
            fits.append(f"- {family}, {method}: wall time ~ N^{p:.2f} over N = "
                        + ", ".join(f"{int(k)}^2" for k in n)
                        + " nodes (a nested-dissection factorisation costs N^1.5 flops, a solve "
                          "N log N; a full fracture solves once per event, and the events grow "
                          "with the crack: ~N^0.5 or faster)")
    text = "\n".join(rows) + "\n" + ("\n" + "\n".join(fits) + "\n" if fits else "")
    print(text)
    if args.out:
        Path(args.out).write_text(
            f"`python benchmarks/bench_fracture.py --sizes {' '.join(map(str, args.sizes))} "
            f"--families {' '.join(args.families)} --methods "
            + " ".join(f"'{m}'" for m in args.methods) + "`, "
            f"{platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}; alpha = 0.3, seed 1, tension along y, spring f_c = "
            "0.01 k a, beam F_c = 0.001 E_b a^2 (axial criterion), fuse i_c = 0.01; "
            "solver.tol 1e-8, residual_stiffness 1e-10; wall time of `simulate` (whole run, "
            "numba cache warm).\n\n" + text)


if __name__ == "__main__":
    main()
