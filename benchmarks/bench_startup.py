"""Start-up of ``lem run``: the whole process on a tiny scene (8x8 springs) with
a warm numba cache, median of ``--rounds``, and where it goes (imports, numba's first cached
load, the run, the result).

    python benchmarks/bench_startup.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

PROBE = textwrap.dedent("""
    import time
    t0 = time.perf_counter()
    import lem.cli
    from lem import load_scene, run_scene, write_atomic
    t1 = time.perf_counter()
    from lem.drive.run import simulate
    scene = load_scene(None, ["lattice.nx=8", "lattice.ny=8"])
    run = simulate(scene)
    t2 = time.perf_counter()
    ds = run_scene(scene)
    t3 = time.perf_counter()
    write_atomic(ds, OUT)
    t4 = time.perf_counter()
    print(t1 - t0, t2 - t1, t3 - t2, t4 - t3)
""")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scene = Path(tmp) / "tiny.yaml"
        scene.write_text("lattice: {nx: 8, ny: 8}\n")
        out = Path(tmp) / "r.nc"
        cmd = [sys.executable, "-m", "lem.cli", "run", str(scene), "-o", str(out)]
        subprocess.run(cmd, check=True, capture_output=True)  # warm the numba cache
        walls = []
        for _ in range(args.rounds):
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            walls.append(time.perf_counter() - t)
        parts = []
        for _ in range(args.rounds):
            r = subprocess.run([sys.executable, "-c", PROBE.replace("OUT", repr(str(out)))],
                               check=True, capture_output=True, text=True)
            parts.append([float(v) for v in r.stdout.split()])
    med = [statistics.median(p[k] for p in parts) for k in range(4)]
    print(f"| `lem run` of an 8x8 spring scene, whole process, warm numba cache "
          f"({os.cpu_count()} cores, median of {args.rounds}) | {statistics.median(walls):.2f} s |")
    print(f"| of which: imports {med[0]:.2f} s, first simulate (numba's first cached load "
          f"~0.45 s) {med[1]:.2f} s, a second run with its result {med[2]:.2f} s, netCDF write "
          f"{med[3]:.2f} s | |")


if __name__ == "__main__":
    main()
