"""The size effect of notched beams in three-point bending (figure ``size_effect``).

Bazant's size-effect law for geometrically similar notched beams, sigma_N = B f_t /
sqrt(1 + D / D0), is fitted by his linear regression: 1 / sigma_N^2 = A + C D with
B f_t = 1 / sqrt(A) and D0 = A / C (Bazant & Planas, *Fracture and size effect in concrete*,
ch. 1; docs/running.md). sigma_N is the flexural strength of each run, D its depth in
spacings (eq. 2: sqrt(3)/2 N_y); every seed's point enters the regression, and the parameters'
standard errors follow from the regression's by first-order propagation. Beams far larger
than D0 give a non-positive intercept: the law's two parameters are then not determined, and
the power-law slope (and the LEFM coefficient) say what the data do."""

from __future__ import annotations

import numpy as np

def fit_size_effect(depth: np.ndarray, sigma: np.ndarray) -> dict:
    """Bazant's law by linear regression of 1/sigma^2 on D: sigma0 = B f_t and D0 with their
    standard errors, and the relative rms of sigma about it; NaN for both when the intercept A
    is not positive (the points lie on the LEFM asymptote, D >> D0, where only
    sigma0^2 D0 = 1/C is determined). Always: the power-law slope of log sigma on log D with
    its standard error (-1/2 in the LEFM regime, 0 in the strength regime)."""
    nan = float("nan")
    ok = np.isfinite(sigma) & (sigma > 0)
    x, s = depth[ok], sigma[ok]
    out = {k: nan for k in ("sigma0", "sigma0_se", "d0", "d0_se", "rms", "slope", "slope_se",
                            "lefm_coefficient")}
    if np.unique(x).size < 2 or x.size < 3:
        return out
    (a, c), cov = _regression(x, 1.0 / s ** 2)
    (_, slope), cov_log = _regression(np.log(x), np.log(s))
    out.update(slope=float(slope), slope_se=float(np.sqrt(cov_log[1, 1])),
               lefm_coefficient=float(1 / np.sqrt(c)) if c > 0 else nan)
    if a > 0 and c > 0:
        sigma0, d0 = 1 / np.sqrt(a), a / c
        g_sigma = np.array([-0.5 * a ** -1.5, 0.0])  # first-order propagation
        g_d0 = np.array([1 / c, -a / c ** 2])
        model = sigma0 / np.sqrt(1 + x / d0)
        out.update(sigma0=float(sigma0), sigma0_se=float(np.sqrt(g_sigma @ cov @ g_sigma)),
                   d0=float(d0), d0_se=float(np.sqrt(g_d0 @ cov @ g_d0)),
                   rms=float(np.sqrt(np.mean((s / model - 1) ** 2))))
    return out


def _regression(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least squares y = b0 + b1 x: the coefficients and their covariance."""
    design = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    dof = max(x.size - 2, 1)
    s2 = float(np.sum((y - design @ coef) ** 2)) / dof
    return coef, s2 * np.linalg.inv(design.T @ design)


def size_effect_fit(dims, shape, coords, runs, point):
    """The dataset's depth coordinate (eq. 2's L_y of each size, the beams loaded along y)
    and the law's parameters over every point."""
    cells = list(np.ndindex(shape))
    depth = np.array([float(runs[point[ix]].attrs["L_y"]) for ix in cells])
    sigma = np.array([float(runs[point[ix]]["flexural_strength"]) for ix in cells])
    by_nx = dict(zip((point[ix][0] for ix in cells), depth))
    fit = fit_size_effect(depth, sigma)
    units = "force / length (2D stress, unit thickness)"
    variables = {
        "depth": (("nx",), np.array([by_nx[n.item()] for n in coords["nx"]]),
                  {"units": "length", "long_name": "beam depth D (eq. 2: sqrt(3)/2 N_y a)"}),
        "size_effect_sigma0": ((), fit["sigma0"], {"units": units, "long_name": "B f_t of "
                               "Bazant's law sigma_N = B f_t / sqrt(1 + D/D0)"}),
        "size_effect_sigma0_se": ((), fit["sigma0_se"], {"units": units,
                                  "long_name": "standard error of B f_t"}),
        "size_effect_d0": ((), fit["d0"], {"units": "length", "long_name": "D0 of Bazant's "
                           "law (the transitional size)"}),
        "size_effect_d0_se": ((), fit["d0_se"], {"units": "length",
                              "long_name": "standard error of D0"}),
        "size_effect_rms": ((), fit["rms"], {"units": "1", "long_name": "relative rms of "
                            "sigma_N about the fitted law"}),
        "size_effect_slope": ((), fit["slope"], {"units": "1", "long_name": "slope of log "
                              "sigma_N against log D (LEFM: -1/2; strength: 0)"}),
        "size_effect_slope_se": ((), fit["slope_se"], {"units": "1",
                                 "long_name": "standard error of the slope"}),
        "size_effect_lefm": ((), fit["lefm_coefficient"], {"units": f"{units} length^1/2",
                             "long_name": "sigma_N sqrt(D) on the LEFM asymptote, 1/sqrt(C)"}),
    }
    return variables, {}
