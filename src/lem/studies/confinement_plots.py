"""The confinement figure (figure ``confinement``; the envelope is lem.studies.confinement)."""

from __future__ import annotations

import numpy as np

from .confinement import DIM
from .plotting import save_figure, study_figure


def plot_confinement(ds, runs, path_png, path_pdf, title):
    """(a) |sigma_peak| against the confining pressure, every seed and the mean, per alpha,
    with the fitted envelope; (b) the first seed's stress-strain curves; (c) the crack at the
    highest pressure."""
    peak = np.abs(ds.failure_stress)
    p = ds[DIM].values
    fig, ax = study_figure(
        ds, runs, "strain", "stress",
        lambda sc: f"alpha {sc['lattice']['alpha']:g}, p = {sc['loading']['confinement']:g}",
        lambda sc: (sc["loading"]["confinement"], sc["lattice"]["alpha"]))
    for k, alpha in enumerate(ds.alpha.values):
        one = peak.sel(alpha=alpha)
        one = one.squeeze([d for d in one.dims if d not in (DIM, "seed")
                           and one.sizes[d] == 1], drop=True)  # one seed keeps its dim
        for seed in one.seed.values:
            ax.plot(p, one.sel(seed=seed).values, "o", color=f"C{k}", ms=3, alpha=0.5)
        slope = float(ds.envelope_slope.sel(alpha=alpha).squeeze())
        q0 = float(ds.envelope_q0.sel(alpha=alpha).squeeze())
        se = float(ds.envelope_slope_se.sel(alpha=alpha).squeeze())
        ax.plot(p, q0 + slope * p, "-", color=f"C{k}",
                label=f"alpha = {alpha:g}: slope {slope:.2f} ± {se:.2f}")
    ax.set_xlabel("confining pressure p")
    ax.set_ylabel("|peak axial stress|")
    ax.legend(fontsize=7)
    save_figure(fig, path_png, path_pdf, title)
