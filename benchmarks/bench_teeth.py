"""The saw-tooth's own error against its cost (docs/materials.md): the concrete beam of
scenes/concrete_beam.yaml and the notched and unnotched direct-tension strips of
bench_objectivity at one spacing, over the number of teeth. Each tooth is one event, so the
cost grows as N; the teeth's strengths ride a ripple s = (w_c E_0 / (f_t l))^(1/(2N)) above
the softening curve (lem.elements.softening), so the peaks fall towards the curve's as the
teeth multiply. Per N: the peak, the energy dissipated per G_F x ligament area, the events and
the wall time; below each test, Richardson's estimate of the peak at N -> inf from the last
two counts (first order in 1/N, as the ripple). ``--fits ripple stretch`` runs each
element.teeth_fit in turn (one figure, a curve each).

    .venv/bin/python benchmarks/bench_teeth.py [--spacing 10] [--teeth 20 40 80 160 320]
                                               [--tests beam notched strip] [--set KEY=VALUE ...]
                                               [--fits ripple stretch]
                                               [--figure docs/figures/teeth.png]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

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
    ap.add_argument("--fits", nargs="+", default=["ripple"], choices=["ripple", "stretch"],
                    help="element.teeth_fit of the runs, each in turn")
    ap.add_argument("--figure", type=Path, help="the peaks against the events, per test")
    args = ap.parse_args()
    curves = {}
    print("| fit | test | teeth | peak | dissipated / (G_F ligament) | events | s |")
    print("|---|---|---|---|---|---|---|")
    for fit in args.fits:
        run_fit(fit, args, curves)
    if args.figure:
        draw(curves, args)


def run_fit(fit: str, args, curves: dict) -> None:
    """One teeth_fit's rows, and its curves (``curves[test][fit]``)."""
    for key, name, make, ligament, unit, peak_of in (
            ("beam", "beam", beam, 80.0, f"of the cohesive crack's {COHESIVE_PEAK} N",
             lambda ds: abs(float(ds.peak_bending_load)) / COHESIVE_PEAK),
            ("notched", "notched strip", notched, 60.0, "f_t (net)",
             lambda ds: float(ds.failure_stress) * 100 / 60 / F_T),
            ("strip", "strip", unnotched, 100.0, "f_t", lambda ds: float(ds.failure_stress) / F_T)):
        if key not in args.tests:
            continue
        peaks, events, walls = [], [], []
        for teeth in args.teeth:
            start = time.perf_counter()
            ds = lem.run_scene(make(args.spacing, [*args.set, f"element.teeth={teeth}",
                                                   f"element.teeth_fit={fit}"]))
            wall = time.perf_counter() - start
            peaks.append(peak_of(ds))
            events.append(ds.sizes["break"])
            walls.append(wall)
            energy = float(ds.dissipated_energy[-1]) / (G_F * ligament * THICKNESS)
            print(f"| {fit} | {name} | {teeth} | {peaks[-1]:.4f} {unit} | {energy:.3f} | "
                  f"{ds.sizes['break']} | {wall:.1f} |", flush=True)
        limit = float("nan")
        if len(peaks) > 1:
            (n1, n2), (p1, p2) = args.teeth[-2:], peaks[-2:]
            limit = (n2 * p2 - n1 * p1) / (n2 - n1)
            print(f"| {fit} | {name} | inf (Richardson, {n1} and {n2}) | "
                  f"{limit:.4f} {unit} | | | |", flush=True)
        curves.setdefault(name, {})[fit] = (unit, events, walls, peaks, limit)


def draw(curves: dict, args) -> None:
    """Accuracy against cost: each test's peak over the teeth's events (log), labelled by N
    and wall time, a curve per fit, with Richardson's limit dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, axes = plt.subplots(1, len(curves), figsize=(4.2 * len(curves), 3.6))
    for ax, (name, fits) in zip(np.atleast_1d(axes), curves.items()):
        for fit, (unit, events, walls, peaks, limit) in fits.items():
            line, = ax.semilogx(events, peaks, "o-", label=f"teeth_fit {fit}")
            for n, x, y, w in zip(args.teeth, events, peaks, walls):
                ax.annotate(f"{n} ({w:.0f} s)", (x, y), textcoords="offset points",
                            xytext=(4, 4), fontsize=7)
            if np.isfinite(limit):
                ax.axhline(limit, ls="--", lw=0.8, color=line.get_color(),
                           label=f"{fit}: N -> inf (Richardson)")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.legend(fontsize=7)
        ax.set_xlabel("events (one per tooth)")
        ax.set_ylabel(f"peak ({unit})")
        ax.set_title(f"{name}, {args.spacing:g} mm", fontsize=9)
    fig.tight_layout()
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.figure, dpi=110)


if __name__ == "__main__":
    main()
