"""Complete fracture to failure of large lattices (issue 4 goals: 256x256 at alpha = 0.3 in
<= 30 s, 512x512 in <= 5 min), per method, side by side in one run.

    python benchmarks/bench_fracture.py [--sizes 256 512] [--out docs/bench_fracture.md]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from lem import load_scene, simulate
from lem.post.measure import measure

METHODS = {
    "linear, 200 strain steps, all-above": ["solver.method=linear", "loading.steps=200"],
    "event": ["solver.method=event"],
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[256, 512])
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS),
                    help="which methods (default: all)")
    ap.add_argument("--event-max", type=int, default=256,
                    help="largest size the event method runs at (its cost grows fastest)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    rows = ["| lattice | elements | method | wall time | sigma_Y | failure strain | broken | "
            "solver iterations | factorisations | status |", "|---|---|---|---|---|---|---|---|---|---|"]
    for n in args.sizes:
        for label, extra in METHODS.items():
            if label not in args.methods or (label.startswith("event") and n > args.event_max):
                continue
            scene = load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "lattice.alpha=0.3",
                                      "loading.max_strain=0.02", *extra])
            t = time.perf_counter()
            run = simulate(scene)
            wall = time.perf_counter() - t
            m = measure(run)
            rows.append(f"| {n}x{n} | {run.network.n_elements:,} | {label} | "
                        f"{wall:.1f} s | {m.failure_stress:.5f} | {m.failure_strain:.5f} | "
                        f"{int((run.broken_step >= 0).sum())} | {sum(run.history.iterations)} | "
                        f"{run.factorisations} | {run.status} |")
            print(rows[-1], flush=True)
    text = "\n".join(rows) + "\n"
    if args.out:
        Path(args.out).write_text("`python benchmarks/bench_fracture.py`, this 2-core machine, "
                                  "alpha = 0.3, seed 1, tension along y, f_c = 0.01 k a.\n\n"
                                  + text)


if __name__ == "__main__":
    main()
