"""Calibration (figure ``calibrate``; issue 33 item 3; docs/experiments.md): the facets'
tensile strength f_t and fracture energy G_F fitted to a shipped experiment's load-CMOD curve
by least squares over lattice runs, then other sizes of the same test predicted with the
fitted values.

The sweep's points are a design: facet beams of the experiment's geometry over a grid of
``element.threshold`` x ``element.fracture_energy`` (at least three values each). Per
observable (the peak and the loads at the post-peak openings of lem.studies.experiment), the
log of the lattice's value is a quadratic response surface in x = (log f_t / f_t,pub,
log G_F / G_F,pub) fitted over the grid's runs (a lattice's peak is a saw-tooth function of its
parameters: the surface smooths the 1-2 % jitter a finite-difference Gauss-Newton trips on).
The fit minimises sum_k ((s_k(x) - log m_k) / w_k)^2 inside the grid (no extrapolation),
m_k the measured band's middle, w_k^2 = sigma_k^2 + e_k^2 with sigma_k the band's half-width in
log, log(high/low) / 2, and e_k the surface's own error (its leave-one-out residual); the
covariance is (J^T J)^-1 times max(1, chi^2 / dof), the Particle Data Group's scale factor: the
scatter's, widened where the misfit exceeds it. The prediction job
(lem.studies.calibrate_predict) then runs the lattice at the fitted values (the fitted size:
the check that the surface did not mislead) and at the other sizes, with two probes per size
(each parameter moved by ``step`` in log) for the prediction's standard error by first-order
propagation."""

from __future__ import annotations

import numpy as np

from .experiment import OPENINGS, shipped_test

OBSERVABLES = ("peak",) + tuple(f"load at {w:g} mm past the peak" for w in OPENINGS)
PARAMETERS = ("element.threshold", "element.fracture_energy")  # f_t, G_F of the facets
TERMS = ("1", "x1", "x2", "x1^2", "x2^2", "x1 x2")  # the quadratic surface's monomials
MIN_LEVELS = 3  # values of each fitted key: a quadratic surface needs three
DEFAULT_STEP = 0.1  # the prediction probes' move in log


def quadratic(x: np.ndarray) -> np.ndarray:
    """Design matrix of the full quadratic in two variables (rows of x)."""
    a, b = x[:, 0], x[:, 1]
    return np.column_stack([np.ones_like(a), a, b, a * a, b * b, a * b])


def _quadratic_gradient(x: np.ndarray) -> np.ndarray:
    """d(design row)/dx at one point x, shape (6, 2)."""
    a, b = x
    return np.array([[0, 0], [1, 0], [0, 1], [2 * a, 0], [0, 2 * b], [b, a]], float)


def surface(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, float]:
    """A quadratic response surface y(x) by least squares over finite rows: its
    coefficients and its leave-one-out rms residual (NaN coefficients if fewer than seven
    finite rows: no residual is left to judge it by)."""
    ok = np.isfinite(y)
    if ok.sum() < 7:
        return np.full(6, np.nan), float("nan")
    design = quadratic(x[ok])
    coef, *_ = np.linalg.lstsq(design, y[ok], rcond=None)
    hat = design @ np.linalg.pinv(design.T @ design) @ design.T
    loo = (y[ok] - design @ coef) / (1 - np.clip(np.diag(hat), None, 1 - 1e-12))
    return coef, float(np.sqrt(np.mean(loo ** 2)))


def fit(x: np.ndarray, y: np.ndarray, target: np.ndarray, sigma: np.ndarray) -> dict:
    """Fit x = (log f_t ratio, log G_F ratio) so that the surfaces of y (rows: runs, columns:
    observables, log) meet the log targets with weights 1 / sigma, inside the box of x.
    Observables with too few finite runs for a surface are left out (``used`` says which)."""
    from scipy.optimize import least_squares

    coefs, loo = zip(*(surface(x, y[:, k]) for k in range(y.shape[1])))
    coefs, loo = np.array(coefs), np.array(loo)
    used = np.isfinite(coefs).all(axis=1) & np.isfinite(target) & (sigma > 0)
    weight = np.sqrt(sigma ** 2 + np.nan_to_num(loo) ** 2)  # the surface's error too
    n = int(used.sum())
    if n <= x.shape[1]:
        raise ValueError(f"calibration: {n} observables have a response surface (a finite "
                         f"value in at least seven runs) and a measured value; a fit of "
                         f"{x.shape[1]} parameters needs more")
    low, high = x.min(axis=0), x.max(axis=0)

    def residual(p):
        return (quadratic(p[None])[0] @ coefs[used].T - target[used]) / weight[used]

    start = x[np.argmin([np.sum(residual(p) ** 2) for p in x])]
    sol = least_squares(residual, start, bounds=(low, high), method="trf", xtol=1e-12,
                        ftol=1e-12, gtol=1e-12)
    p = sol.x
    jac = (_quadratic_gradient(p).T @ coefs[used].T).T / weight[used][:, None]
    chi2 = float(np.sum(residual(p) ** 2))
    dof = n - x.shape[1]
    # the scatter's covariance, scaled up (never down) by a misfit larger than the weights
    # allow: the Particle Data Group's scale factor, max(1, chi^2 / dof)
    cov = np.linalg.inv(jac.T @ jac) * max(1.0, chi2 / dof)
    span = np.maximum(high - low, 1e-300)
    edge = (np.abs(p - low) < 1e-6 * span) | (np.abs(p - high) < 1e-6 * span)
    return {"x": p, "cov": cov, "chi2": chi2, "dof": dof, "used": used, "loo": loo,
            "weight": weight,
            "surface": np.where(used, quadratic(p[None])[0] @ np.nan_to_num(coefs).T,
                                np.nan), "at_edge": edge,
            "coefs": coefs}


