"""What a fracture calibration of the facets would buy (docs/materials.md, "The cohesive
crack, solved apart"): the concrete beam of scenes/concrete_beam.yaml at several D / l_ch,
with the facets' f_t and G_F as given and divided by the lattice's own macroscopic ratios
measured in direct tension (bench_objectivity.py at the same spacing: the unnotched strip's
peak over f_t, the notched strip's dissipated energy over G_F per ligament), each beside the
cohesive crack of the material as given (lem.reference.cohesive_beam). Measurement only: the
calibration is not built.

    .venv/bin/python benchmarks/bench_calibration.py [--spacing 10] [--strength 1.046]
        [--energy 1.333] [--sizes 0.05 0.3 2 8]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import lem
from lem.elements.softening import CORNERS
from lem.reference.cohesive_beam import notched_beam

# the shipped concrete beam's configuration before its scene took projected areas, stretched
# teeth and the unilateral platen: the numbers docs/materials.md quotes were made with it
FORMER = ["element.fracture_area=facet", "element.teeth_fit=ripple", "loading.platen=bonded",
          "failure.stop_stress_ratio=0.02"]

ROOT = Path(__file__).resolve().parents[1]
E, NU, F_T, DEPTH, T = 30000.0, 0.2, 3.0, 100.0, 50.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=10.0)
    ap.add_argument("--strength", type=float, default=1.046, help="direct tension peak / f_t")
    ap.add_argument("--energy", type=float, default=1.333,
                    help="notched strip's dissipated energy / (G_F ligament)")
    ap.add_argument("--sizes", type=float, nargs="+", default=[0.05, 0.3, 2.0, 8.0])
    args = ap.parse_args()
    print(f"spacing {args.spacing:g} mm; facets' f_t / {args.strength}, G_F / {args.energy} "
          "in the calibrated runs")
    print("| D/l_ch | cohesive crack | lattice as given | / cohesive | lattice calibrated "
          "| / cohesive | s |")
    print("|---|---|---|---|---|---|---|")
    for size in args.sizes:
        g_f = F_T ** 2 * DEPTH / (size * E)
        ref = notched_beam(400, DEPTH, 320, 20, T, E, NU, F_T, g_f, CORNERS["linear"], h=1.0,
                           platen=20).peak_load
        peaks, start = [], time.perf_counter()
        for f_t, energy in ((F_T, g_f), (F_T / args.strength, g_f / args.energy)):
            scene = lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml", [*FORMER,
                f"lattice.spacing={args.spacing}", f"loading.contact={20 / args.spacing}",
                f"element.threshold={f_t}", f"element.fracture_energy={energy}"])
            peaks.append(abs(float(lem.run_scene(scene).peak_bending_load)))
        print(f"| {size:g} | {ref:.1f} N | {peaks[0]:.1f} N | {peaks[0] / ref:.3f} | "
              f"{peaks[1]:.1f} N | {peaks[1] / ref:.3f} | {time.perf_counter() - start:.1f} |",
              flush=True)


if __name__ == "__main__":
    main()
