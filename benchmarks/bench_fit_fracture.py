"""Fit the facets' f_t and G_F so that the lattice's notched beams peak as the cohesive crack's
(lem.reference.cohesive_beam) at two sizes, then predict the others (docs/materials.md, "The
cohesive crack, solved apart"): a least-squares fit over lattice runs (Gauss-Newton in
log f_t, log G_F, finite-difference Jacobian), its standard errors from the Jacobian, and the
prediction's error at every size. Measurement only: no pipeline study is built on it.

    .venv/bin/python benchmarks/bench_fit_fracture.py [--spacing 10] [--fit 0.05 2]
        [--predict 0.3 8]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import lem
from lem.elements.softening import CORNERS
from lem.reference.cohesive_beam import notched_beam

# the shipped concrete beam's configuration before its scene took projected areas, stretched
# teeth and the unilateral platen: the numbers docs/materials.md quotes were made with it
FORMER = ["element.fracture_area=facet", "element.teeth_fit=ripple", "loading.platen=bonded",
          "failure.stop_stress_ratio=0.02"]

ROOT = Path(__file__).resolve().parents[1]
E, NU, F_T, DEPTH, T = 30000.0, 0.2, 3.0, 100.0, 50.0


def g_f_of(size: float) -> float:
    """The material's G_F that makes the concrete beam D / l_ch = size."""
    return F_T ** 2 * DEPTH / (size * E)


def lattice_peak(spacing: float, f_t: float, g_f: float) -> float:
    scene = lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml", [*FORMER,
        f"lattice.spacing={spacing}", f"loading.contact={20 / spacing}",
        f"element.threshold={f_t}", f"element.fracture_energy={g_f}"])
    return abs(float(lem.run_scene(scene).peak_bending_load))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=10.0)
    ap.add_argument("--fit", type=float, nargs="+", default=[0.05, 2.0])
    ap.add_argument("--predict", type=float, nargs="+", default=[0.3, 8.0])
    args = ap.parse_args()
    start = time.perf_counter()
    target = {s: notched_beam(400, DEPTH, 320, 20, T, E, NU, F_T, g_f_of(s), CORNERS["linear"],
                              h=1.0, platen=20).peak_load for s in args.fit + args.predict}

    def residuals(p):  # p = (log of the facets' f_t / F_T, log of their G_F / the material's)
        return np.array([np.log(lattice_peak(args.spacing, F_T * np.exp(p[0]),
                                             g_f_of(s) * np.exp(p[1])) / target[s])
                         for s in args.fit])

    p, step, runs = np.zeros(2), 0.02, 0
    r = residuals(p)
    runs += len(args.fit)
    for it in range(6):
        jac = np.column_stack([(residuals(p + step * np.eye(2)[k]) - r) / step
                               for k in range(2)])
        runs += 2 * len(args.fit)
        dp = np.linalg.lstsq(jac, -r, rcond=None)[0]
        p = p + dp
        r = residuals(p)
        runs += len(args.fit)
        print(f"iteration {it + 1}: f_t x {np.exp(p[0]):.4f}, G_F x {np.exp(p[1]):.4f}, "
              f"residuals {np.round(r, 4).tolist()}", flush=True)
        if np.abs(dp).max() < 2e-3:
            break
    # the fit's standard errors: two residuals, two parameters, so the residual variance is
    # taken from the predictions' misfit (the model error the fit cannot see)
    pred = {s: lattice_peak(args.spacing, F_T * np.exp(p[0]), g_f_of(s) * np.exp(p[1]))
            for s in args.predict}
    runs += len(args.predict)
    miss = np.array([np.log(pred[s] / target[s]) for s in args.predict])
    cov = np.mean(miss ** 2) * np.linalg.inv(jac.T @ jac)
    se = np.sqrt(np.diag(cov))
    print(f"fitted on D/l_ch {args.fit} at {args.spacing:g} mm: facets' f_t = "
          f"{np.exp(p[0]):.4f} ± {se[0]:.3f} (relative) x the material's, G_F = "
          f"{np.exp(p[1]):.4f} ± {se[1]:.3f} x; {runs} lattice runs, "
          f"{time.perf_counter() - start:.0f} s")
    print("| D/l_ch | cohesive crack | lattice, fitted facets | ratio | used |")
    print("|---|---|---|---|---|")
    for s in sorted(target):
        peak = pred.get(s) or lattice_peak(args.spacing, F_T * np.exp(p[0]),
                                           g_f_of(s) * np.exp(p[1]))
        print(f"| {s:g} | {target[s]:.1f} N | {peak:.1f} N | {peak / target[s]:.3f} | "
              f"{'fit' if s in args.fit else 'predicted'} |", flush=True)


if __name__ == "__main__":
    main()
