"""The resolution a granular scene needs (figure ``resolution``): one packing (packing.file)
meshed at several ``packing.diameter_nodes`` (d/a: lattice spacings per mean diameter), each
compared with the finest. Lengths are compared in mean diameters, so that meshes of different
spacings meet on the packing's own scale."""

from __future__ import annotations

import json

import numpy as np

from ..post.measure import crack_distance
from .granular import crack_midpoints, pair_forces, pearson

DIM = "diameter_nodes"


def crack_distance_diameters(run_a, run_b, d_a: float, d_b: float) -> tuple[float, float]:
    """Mean and Hausdorff distance between two cracks in mean particle diameters
    (lem.post.measure.crack_distance; each run's midpoints over its own diameter, d spacings
    of its lattice: the same length in a scene with units, a larger one in lattice units)."""
    def diameter(run, nodes):
        return nodes * json.loads(run.attrs["scene"])["lattice"]["spacing"]

    return crack_distance(crack_midpoints(run_a) / diameter(run_a, d_a),
                          crack_midpoints(run_b) / diameter(run_b, d_b))


def resolution_metrics(dims, shape, coords, runs, point):
    """Per point, its gaps to the finest resolution of the same other coordinates."""
    axis = dims.index(DIM)
    finest = shape[axis] - 1
    d = coords[DIM]
    out = {k: np.full(shape, np.nan) for k in ("young_modulus_error", "strength_error",
                                                "force_pearson", "crack_distance_diameters",
                                                "crack_hausdorff_diameters")}
    for ix in np.ndindex(shape):
        ref_ix = ix[:axis] + (finest,) + ix[axis + 1:]
        run, ref = runs[point[ix]], runs[point[ref_ix]]
        for name, key in (("young_modulus_error", "young_modulus"),
                          ("strength_error", "failure_stress")):
            out[name][ix] = float(run[key]) / float(ref[key]) - 1
        out["force_pearson"][ix] = pearson(pair_forces(run), pair_forces(ref))[0]
        out["crack_distance_diameters"][ix], out["crack_hausdorff_diameters"][ix] = \
            crack_distance_diameters(run, ref, float(d[ix[axis]]), float(d[finest]))
    finest_text = f"{float(d[finest]):g} spacings per diameter"
    attrs = {"young_modulus_error": ("1", f"E / E at the finest resolution ({finest_text}) - 1"),
             "strength_error": ("1", "sigma_Y / sigma_Y at the finest resolution - 1"),
             "force_pearson": ("1", "Pearson correlation of the elastic normal contact forces "
                                    "with the finest resolution's, by particle pair"),
             "crack_distance_diameters": ("1", "mean distance between the crack and the finest "
                                               "resolution's, in mean particle diameters"),
             "crack_hausdorff_diameters": ("1", "Hausdorff distance between the crack and the "
                                                "finest resolution's, in mean particle "
                                                "diameters")}
    return {k: (dims, v, {"units": attrs[k][0], "long_name": attrs[k][1]})
            for k, v in out.items()}, {}
