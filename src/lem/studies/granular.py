"""Granular studies (sec. 5.3, 6): what a sweep measures on runs with particles: the force
densities of each point (Fig. 11), the distance between the cracks of two meshes (Fig. 8), the
LEM against the pair-wise models (sec. 6-7). Reads run results (the netCDF contract of
lem.result); the figures are in granular_plots.py, the registry of both in figures.py.

A sweep's extra variables come from a hook ``(dims, shape, coords, runs, point) ->
(variables, coords)``: ``point`` maps each index of the sweep's grid to its point (the key of
``runs``), ``variables`` are ``name -> (dims, values, attrs)``."""

from __future__ import annotations

import json

import numpy as np

from ..post.forces import PDF_EDGES, SIGNS, force_density, normalised
from ..post.measure import crack_distance as measure_crack_distance

# the run scalars a sweep collects when its runs hold contacts (lem.result)
GRANULAR_SCALARS = tuple(f"{q}_{s}" for s in SIGNS
                         for q in ("weak_fraction", "strong_decay", "contacts"))


def crack_midpoints(run) -> np.ndarray:
    """Midpoints (B, 2) of the broken elements of a run."""
    broken = run.broken_step.values >= 0
    i, j = run.node_i.values[broken], run.node_j.values[broken]
    x, y = run.x.values, run.y.values
    return 0.5 * np.column_stack([x[i] + x[j], y[i] + y[j]])


def crack_distance(run_a, run_b) -> tuple[float, float]:
    """Mean and Hausdorff distance between two runs' cracks, in lattice spacings
    (lem.post.measure.crack_distance of their broken elements' midpoints)."""
    spacing = json.loads(run_a.attrs["scene"])["lattice"]["spacing"]
    mean, hausdorff = measure_crack_distance(crack_midpoints(run_a), crack_midpoints(run_b))
    return mean / spacing, hausdorff / spacing


def force_densities(dims, shape, coords, runs, point):
    """Per point, the density of |f_n| / <|f_n|> of each sign at the first step (Fig. 11)."""
    dens = np.full(shape + (len(SIGNS), PDF_EDGES.size - 1), np.nan)
    for ix in np.ndindex(shape):
        f = first_forces(runs[point[ix]])
        for s, sign in enumerate(SIGNS):
            if normalised(f, sign).size:
                dens[ix][s] = force_density(f, sign)
    variables = {"force_density": (dims + ("sign", "force_bin"), dens, {
        "units": "1", "long_name": "probability density of |f_n| / <|f_n|> per sign, first "
        "step (Fig. 11)"})}
    return variables, {
        "sign": ("sign", list(SIGNS), {"units": "1", "long_name": "sign of the normal force"}),
        "force_bin": ("force_bin", 0.5 * (PDF_EDGES[1:] + PDF_EDGES[:-1]),
                      {"units": "1", "long_name": "bin centre of |f_n| / <|f_n|>"})}


def crack_distances(dims, shape, coords, runs, point):
    """Fig. 8: per point of the other dims, the distance between the cracks at the first and
    the last alpha."""
    if "alpha" not in dims or len(coords["alpha"]) < 2:
        return {}, {}
    a = dims.index("alpha")
    rest = tuple(d for d in dims if d != "alpha")
    dist = np.full(tuple(s for k, s in enumerate(shape) if k != a), np.nan)
    far = np.full(dist.shape, np.nan)
    for ix in np.ndindex(dist.shape):
        lo = ix[:a] + (0,) + ix[a:]
        hi = ix[:a] + (shape[a] - 1,) + ix[a:]
        dist[ix], far[ix] = crack_distance(runs[point[lo]], runs[point[hi]])
    pair = f"the cracks at alpha = {coords['alpha'][0]:g} and {coords['alpha'][-1]:g} (Fig. 8)"
    return {"crack_distance": (rest, dist, {"units": "spacing",
                                            "long_name": f"mean distance between {pair}"}),
            "crack_hausdorff": (rest, far, {"units": "spacing",
                                            "long_name": f"Hausdorff distance between {pair}"})}, {}


COMPARED = ("beam-particle", "dem", "cohesive-dem")  # the pair-wise models, each against the LEM


