"""The saw-tooth's own error against its cost (docs/materials.md): the concrete beam of
scenes/concrete_beam.yaml and the notched and unnotched direct-tension strips of
bench_objectivity at one spacing, over the number of teeth. Each tooth is one event, so the
cost grows as N; the teeth's strengths ride a ripple s = (w_c E_0 / (f_t l))^(1/(2N)) above
the softening curve (lem.elements.softening), so the peaks fall towards the curve's as the
teeth multiply. Per N: the peak, the energy dissipated per G_F x ligament area, the events and
the wall time; below each test, Richardson's estimate of the peak at N -> inf from the last
two counts (first order in 1/N, as the ripple).

    .venv/bin/python benchmarks/bench_teeth.py [--spacing 10] [--teeth 20 40 80 160 320]
                                               [--tests beam notched strip] [--set KEY=VALUE ...]
"""

from __future__ import annotations

import argparse
import time

import lem
from bench_objectivity import F_T, G_F, THICKNESS, beam, notched, unnotched

COHESIVE_PEAK = 3479.5  # N, the concrete beam's cohesive crack (tests/test_cohesive_beam.py)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=10.0)
    ap.add_argument("--teeth", type=int, nargs="+", default=[20, 40, 80, 160, 320])
    ap.add_argument("--tests", nargs="+", default=["beam", "notched", "strip"],
                    choices=["beam", "notched", "strip"])
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="scene overrides for every run")
    args = ap.parse_args()
    print("| test | teeth | peak | dissipated / (G_F ligament) | events | s |")
    print("|---|---|---|---|---|---|")
    for key, name, make, ligament, unit, peak_of in (
            ("beam", "beam", beam, 80.0, f"of the cohesive crack's {COHESIVE_PEAK} N",
             lambda ds: abs(float(ds.peak_bending_load)) / COHESIVE_PEAK),
            ("notched", "notched strip", notched, 60.0, "f_t (net)",
             lambda ds: float(ds.failure_stress) * 100 / 60 / F_T),
            ("strip", "strip", unnotched, 100.0, "f_t", lambda ds: float(ds.failure_stress) / F_T)):
        if key not in args.tests:
            continue
        peaks = []
        for teeth in args.teeth:
            start = time.perf_counter()
            ds = lem.run_scene(make(args.spacing, [*args.set, f"element.teeth={teeth}"]))
            wall = time.perf_counter() - start
            peaks.append(peak_of(ds))
            energy = float(ds.dissipated_energy[-1]) / (G_F * ligament * THICKNESS)
            print(f"| {name} | {teeth} | {peaks[-1]:.4f} {unit} | {energy:.3f} | "
                  f"{ds.sizes['break']} | {wall:.1f} |", flush=True)
        if len(peaks) > 1:
            (n1, n2), (p1, p2) = args.teeth[-2:], peaks[-2:]
            print(f"| {name} | inf (Richardson, {n1} and {n2}) | "
                  f"{(n2 * p2 - n1 * p1) / (n2 - n1):.4f} {unit} | | | |", flush=True)


if __name__ == "__main__":
    main()
