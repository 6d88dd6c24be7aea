"""The Brazilian figure (figure ``brazilian``; the ratio is lem.studies.brazilian)."""

from __future__ import annotations

import json

import numpy as np

from .plotting import draw_curves, draw_lattice, first_seed, save_figure

# the regular spring lattice's ratio when the disk's centre fails first (strain criterion,
# load along y; docs/running.md): 2P/(pi D) = E eps_c / 2 against the direct 3 E eps_c / 2
CENTRE_RATIO = 1.0 / 3.0


def plot_brazilian(ds, runs, path_png, path_pdf, title):
    """(a) the splitting ratio per point, seeds and mean +- SE; (b) platen load against platen
    strain of the first seed's disks (the event method's full curve); (c, d) their cracks."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(13, 8), layout="constrained")
    grid = fig.add_gridspec(2, 3)
    ax, cx = fig.add_subplot(grid[0, :2]), fig.add_subplot(grid[0, 2])
    mean, se = ds.splitting_ratio_mean, ds.splitting_ratio_se
    other = [d for d in mean.dims]
    labels, values, errors, seeds = [], [], [], []
    for ix in np.ndindex(mean.shape):
        sel = {d: mean[d].values[i] for d, i in zip(other, ix)}
        labels.append(", ".join(f"{d} {v}" for d, v in sel.items()))
        values.append(float(mean.sel(sel)))
        errors.append(float(se.sel(sel)) if np.isfinite(float(se.sel(sel))) else 0.0)
        seeds.append(np.atleast_1d(ds.splitting_ratio.sel(sel).values))
    pos = np.arange(len(labels))
    ax.bar(pos, values, yerr=errors, color="C0", alpha=0.6, capsize=3)
    for p, s in zip(pos, seeds):
        ax.plot(np.full(s.size, p), s, "k.", ms=3)
    ax.axhline(CENTRE_RATIO, color="C3", ls="--", lw=0.8,
               label="centre first, regular springs, load along y: 1/3")
    ax.set_xticks(pos, labels, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("splitting / direct tensile strength")
    ax.legend(fontsize=7)
    first = [r for r in first_seed(ds, runs) if "tensile_strength" in r]  # the disks

    def label(sc):
        return (f"alpha {sc['lattice']['alpha']:g}, axis {sc['loading']['axis']}, "
                f"particles {sc['packing']['particles']}")

    draw_curves(cx, first, "platen_strain", "platen_load", label)
    for k, run in enumerate(first[:3]):
        draw_lattice(fig.add_subplot(grid[1, k]), run,
                     f"{label(json.loads(run.attrs['scene']))}: "
                     f"{int((run.broken_step >= 0).sum())} broken")
    save_figure(fig, path_png, path_pdf, title)
