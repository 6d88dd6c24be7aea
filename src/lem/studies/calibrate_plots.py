"""The calibration figure (figure ``calibrate``; the fit and the predictions:
lem.studies.calibrate)."""

from __future__ import annotations

import numpy as np

from ..reference.experiments import experiment
from .calibrate import quadratic
from .plotting import plt, save_figure


def plot_calibrate(ds, runs, path_png, path_pdf, title, predictions):
    """(a) the design grid in (f_t, G_F) over the response surfaces' misfit, the fit and its
    one-standard-error ellipse; (b) the fitted test: the measured band, the design's runs
    (thin) and the run at the fitted values; (c) the peaks predicted at every scale with their
    standard errors, the measured peaks' interval at the fitted size."""
    exp = experiment(ds.measured_load.attrs["experiment"])
    f0, g0 = exp.tensile_strength, exp.fracture_energy
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), layout="constrained")
    ax = axes[0]
    x_grid = np.log(ds.threshold.values / f0)
    y_grid = np.log(ds.fracture_energy.values / g0)
    a, b = np.meshgrid(np.linspace(x_grid.min(), x_grid.max(), 60),
                       np.linspace(y_grid.min(), y_grid.max(), 60))
    points = np.column_stack([a.ravel(), b.ravel()])
    used = ds.used_in_fit.values.astype(bool)
    target, sigma = np.log(ds.measured_load.values), ds.fit_weight.values
    terms = quadratic(points)
    chi2 = np.zeros(len(points))
    for k in np.flatnonzero(used):
        chi2 += ((terms @ ds.surface_coefficient.values[k] - target[k]) / sigma[k]) ** 2
    design = ds.observed_load.isel(observable=0)
    grid_t = ds.threshold.broadcast_like(design).values.ravel()
    grid_g = ds.fracture_energy.broadcast_like(design).values.ravel()
    levels = np.quantile(chi2, [0.0, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0])
    shown = ax.contourf(np.exp(a) * f0, np.exp(b) * g0, chi2.reshape(a.shape),
                        levels=np.unique(levels), cmap="viridis_r")
    fig.colorbar(shown, ax=ax, label="weighted misfit chi^2 (surfaces)")
    ax.plot(grid_t, grid_g, "k.", ms=4, label="design runs")
    fit_t, fit_g = float(ds.fitted_tensile_strength), float(ds.fitted_fracture_energy)
    cov = ds.fit_covariance.values
    vals, vecs = np.linalg.eigh(cov)
    t = np.linspace(0, 2 * np.pi, 100)
    ring = vecs @ (np.sqrt(np.maximum(vals, 0))[:, None] * np.array([np.cos(t), np.sin(t)]))
    ax.plot(fit_t * np.exp(ring[0]), fit_g * np.exp(ring[1]), "r-", lw=1,
            label="fit +- 1 standard error")
    ax.plot(fit_t, fit_g, "r*", ms=10,
            label=f"f_t {fit_t:.2f} MPa +- {100 * float(ds.fitted_tensile_strength_se):.1f} %"
                  f", G_F {fit_g:.4f} N/mm +- {100 * float(ds.fitted_fracture_energy_se):.1f} %")
    ax.plot(f0, g0, "ws", mec="k", label="published material")
    ax.set_xlim(0.95 * min(grid_t.min(), f0), 1.05 * max(grid_t.max(), f0))
    ax.set_ylim(0.95 * min(grid_g.min(), g0), 1.05 * max(grid_g.max(), g0))
    ax.set_xlabel("facets' f_t [MPa]")
    ax.set_ylabel("facets' G_F [N/mm]")
    ax.legend(fontsize=6, loc="lower right", framealpha=0.8)
    ax = axes[1]
    cmod, low, high = exp.band()
    ax.fill_between(cmod, low, high, color="0.8", label=f"measured: {exp.name}")
    for run in runs:
        ax.plot(run.cmod.values, np.abs(run.bending_load.values), color="0.5", lw=0.4)
    ax.plot([], [], color="0.5", lw=0.4, label="design runs")
    for j, seed in enumerate(predictions.seed.values):
        c, load = predictions.cmod.values[0, j], predictions.bending_load.values[0, j]
        ax.plot(c, load, "-", color=f"C{j}", lw=1, label=f"fitted values, seed {seed}")
    ax.set_xlim(0, 1.05 * cmod.max())
    ax.set_xlabel("CMOD [mm]")
    ax.set_ylabel("load P [N]")
    ax.legend(fontsize=6)
    ax = axes[2]
    depth = predictions.depth.values
    peak = predictions.predicted_peak_load.values
    se = predictions.predicted_peak_se.values
    for j, seed in enumerate(predictions.seed.values):
        ax.errorbar(depth * (1 + 0.02 * j), peak[:, j], yerr=peak[:, j] * se[:, j], fmt="o",
                    color=f"C{j}", capsize=3, label=f"lattice, fitted values, seed {seed}")
    lo, hi = exp.peak_band()
    ax.vlines(exp.depth, lo, hi, color="0.5", lw=6, label="measured peaks (fitted)")
    d = np.linspace(exp.depth, depth.max(), 50)
    mid = 0.5 * (lo + hi)
    ax.plot(d, mid * d / exp.depth, ":", color="0.3", label="no size effect, P ~ D")
    ax.plot(d, mid * np.sqrt(d / exp.depth), "--", color="0.3", label="LEFM, P ~ D^1/2")
    ax.set_xlabel("beam depth D [mm]")
    ax.set_xlim(0, 1.1 * depth.max())
    ax.set_ylim(0, None)
    ax.set_ylabel("peak load [N]")
    ax.legend(fontsize=6)
    save_figure(fig, path_png, path_pdf, f"{title}: f_t and G_F fitted to {exp.name}, "
                "other sizes predicted")
