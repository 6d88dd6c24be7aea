"""The paper's scale to failure: ``lem run benchmarks/granular_failure.yaml`` as a new
process, timed, with its peak resident memory, and what the run reports.

    python benchmarks/bench_granular_failure.py [--scene benchmarks/granular_failure.yaml]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=str(ROOT / "benchmarks" / "granular_failure.yaml"))
    args = ap.parse_args()
    import xarray as xr

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "r.nc"
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "lem.cli", "run", args.scene, "-o", str(out)],
                       check=False)
        wall = time.perf_counter() - t
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024 ** 2  # kB -> GB
        with xr.open_dataset(out) as ds:
            a = ds.attrs
            stress = ds.stress.values
            print(f"| {Path(args.scene).name} | {a['n_elements']:,} elements, "
                  f"{int(ds.sizes.get('particle', 0))} particles | {a['solver_method']} | "
                  f"{wall:.0f} s | {peak:.2f} GB | sigma_Y = {float(ds.failure_stress):.5g} at "
                  f"strain {float(ds.failure_strain):.4g}, min stress {stress.min():.4g} | "
                  f"{int((ds.broken_step >= 0).sum())} broken, {a['factorisations']} "
                  f"factorisations, {a['low_rank_updates']} low-rank terms | {a['status']} | "
                  f"{os.cpu_count()} cores |")


if __name__ == "__main__":
    main()
