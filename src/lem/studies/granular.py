"""Granular studies (sec. 5.3, 6): what a sweep measures on runs with particles: the force
densities of each point (Fig. 11) and the distance between the cracks of two meshes (Fig. 8).
Reads run results (the netCDF contract of lem.result); the figures are in granular_plots.py."""

from __future__ import annotations

import json

import numpy as np
from scipy.spatial import cKDTree

from ..post.forces import PDF_EDGES, SIGNS, normalised

# the run scalars a sweep collects when its runs hold contacts (lem.result)
GRANULAR_SCALARS = tuple(f"{q}_{s}" for s in SIGNS
                         for q in ("weak_fraction", "strong_decay", "contacts"))


def crack_midpoints(run) -> np.ndarray:
    """Midpoints (B, 2) of the broken elements of a run."""
    broken = run.broken_step.values >= 0
    i, j = run.node_i.values[broken], run.node_j.values[broken]
    x, y = run.x.values, run.y.values
    return 0.5 * np.column_stack([x[i] + x[j], y[i] + y[j]])



def crack_distance(run_a, run_b) -> float:
    """Mean distance between two cracks, in lattice spacings: each broken element's midpoint to
    the nearest broken midpoint of the other run, averaged both ways (0 for the same crack;
    NaN if either has none)."""
    a, b = crack_midpoints(run_a), crack_midpoints(run_b)
    if not len(a) or not len(b):
        return float("nan")
    spacing = json.loads(run_a.attrs["scene"])["lattice"]["spacing"]
    d_ab = cKDTree(b).query(a)[0].mean()
    d_ba = cKDTree(a).query(b)[0].mean()
    return float(0.5 * (d_ab + d_ba) / spacing)



def granular_variables(dims, shape, coords, runs, figure) -> dict:
    """Extra variables of a sweep whose runs hold contacts: per point the force densities of
    each sign (Fig. 11), and for Fig. 8 the crack distance between the first and the last
    alpha of each other point."""
    out = {}
    index_points = list(np.ndindex(shape))
    point = {ix: tuple(coords[d][i].item() for d, i in zip(dims, ix)) for ix in index_points}
    first = runs[point[index_points[0]]]
    if "elastic_normal_force" in first:
        dens = np.full(shape + (len(SIGNS), PDF_EDGES.size - 1), np.nan)
        for ix in index_points:
            f = runs[point[ix]].elastic_normal_force.values
            for s, sign in enumerate(SIGNS):
                x = normalised(f, sign)
                if x.size:
                    counts, _ = np.histogram(x, bins=PDF_EDGES)
                    dens[ix][s] = counts / (x.size * np.diff(PDF_EDGES))
        out["force_density"] = (dims + ("sign", "force_bin"), dens,
                                {"units": "1", "long_name": "probability density of |f_n| / "
                                 "<|f_n|> per sign, first step (Fig. 11)"})
    if figure == "granular_cracks" and "alpha" in dims and len(coords["alpha"]) > 1:
        a = dims.index("alpha")
        rest = tuple(d for d in dims if d != "alpha")
        dist = np.full(tuple(s for k, s in enumerate(shape) if k != a), np.nan)
        for ix in np.ndindex(dist.shape):
            lo = ix[:a] + (0,) + ix[a:]
            hi = ix[:a] + (shape[a] - 1,) + ix[a:]
            dist[ix] = crack_distance(runs[point[lo]], runs[point[hi]])
        out["crack_distance"] = (rest, dist, {
            "units": "spacing", "long_name": f"mean distance between the cracks at alpha = "
            f"{coords['alpha'][0]:g} and {coords['alpha'][-1]:g} (Fig. 8)"})
    return out

