"""Start-up of ``lem run``: the whole process on a tiny scene (8x8 springs, one step) with a
warm numba cache, against the floor of any numba process on this machine, step by step:

    python benchmarks/bench_startup.py [--rounds 7]

Each row is a whole process (``python -c ...``), median of ``--rounds``: the interpreter alone,
with numpy, with numba, with numba and one cached kernel called once (numba builds its typing
and target registries at the first dispatch, whatever the kernel: the floor of a process that
runs numba code), then lem's imports, a simulate, and ``lem run`` itself (which writes its
file with netCDF4, without xarray).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

KERNEL = "from numba import njit\n@njit(cache=True)\ndef f(x):\n    return x + 1\n"
STEPS = {
    "python -c pass": "pass",
    "import numpy": "import numpy",
    "import numpy, numba": "import numpy, numba",
    "numba + one cached kernel's first call (the floor)": "import kernel\nkernel.f(1)",
    "import scipy.sparse (the matrices)": "import scipy.sparse",
    "import lem": "import lem",
    "import lem, one simulate of 8x8": ("import lem\nlem.simulate(lem.load_scene(None, "
                                        "['lattice.nx=8', 'lattice.ny=8', "
                                        "'loading.steps=1']))"),
    "import xarray (not in `lem run`)": "import xarray",
}


def whole(cmd, rounds, cwd) -> float:
    env = dict(os.environ, PYTHONPATH=str(cwd))
    subprocess.run(cmd, check=True, capture_output=True, cwd=cwd, env=env)  # warm caches
    walls = []
    for _ in range(rounds):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=cwd, env=env)
        walls.append(time.perf_counter() - t)
    return statistics.median(walls)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "kernel.py").write_text(KERNEL)  # a file: numba caches by source file
        for label, code in STEPS.items():
            rows.append((label, whole([sys.executable, "-c", code], args.rounds, tmp)))
        scene = Path(tmp) / "tiny.yaml"
        scene.write_text("lattice: {nx: 8, ny: 8}\nloading: {steps: 1}\n")
        cmd = [sys.executable, "-m", "lem.cli", "run", str(scene), "-o", str(Path(tmp) / "r.nc")]
        rows.append(("`lem run` of the 8x8 scene, writing its result", whole(cmd, args.rounds,
                                                                              tmp)))
    print(f"Whole processes, {os.cpu_count()} cores, numba cache warm, median of {args.rounds}:"
          "\n\n| process | wall time |\n|---|---|")
    for label, t in rows:
        print(f"| {label} | {t:.3f} s |")


if __name__ == "__main__":
    main()
