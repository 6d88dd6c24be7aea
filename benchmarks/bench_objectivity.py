"""Objectivity of the facets' softening (docs/materials.md): the concrete beam of
scenes/concrete_beam.yaml and a notched direct-tension strip at three spacings, their peaks and
the energy dissipated per unit ligament area over G_F, with the wall time of each run.

    .venv/bin/python benchmarks/bench_objectivity.py [--spacings 10 5 2.5]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import lem

ROOT = Path(__file__).resolve().parents[1]
G_F, THICKNESS = 0.1, 50.0


def beam(spacing: float):
    return lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml",
                          [f"lattice.spacing={spacing}", f"loading.contact={20 / spacing}"])


def strip(spacing: float):
    return lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml", [
        f"lattice.spacing={spacing}", "lattice.width=100", "lattice.height=100",
        "lattice.notch=[[0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]", "loading.mode=tension",
        "loading.grips=clamped", "failure.stop_stress_ratio=0.01"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", type=float, nargs="+", default=[10.0, 5.0, 2.5])
    args = ap.parse_args()
    print("| test | spacing | nodes | peak | dissipated / (G_F ligament) | events | s |")
    print("|---|---|---|---|---|---|---|")
    for name, make, ligament, peak_of in (
            ("beam", beam, 80.0, lambda ds: f"{abs(float(ds.peak_bending_load)):.0f} N"),
            ("strip", strip, 60.0,
             lambda ds: f"{float(ds.failure_stress) * 100 / 60 / 3.0:.3f} f_t (net)")):
        for spacing in args.spacings:
            start = time.perf_counter()
            ds = lem.run_scene(make(spacing))
            ratio = float(ds.dissipated_energy[-1]) / (G_F * ligament * THICKNESS)
            print(f"| {name} | {spacing:g} | {ds.attrs['n_nodes']} | {peak_of(ds)} | "
                  f"{ratio:.3f} | {ds.sizes['break']} | {time.perf_counter() - start:.1f} |",
                  flush=True)


if __name__ == "__main__":
    main()
