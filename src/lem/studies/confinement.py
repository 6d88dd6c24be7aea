"""The strength envelope under confinement (figure ``confinement``): the peak axial stress of
compression tests against the confining pressure, and the envelope's slope by least squares
over every seed's point, per value of the other dims (e.g. alpha)."""

from __future__ import annotations

import numpy as np

DIM = "confinement"


def envelope(pressure: np.ndarray, peak: np.ndarray) -> tuple[float, float, float, float]:
    """Least-squares line |sigma_peak| = q0 + m p: (m, its SE, q0, its SE)."""
    ok = np.isfinite(peak)
    x, y = pressure[ok], np.abs(peak[ok])
    if np.unique(x).size < 2 or x.size < 3:
        return (np.nan,) * 4
    design = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    s2 = float(np.sum((y - design @ coef) ** 2)) / max(x.size - 2, 1)
    cov = s2 * np.linalg.inv(design.T @ design)
    return float(coef[1]), float(np.sqrt(cov[1, 1])), float(coef[0]), float(np.sqrt(cov[0, 0]))


def confinement_envelope(dims, shape, coords, runs, point):
    """The envelope's slope and intercept per value of the dims but the pressure and seed."""
    axis = dims.index(DIM)
    seed = dims.index("seed")
    rest = tuple(d for k, d in enumerate(dims) if k not in (axis, seed))
    rest_shape = tuple(s for k, s in enumerate(shape) if k not in (axis, seed))
    out = {k: np.full(rest_shape, np.nan) for k in ("slope", "slope_se", "q0", "q0_se")}
    for rix in np.ndindex(rest_shape):
        p, q = [], []
        for ix in np.ndindex(shape):
            if tuple(i for k, i in enumerate(ix) if k not in (axis, seed)) != rix:
                continue
            p.append(float(coords[DIM][ix[axis]]))
            q.append(float(runs[point[ix]]["failure_stress"]))
        for k, v in zip(("slope", "slope_se", "q0", "q0_se"), envelope(np.array(p), np.array(q))):
            out[k][rix] = v
    units = "force / length (2D stress, unit thickness)"
    meta = {"slope": ("1", "slope d|sigma_peak|/dp of the strength envelope"),
            "slope_se": ("1", "standard error of the slope"),
            "q0": (units, "unconfined intercept of the envelope"),
            "q0_se": (units, "standard error of the intercept")}
    return {f"envelope_{k}": (rest, v, {"units": meta[k][0], "long_name": meta[k][1]})
            for k, v in out.items()}, {}
