"""Before/after check of a core change (issue 10's network redesign): the spring energy+gradient
kernel and the 1M-element linear path of an older revision and of the working tree, measured
side by side in one run, alternating, so that machine noise hits both alike.

    python benchmarks/bench_redesign.py [--before 0e6e7cf] [--n 580] [--rounds 5]

Prints a markdown table of medians and the after/before ratios (docs/benchmarks.md).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# works with both layouts: the slot arrays before the redesign, the network after it
SNIPPET = r"""
import statistics, sys, time
import numpy as np
n = int(sys.argv[1])
try:
    from lem.geometry.lattice import build_lattice
    from lem.elements import SpringModel
    net = build_lattice(n, n, 1.0, 0.0, 0.0, (), 1)
    model = SpringModel(net, np.ones(net.n_elements), np.full(net.n_elements, np.inf), False)
    n_el = net.n_elements
except ImportError:
    from lem.lattice import build_lattice
    from lem.model import SpringModel
    lat = build_lattice(n, n, 1.0, 0.0, 0.0, (), 1)
    model = SpringModel(lat, np.ones(lat.present.shape), np.full(lat.present.shape, np.inf), False)
    n_el = int(lat.present.sum())
from lem import load_scene, simulate
try:
    import lem.solve.factor as factor_module
except ImportError:
    import lem.solvers as factor_module
factor_time = [0.0]
_init = factor_module.Factor.__init__
def timed_init(self, *a, **k):  # PARDISO's analysis + factorisation, timed apart
    t = time.perf_counter(); _init(self, *a, **k); factor_time[0] += time.perf_counter() - t
factor_module.Factor.__init__ = timed_init
u = 1e-3 * np.random.default_rng(0).standard_normal(model.positions.shape)
g = np.empty_like(u)
model.energy_gradient(u, g)
times = []
for _ in range(15):
    t = time.perf_counter(); model.energy_gradient(u, g); times.append(time.perf_counter() - t)
scene = load_scene(None, [f"lattice.nx={n}", f"lattice.ny={n}", "element.threshold=.inf",
                          "loading.steps=1", "loading.max_strain=1.0e-3", "solver.method=linear"])
simulate(load_scene(None, ["lattice.nx=6", "lattice.ny=6", "loading.steps=1",
                           "solver.method=linear"]))
factor_time[0] = 0.0
t = time.perf_counter(); run = simulate(scene); wall = time.perf_counter() - t
assert all(run.history.converged)
print(n_el, statistics.median(times), wall, wall - factor_time[0])
"""


def export(rev: str, dest: Path) -> Path:
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], check=True,
                          capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest / "src"


def measure(src: Path, n: int) -> tuple[int, float, float, float]:
    out = subprocess.run([sys.executable, "-c", SNIPPET, str(n)], check=True, text=True,
                         capture_output=True, env={"PYTHONPATH": str(src), "PATH": "/usr/bin",
                                                   "KMP_BLOCKTIME": "0"})
    n_el, kernel, wall, rest = out.stdout.split()
    return int(n_el), float(kernel), float(wall), float(rest)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", default="0e6e7cf", help="git revision to compare against")
    ap.add_argument("--n", type=int, default=580, help="lattice size (580: 1,006,012 elements)")
    ap.add_argument("--rounds", type=int, default=5, help="alternating rounds")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sides = {"before": export(args.before, Path(tmp)), "after": ROOT / "src"}
        for src in sides.values():  # compile into each tree's numba cache once
            measure(src, 8)
        res = {k: [] for k in sides}
        for r in range(args.rounds):
            for name, src in sides.items():
                res[name].append(measure(src, args.n))
                print(name, r, res[name][-1], flush=True)
    n_el = res["after"][0][0]
    med = {k: tuple(statistics.median(x[i] for x in v) for i in (1, 2, 3))
           for k, v in res.items()}
    print(f"\n{args.rounds} alternating rounds, {args.n}x{args.n} ({n_el:,} elements), "
          f"before = {args.before}, after = working tree; medians\n")
    print("| measurement | before | after | after / before |\n|---|---|---|---|")
    kb, ka = med["before"][0], med["after"][0]
    print(f"| energy+gradient kernel | {kb * 1e3:.2f} ms ({n_el / kb / 1e6:.0f} M el/s) | "
          f"{ka * 1e3:.2f} ms ({n_el / ka / 1e6:.0f} M el/s) | {ka / kb:.2f} |")
    wb, wa = med["before"][1], med["after"][1]
    print(f"| linear path (build + assemble + factor + solve, one step) | {wb:.2f} s | "
          f"{wa:.2f} s | {wa / wb:.2f} |")
    rb, ra = med["before"][2], med["after"][2]
    print(f"| of it, everything but PARDISO's analysis and factorisation | {rb:.3f} s | "
          f"{ra:.3f} s | {ra / rb:.2f} |")


if __name__ == "__main__":
    main()
