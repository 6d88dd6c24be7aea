"""Fig. 3's size effect split into edges and bulk (figure ``edges``): E of the same lattice
as a rectangle between grips (``lattice.periodic: none``), wrapped along x between the grips
(``x``: no free sides) and wrapped both ways (``xy``: no edges, lem.drive.cell). Per point
the relative gaps ``E_none / E_xy - 1`` (all edges) and ``E_x / E_xy - 1`` (the grips'
rows), and per alpha the power law ``|gap| = c N^-p`` fitted to the seeds' mean by least
squares on log-log axes: its exponent p and amplitude c (c/N: the edges' share at size N)."""

from __future__ import annotations

import numpy as np

DIM = "periodic"
GAPS = {"none": "edge_gap", "x": "grip_gap"}


def power_law(n: np.ndarray, gap: np.ndarray) -> tuple[float, float]:
    """(p, c) of |gap| = c N^-p (NaN with fewer than two finite sizes)."""
    ok = np.isfinite(gap) & (gap != 0)
    if ok.sum() < 2:
        return np.nan, np.nan
    slope, intercept = np.polyfit(np.log(n[ok]), np.log(np.abs(gap[ok])), 1)
    return float(-slope), float(np.exp(intercept))


def edge_split(dims, shape, coords, runs, point):
    """The gaps per point (dims but periodic) and their power laws per alpha."""
    axis = dims.index(DIM)
    kinds = [str(k) for k in coords[DIM]]
    if "xy" not in kinds:
        raise ValueError("figure edges: the sweep must vary lattice.periodic over none, x "
                         f"and xy (the cell is the reference); got {kinds}")
    rest = tuple(d for k, d in enumerate(dims) if k != axis)
    rest_shape = tuple(s for k, s in enumerate(shape) if k != axis)
    gaps = {name: np.full(rest_shape, np.nan) for name in GAPS.values()}
    for rix in np.ndindex(rest_shape):
        def young(kind):
            ix = rix[:axis] + (kinds.index(kind),) + rix[axis:]
            return float(runs[point[ix]]["young_modulus"])
        bulk = young("xy")
        for kind, name in GAPS.items():
            if kind in kinds:
                gaps[name][rix] = young(kind) / bulk - 1.0
    out = {name: (rest, v, {"units": "1", "long_name": long})
           for (name, v), long in zip(gaps.items(), (
               "E of the rectangle over the periodic cell's, - 1 (all edges)",
               "E of the cell wrapped along x between the grips over the cell's, - 1 "
               "(the grips' rows)"))}
    n_axis, seed_axis = rest.index("nx"), rest.index("seed")
    fit_dims = tuple(d for d in rest if d not in ("nx", "seed"))
    fit_shape = tuple(s for d, s in zip(rest, rest_shape) if d not in ("nx", "seed"))
    nx = np.asarray(coords["nx"], dtype=float)
    for name, v in gaps.items():
        mean = np.moveaxis(np.nanmean(v, axis=seed_axis, keepdims=True), (n_axis, seed_axis),
                           (-2, -1))[..., 0]
        p, c = np.full(fit_shape, np.nan), np.full(fit_shape, np.nan)
        for fix in np.ndindex(fit_shape):
            p[fix], c[fix] = power_law(nx, mean[fix])
        out[f"{name}_exponent"] = (fit_dims, p, {"units": "1", "long_name":
                                                 f"p of |{name}| = c N^-p (seeds' mean)"})
        out[f"{name}_amplitude"] = (fit_dims, c, {"units": "1", "long_name":
                                                  f"c of |{name}| = c N^-p (seeds' mean)"})
    return out, {}