def first_forces(run) -> np.ndarray:
    """The contacts' normal forces at the first equilibrium; empty for a run that has none
    (its solver did not converge: there is no state to read them from, and a sweep's
    statistics take NaN for it rather than stop)."""
    return run.elastic_normal_force.values if "elastic_normal_force" in run else np.zeros(0)


def pair_forces(run) -> dict:
    """(particle_i, particle_j) -> normal force at the first step ({} without one)."""
    forces = first_forces(run)
    if not forces.size:
        return {}
    return dict(zip(zip(run.particle_i.values.tolist(), run.particle_j.values.tolist()),
                    forces.tolist()))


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


def model_comparison(dims, shape, coords, runs, point):
    """The LEM against the pair-wise models on the same packing (sec. 6-7), per point of the
    other dims: Pearson correlation of the normal forces matched by particle pair, the KS
    distance of the compressive force distributions, the common pairs; and DEM against the
    beam-particle model (the cross-check of the two pair-wise models)."""
    if "model_type" not in dims:
        return {}, {}
    k = dims.index("model_type")
    kinds = [str(v) for v in coords["model_type"]]
    if "lattice" not in kinds:
        return {}, {}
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
        f_lem = normalised(first_forces(lem), "compression")
        for c, kind in enumerate(COMPARED):
            if kind in kinds:
                other = run_of(kind)
                r[ix][c], common[ix][c] = pearson(ref, pair_forces(other))
                ks[ix][c] = ks_distance(f_lem, normalised(first_forces(other), "compression"))
        if all(kind in kinds for kind in COMPARED):
            cross[ix] = pearson(pair_forces(run_of("beam-particle")),
                                pair_forces(run_of("dem")))[0]
    dims_c = rest + ("compared_model",)
    compared = {"compared_model": ("compared_model", list(COMPARED), {
        "units": "1", "long_name": "pair-wise model compared with the LEM (model.type)"})}
    return {
        "pearson": (dims_c, r, {"units": "1", "long_name": "Pearson correlation of the normal "
                                "forces matched by particle pair, against the LEM (first step)"}),
        "ks_distance": (dims_c, ks, {"units": "1", "long_name": "Kolmogorov-Smirnov distance "
                                     "of |f_n|/<|f_n|> in compression, against the LEM"}),
        "common_pairs": (dims_c, common, {"units": "1", "long_name": "particle pairs in both"}),
        "pearson_dem_vs_beam_particle": (rest, cross, {
            "units": "1", "long_name": "Pearson correlation of the normal forces of LAMMPS's "
            "DEM against the beam-particle model (the same bonds)"}),
    }, compared


def failure_comparison(dims, shape, coords, runs, point):
    """The beam-particle model's failure against the LEM's on the same notched sample (sec. 7):
    per point of the other dims, the distance between the two cracks (broken bonds' midpoints,
    between the two centres, against broken elements' midpoints) and the ratios of the peak
    stress and of the strain at the peak (beam-particle over LEM)."""
    if "model_type" not in dims:
        return {}, {}
    k = dims.index("model_type")
    kinds = [str(v) for v in coords["model_type"]]
    if not {"lattice", "beam-particle"} <= set(kinds):
        return {}, {}
    rest = tuple(d for d in dims if d != "model_type")
    rest_shape = tuple(n for i, n in enumerate(shape) if i != k)
    dist, stress, strain = (np.full(rest_shape, np.nan) for _ in range(3))
    for ix in np.ndindex(rest_shape):
        lem = runs[point[ix[:k] + (kinds.index("lattice"),) + ix[k:]]]
        bp = runs[point[ix[:k] + (kinds.index("beam-particle"),) + ix[k:]]]
        dist[ix] = crack_distance(lem, bp)[0]
        stress[ix] = float(bp.failure_stress) / float(lem.failure_stress)
        strain[ix] = float(bp.failure_strain) / float(lem.failure_strain)
    return {
        "model_crack_distance": (rest, dist, {"units": "spacing", "long_name": "mean distance "
                                 "between the LEM's crack and the beam-particle model's"}),
        "failure_stress_ratio": (rest, stress, {"units": "1", "long_name": "peak stress, "
                                 "beam-particle over LEM"}),
        "failure_strain_ratio": (rest, strain, {"units": "1", "long_name": "strain at the "
                                 "peak, beam-particle over LEM"}),
    }, {}
