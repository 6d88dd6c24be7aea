"""The paper's scale (sec. 6, Figs. 10-11): about 5000 disks on about 1 million elements, one
compression equilibrium, stresses and contact forces. Times each stage in one process and the
whole ``lem run`` as a new process (imports and numba cache load included), median of
``--rounds`` (after one warm-up run that fills the numba cache).

    python benchmarks/bench_granular.py [--scene scenes/granular_paper.yaml] [--rounds 3]

Prints a markdown table (docs/granular.md, README).
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def stages(scene_path: str) -> dict:
    from lem import load_scene, to_dataset, write_atomic
    from lem.drive.run import simulate
    from lem.geometry.lattice import build_lattice
    from lem.geometry.packing import pack, packing_spec
    from lem.geometry.phases import mesh_phases

    scene = load_scene(scene_path)
    out = {}
    t = time.perf_counter()
    packing = pack(packing_spec(scene))
    out["packing (spheropack, jammed)"] = time.perf_counter() - t
    s = scene.lattice
    t = time.perf_counter()
    net = build_lattice(s.nx, s.ny, s.spacing, s.alpha, s.beta, s.notch, s.seed)
    out["lattice"] = time.perf_counter() - t
    t = time.perf_counter()
    net = mesh_phases(net, packing, scene.matrix.fraction)
    out["phase mapping"] = time.perf_counter() - t
    t = time.perf_counter()
    run = simulate(scene, packing=packing)
    out["simulate (network, model, grips, one linear equilibrium)"] = time.perf_counter() - t
    t = time.perf_counter()
    ds = to_dataset(run)
    out["result: stresses, contacts, statistics"] = time.perf_counter() - t
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        write_atomic(ds, Path(tmp) / "r.nc")
        out["netCDF write"] = time.perf_counter() - t
    out["_facts"] = dict(particles=packing.n_particles, fraction=packing.fraction,
                         elements=int(ds.attrs["n_elements"]), nodes=int(ds.attrs["n_nodes"]),
                         contacts=int(ds.sizes["contact"]),
                         weak=float(ds.weak_fraction_compression))
    return out


def whole(scene_path: str) -> tuple[float, float]:
    """Wall time and peak RSS (GB) of ``lem run`` in a new process."""
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "lem.cli", "run", scene_path, "-o",
                        str(Path(tmp) / "r.nc")], check=True, capture_output=True)
        wall = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1e6
    return wall, peak


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--scene", default=str(ROOT / "scenes" / "granular_paper.yaml"))
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args()
    whole(args.scene)  # warm-up: numba cache
    walls, rounds = [], []
    for _ in range(args.rounds):
        walls.append(whole(args.scene)[0])
        rounds.append(stages(args.scene))
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1e6
    facts = rounds[0]["_facts"]
    print(f"{facts['particles']} disks (fraction {facts['fraction']:.3f}), "
          f"{facts['elements']} elements, {facts['nodes']} nodes, {facts['contacts']} contacts; "
          f"weak fraction (compression) {facts['weak']:.3f}; {args.rounds} rounds, medians\n")
    print("| stage | time |\n|---|---|")
    for name in rounds[0]:
        if not name.startswith("_"):
            print(f"| {name} | {statistics.median(r[name] for r in rounds):.2f} s |")
    print(f"| **`lem run`, whole process** | **{statistics.median(walls):.1f} s** "
          f"(peak RSS {peak:.2f} GB) |")


if __name__ == "__main__":
    main()
