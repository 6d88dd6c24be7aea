"""The experiment figure (figure ``experiment``; the comparison is lem.studies.experiment)."""

from __future__ import annotations

import json

import numpy as np

from ..reference.experiments import experiment
from .plotting import draw_lattice, plt, save_figure
from .size_effect import facet_beam


def plot_experiment(ds, runs, path_png, path_pdf, title):
    """(a) load against CMOD: the measured band, every run (a prediction solid, another
    material dotted), the cohesive crack of the first point's beam; (b) the peak's and the
    post-peak loads' errors against the band's middle, the band's own extent as bars; (c) the
    first run's crack."""
    exp = experiment(ds.peak_error.attrs["experiment"])
    cmod, low, high = exp.band()
    fig = plt.figure(figsize=(14, 4.2), layout="constrained")
    grid = fig.add_gridspec(1, 3, width_ratios=(1.2, 1, 1.2))
    ax = fig.add_subplot(grid[0])
    ax.fill_between(cmod, low, high, color="0.8", label=f"measured: {exp.name}")
    for k, run in enumerate(runs):
        mine = exp.is_published(facet_beam(run, "experiment")[5:9])
        lat = json.loads(run.attrs["scene"])["lattice"]
        ax.plot(run.cmod.values, np.abs(run.bending_load.values), "-" if mine else ":",
                lw=0.8, color=f"C{k % 10}", label=f"lattice, h = {lat['spacing']:g} mm, seed "
                f"{lat['seed']}" + ("" if mine else " (not the published material)"))
    if ds.cohesive_load.size:  # none for a notch off mid-span
        ax.plot(ds.cohesive_cmod.values, ds.cohesive_load.values, "--", color="k",
                label="cohesive crack, same material (not the lattice)")
    ax.set_xlim(0, 1.05 * cmod.max())
    ax.set_xlabel("CMOD [mm]")
    ax.set_ylabel("load P [N]")
    ax.legend(fontsize=6)
    ax = fig.add_subplot(grid[1])
    openings = ds.opening.values
    names = ["peak"] + [f"w = {w:g}" for w in openings]
    mid = [0.5 * (float(ds.measured_peak_low) + float(ds.measured_peak_high))]
    mid += list(0.5 * (ds.measured_low.values + ds.measured_high.values))
    lows = [float(ds.measured_peak_low)] + list(ds.measured_low.values)
    highs = [float(ds.measured_peak_high)] + list(ds.measured_high.values)
    x = np.arange(len(names))
    ax.vlines(x, np.array(lows) / mid - 1, np.array(highs) / mid - 1, color="0.6", lw=6,
              label="measured scatter")
    lattice = np.column_stack([ds.peak_error.values.ravel(),
                               ds.post_peak_error.values.reshape(-1, openings.size)])
    cohesive = np.column_stack([ds.cohesive_peak_error.values.ravel(),
                                ds.cohesive_post_peak_error.values.reshape(-1, openings.size)])
    for row in lattice:
        ax.plot(x, row, "o", color="C0", ms=3)
    ax.plot([], [], "o", color="C0", ms=3, label="lattice, every point")
    if np.isfinite(cohesive[0]).any():
        ax.plot(x, cohesive[0], "x", color="k", label="cohesive crack")
    ax.axhline(0, color="0.3", lw=0.6)
    ax.set_xticks(x, names, fontsize=7)
    ax.set_ylabel("error against the band's middle")
    ax.legend(fontsize=6)
    if runs:
        draw_lattice(fig.add_subplot(grid[2]), runs[0],
                     f"{int((runs[0].broken_step >= 0).sum())} broken")
    save_figure(fig, path_png, path_pdf, f"{title}: {exp.name} predicted")
