"""The splitting test against the direct tensile test (figure ``brazilian``): per point of the
other dims the Brazilian disk's splitting strength ``2 P_max / (pi D)`` over the direct
tensile strength of the same lattice, seed by seed, and its mean and standard error over the
seeds. The sweep varies ``loading.mode`` over tension and brazilian (the disk is cut from the
same lattice: lattice.shape auto)."""

from __future__ import annotations

import numpy as np

DIM = "mode"


def splitting_ratio(dims, shape, coords, runs, point):
    """``splitting_ratio`` per point (dims but the mode) and its seeds' mean and SE."""
    axis = dims.index(DIM)
    modes = [str(m) for m in coords[DIM]]
    if not {"tension", "brazilian"} <= set(modes):
        raise ValueError("figure brazilian: the sweep must vary loading.mode over tension and "
                         f"brazilian; got {modes}")
    rest = tuple(d for k, d in enumerate(dims) if k != axis)
    rest_shape = tuple(s for k, s in enumerate(shape) if k != axis)
    ratio = np.full(rest_shape, np.nan)
    for rix in np.ndindex(rest_shape):
        def run(mode):
            return runs[point[rix[:axis] + (modes.index(mode),) + rix[axis:]]]
        direct = abs(float(run("tension")["failure_stress"]))
        ratio[rix] = float(run("brazilian")["tensile_strength"]) / direct
    seed = rest.index("seed")
    n = np.sum(np.isfinite(ratio), axis=seed)
    mean = np.nanmean(ratio, axis=seed)
    se = np.nanstd(ratio, axis=seed, ddof=1) / np.sqrt(n) if ratio.shape[seed] > 1 else \
        np.full(mean.shape, np.nan)
    over = tuple(d for d in rest if d != "seed")
    long = "splitting strength 2 P_max / (pi D) over the direct tensile strength"
    return {"splitting_ratio": (rest, ratio, {"units": "1", "long_name": long}),
            "splitting_ratio_mean": (over, mean, {"units": "1", "long_name": long +
                                                  ", mean over seeds"}),
            "splitting_ratio_se": (over, se, {"units": "1", "long_name": "standard error of "
                                              "the mean ratio"})}, {}
