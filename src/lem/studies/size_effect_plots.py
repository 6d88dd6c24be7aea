"""The size-effect figure (figure ``size_effect``; the fit is lem.studies.size_effect)."""

from __future__ import annotations

import numpy as np

from .plotting import save_figure, study_figure
from .size_effect import size_ratio


def log_axes(ax, xlabel: str, ylabel: str) -> None:
    """Both size-effect panels (a): log-log, labelled, the legend small."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)


def plot_size_effect(ds, runs, path_png, path_pdf, title):
    """(a) sigma_N against D on log-log axes: every seed, the means, Bazant's law and its two
    asymptotes (strength: sigma0; LEFM: slope -1/2); (b) the first seed's load against
    deflection at every depth; (c) the largest beam's crack."""
    sigma = ds.flexural_strength
    sigma = sigma.squeeze([d for d in sigma.dims if d not in ("nx", "seed")
                           and sigma.sizes[d] == 1], drop=True)  # one seed keeps its dim
    depth = ds.depth.values
    fig, ax = study_figure(ds, runs, "deflection_ratio", "bending_load",
                           lambda sc: f"N_x = {sc['lattice']['nx']}",
                           lambda sc: sc["lattice"]["nx"], width_ratios=(1, 1, 1.4))
    for seed in sigma.seed.values:
        ax.plot(depth, sigma.sel(seed=seed).values, "o", color="0.6", ms=3)
    ax.plot(depth, sigma.mean("seed").values, "s", color="k", label="mean over seeds")
    s0, d0 = float(ds.size_effect_sigma0), float(ds.size_effect_d0)
    grid = np.geomspace(depth.min() / 2, depth.max() * 2, 100)
    if np.isfinite(s0):
        ax.plot(grid, s0 / np.sqrt(1 + grid / d0), "-", color="C0",
                label=f"Bazant: B f_t = {s0:.3g} ± {float(ds.size_effect_sigma0_se):.2g}, "
                      f"D0 = {d0:.3g} ± {float(ds.size_effect_d0_se):.2g}")
        ax.axhline(s0, ls=":", color="C0", lw=0.8)
    lefm = float(ds.size_effect_lefm)
    if np.isfinite(lefm):
        ax.plot(grid, lefm / np.sqrt(grid), ls="--", color="C0", lw=0.8,
                label="LEFM asymptote: D^-1/2")
    ax.plot([], [], " ", label=f"slope {float(ds.size_effect_slope):.3f} ± "
                               f"{float(ds.size_effect_slope_se):.3f}")
    log_axes(ax, "depth D (spacings)", "nominal strength sigma_N = 3 P S / (2 h^2)")
    save_figure(fig, path_png, path_pdf, title)


def plot_size_effect_material(ds, runs, path_png, path_pdf, title):
    """(a) sigma_N / f_t against D / l_ch, log-log: every seed, the cohesive crack of the same
    beams (lem.reference.cohesive_beam), Bazant's law fitted to each; (b) the first seed's
    load against CMOD at every size; (c) the most brittle beam's crack."""
    fig, ax = study_figure(ds, runs, "cmod", "bending_load",
                           lambda sc: f"D / l_ch = {size_ratio(sc):.3g}", size_ratio)
    x, y = ds.size_ratio.values.ravel(), ds.strength_ratio.values.ravel()
    ax.plot(x, y, "o", color="k", ms=4, label="lattice (facets), every seed")
    ax.plot(ds.cohesive_size_ratio.values, ds.cohesive_curve_strength_ratio.values, "-",
            color="C3", label="cohesive crack, same beams (not the lattice)")
    ax.plot(x, ds.cohesive_strength_ratio.values.ravel(), "x", color="C3")
    ax.axhline(3.0, ls="--", color="0.5", lw=0.8, label="plastic hinge: 3 f_t")
    grid = np.geomspace(np.nanmin(x) / 2, np.nanmax(x) * 2, 100)
    for prefix, color, who in (("", "C0", "lattice"), ("cohesive_", "C3", "cohesive")):
        b, d0 = float(ds[f"{prefix}bazant_b"]), float(ds[f"{prefix}bazant_d0"])
        if np.isfinite(b):
            ax.plot(grid, b / np.sqrt(1 + grid / d0), ":", color=color,
                    label=f"Bazant, {who}: B = {b:.3g} ± {float(ds[f'{prefix}bazant_b_se']):.2g}"
                          f", D0 = {d0:.3g} ± {float(ds[f'{prefix}bazant_d0_se']):.2g} l_ch")
    ratio = ds.peak_over_cohesive.values
    ax.plot([], [], " ", label=f"lattice / cohesive peak: {np.nanmin(ratio):.3f} ... "
                               f"{np.nanmax(ratio):.3f}")
    log_axes(ax, "D / l_ch  (l_ch = E G_F / f_t^2)", "sigma_N / f_t = 3 P S / (2 t h^2 f_t)")
    save_figure(fig, path_png, path_pdf, title)
