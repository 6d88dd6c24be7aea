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
    if figure == "models" and "model_type" in dims:
        out.update(model_comparison(dims, shape, coords, runs, point))
    if figure == "models_failure" and "model_type" in dims:
        out.update(failure_comparison(dims, shape, coords, runs, point))
    return out



COMPARED = ("beam-particle", "dem")  # the pair-wise models, each against the LEM (lattice)


def pair_forces(run) -> dict:
    """(particle_i, particle_j) -> normal force at the first step."""
    return dict(zip(zip(run.particle_i.values.tolist(), run.particle_j.values.tolist()),
                    run.elastic_normal_force.values.tolist()))


def pearson(a: dict, b: dict) -> tuple[float, int]:
    """Pearson correlation of two contact-force maps over their common pairs, and how many."""
    common = sorted(set(a) & set(b))
    if len(common) < 3:
        return float("nan"), len(common)
    x, y = np.array([a[k] for k in common]), np.array([b[k] for k in common])
    return float(np.corrcoef(x, y)[0, 1]), len(common)


def ks_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Kolmogorov-Smirnov distance between two samples of |f_n| / <|f_n|>."""
    if not a.size or not b.size:
        return float("nan")
    grid = np.sort(np.concatenate([a, b]))
    fa = np.searchsorted(np.sort(a), grid, side="right") / a.size
    fb = np.searchsorted(np.sort(b), grid, side="right") / b.size
    return float(np.abs(fa - fb).max())


def model_comparison(dims, shape, coords, runs, point) -> dict:
    """The LEM against the pair-wise models on the same packing (sec. 6-7), per point of the
    other dims: Pearson correlation of the normal forces matched by particle pair, the KS
    distance of the compressive force distributions, the common pairs; and DEM against the
    beam-particle model (the cross-check of the two pair-wise models)."""
    k = dims.index("model_type")
    kinds = [str(v) for v in coords["model_type"]]
    if "lattice" not in kinds:
        return {}
    rest = tuple(d for d in dims if d != "model_type")
    rest_shape = tuple(n for i, n in enumerate(shape) if i != k)
    r = np.full(rest_shape + (len(COMPARED),), np.nan)
    ks = np.full_like(r, np.nan)
    common = np.zeros(rest_shape + (len(COMPARED),), dtype=np.int64)
    cross = np.full(rest_shape, np.nan)
    for ix in np.ndindex(rest_shape):
        def run_of(kind):
            return runs[point[ix[:k] + (kinds.index(kind),) + ix[k:]]]

        lem = run_of("lattice")
        ref = pair_forces(lem)
        f_lem = normalised(lem.elastic_normal_force.values, "compression")
        for c, kind in enumerate(COMPARED):
            if kind in kinds:
                other = run_of(kind)
                r[ix][c], common[ix][c] = pearson(ref, pair_forces(other))
                ks[ix][c] = ks_distance(f_lem, normalised(other.elastic_normal_force.values,
                                                          "compression"))
        if all(kind in kinds for kind in COMPARED):
            cross[ix] = pearson(pair_forces(run_of("beam-particle")),
                                pair_forces(run_of("dem")))[0]
    dims_c = rest + ("compared_model",)
    return {
        "pearson": (dims_c, r, {"units": "1", "long_name": "Pearson correlation of the normal "
                                "forces matched by particle pair, against the LEM (first step)"}),
        "ks_distance": (dims_c, ks, {"units": "1", "long_name": "Kolmogorov-Smirnov distance "
                                     "of |f_n|/<|f_n|> in compression, against the LEM"}),
        "common_pairs": (dims_c, common, {"units": "1", "long_name": "particle pairs in both"}),
        "pearson_dem_vs_beam_particle": (rest, cross, {
            "units": "1", "long_name": "Pearson correlation of the normal forces of LAMMPS's "
            "DEM against the beam-particle model (the same bonds)"}),
    }


def failure_comparison(dims, shape, coords, runs, point) -> dict:
    """The beam-particle model's failure against the LEM's on the same notched sample (sec. 7):
    per point of the other dims, the distance between the two cracks (broken bonds' midpoints,
    between the two centres, against broken elements' midpoints) and the ratios of the peak
    stress and of the strain at the peak (beam-particle over LEM)."""
    k = dims.index("model_type")
    kinds = [str(v) for v in coords["model_type"]]
    if not {"lattice", "beam-particle"} <= set(kinds):
        return {}
    rest = tuple(d for d in dims if d != "model_type")
    rest_shape = tuple(n for i, n in enumerate(shape) if i != k)
    dist, stress, strain = (np.full(rest_shape, np.nan) for _ in range(3))
    for ix in np.ndindex(rest_shape):
        lem = runs[point[ix[:k] + (kinds.index("lattice"),) + ix[k:]]]
        bp = runs[point[ix[:k] + (kinds.index("beam-particle"),) + ix[k:]]]
        dist[ix] = crack_distance(lem, bp)
        stress[ix] = float(bp.failure_stress) / float(lem.failure_stress)
        strain[ix] = float(bp.failure_strain) / float(lem.failure_strain)
    return {
        "model_crack_distance": (rest, dist, {"units": "spacing", "long_name": "mean distance "
                                 "between the LEM's crack and the beam-particle model's"}),
        "failure_stress_ratio": (rest, stress, {"units": "1", "long_name": "peak stress, "
                                 "beam-particle over LEM"}),
        "failure_strain_ratio": (rest, strain, {"units": "1", "long_name": "strain at the "
                                 "peak, beam-particle over LEM"}),
    }