def measured(exp) -> tuple[np.ndarray, np.ndarray]:
    """The band's middle (N) at each observable and its half-width in log."""
    low, high = [exp.peak_band()[0]], [exp.peak_band()[1]]
    band_cmod, band_low, band_high = exp.band()
    for w in OPENINGS:
        inside = w <= band_cmod.max()
        low.append(float(np.interp(w, band_cmod, band_low)) if inside else np.nan)
        high.append(float(np.interp(w, band_cmod, band_high)) if inside else np.nan)
    low, high = np.array(low), np.array(high)
    return 0.5 * (low + high), 0.5 * np.log(high / low)


def observed(exp, run) -> tuple[np.ndarray, list[str]]:
    """A run's observables (N): its peak and its loads at OPENINGS past it (NaN: unreached),
    with their classes against the band (lem.reference.experiments.compare's)."""
    from ..reference.experiments import compare

    mine = compare(exp, run.cmod.values, run.bending_load.values, OPENINGS)
    values = np.array([mine["peak"]] + [row[1] for row in mine["openings"]])
    return values, [mine["peak_class"]] + [row[5] for row in mine["openings"]]


def calibration_fit(dims, shape, coords, runs, point):
    """The sweep's collect hook: each run's observables, the fit and its uncertainty."""
    levels = {d: len(coords[d]) for d in ("threshold", "fracture_energy") if d in dims}
    if len(levels) != 2 or min(levels.values()) < MIN_LEVELS:
        raise ValueError("figure 'calibrate': the sweep varies the fitted keys over a grid, "
                         f"vary: {{{', '.join(PARAMETERS)}}} with at least {MIN_LEVELS} values "
                         f"each; got {levels or 'neither'}")
    exp, rows, xs = None, [], []
    for ix in np.ndindex(shape):
        run = runs[point[ix]]
        beam, exp = shipped_test(run, "calibrate", exp)
        rows.append(observed(exp, run)[0])
        xs.append([np.log(beam[7] / exp.tensile_strength),
                   np.log(beam[8] / exp.fracture_energy)])
    obs = np.array(rows)
    middle, sigma = measured(exp)
    with np.errstate(invalid="ignore", divide="ignore"):
        result = fit(np.array(xs), np.log(obs), np.log(middle), sigma)
    se = np.sqrt(np.diag(result["cov"]))
    corr = result["cov"][0, 1] / (se[0] * se[1])
    values = np.exp(result["x"]) * [exp.tensile_strength, exp.fracture_energy]
    o = ("observable",)
    fitted = {"experiment": exp.name, "source": exp.source}
    variables = {
        "observed_load": (tuple(dims) + o, obs.reshape(shape + (len(OBSERVABLES),)),
                          {"units": "N", "long_name": "the run's peak and its loads at the "
                           "openings past it (NaN: unreached)"}),
        "measured_load": (o, middle, {"units": "N", "long_name": "the measured band's middle "
                          "(peak: the middle of the specimens' peaks' interval)", **fitted}),
        "measured_log_half_width": (o, sigma, {"units": "1", "long_name": "the band's "
                                    "half-width, log(high / low) / 2"}),
        "fit_weight": (o, result["weight"], {"units": "1", "long_name": "the fit's weight, "
                       "sqrt(half-width^2 + the surface's leave-one-out error^2), in log"}),
        "surface_load": (o, np.exp(result["surface"]), {"units": "N", "long_name": "the "
                         "response surface at the fitted values"}),
        "surface_loo_error": (o, result["loo"], {"units": "1", "long_name": "the response "
                              "surface's leave-one-out rms residual, in log"}),
        "surface_coefficient": (o + ("term",), result["coefs"], {"units": "1", "long_name":
                                "the response surface log(load / N) = c . (1, x1, x2, x1^2, "
                                "x2^2, x1 x2), x = (log f_t / f_t,pub, log G_F / G_F,pub)"}),
        "used_in_fit": (o, result["used"].astype(np.int8), {"units": "1", "long_name": "1: "
                        "the observable entered the fit"}),
        "fitted_tensile_strength": ((), values[0], {"units": "MPa", "long_name": "the facets' "
                                    "f_t fitted (element.threshold)", **fitted}),
        "fitted_fracture_energy": ((), values[1], {"units": "N/mm", "long_name": "the facets' "
                                   "G_F fitted (element.fracture_energy)", **fitted}),
        "fitted_tensile_strength_se": ((), se[0], {"units": "1", "long_name": "standard error "
                                       "of log f_t (relative)"}),
        "fitted_fracture_energy_se": ((), se[1], {"units": "1", "long_name": "standard error "
                                      "of log G_F (relative)"}),
        "fit_correlation": ((), corr, {"units": "1", "long_name": "correlation of log f_t "
                            "and log G_F in the fit"}),
        "fit_chi2": ((), result["chi2"], {"units": "1", "long_name": "weighted squared misfit "
                     "at the fit", "dof": result["dof"]}),
        "fit_at_design_edge": (("parameter",), result["at_edge"].astype(np.int8),
                               {"units": "1", "long_name": "1: the fitted value is on the "
                                "design grid's edge (the optimum may lie outside it)"}),
        "fit_covariance": (("parameter", "parameter_"), result["cov"],
                           {"units": "1", "long_name": "covariance of (log f_t, log G_F)"}),
    }
    extra = {"observable": ("observable", np.array(OBSERVABLES), {"long_name": "what is "
                            "compared"}),
             "term": ("term", np.array(TERMS), {"long_name": "the surface's monomial"}),
             "parameter": ("parameter", np.array(PARAMETERS), {"long_name": "fitted key"}),
             "parameter_": ("parameter_", np.array(PARAMETERS), {"long_name": "fitted key"})}
    return variables, extra
