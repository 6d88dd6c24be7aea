"""The DEM variants against the LEM (figure ``dem_variants``, sec. 6): which DEM the paper's
Pearson 0.9 and "around 60 % weak forces" describe. The bonded-particle DEM (``dem``: LAMMPS
bpm/rotational, bending and shear, = the beam-particle model) and the pair-wise cohesive DEM
(``cohesive-dem``: normal and tangential springs, no bending) on the LEM's packings; the
Pearson correlations come from lem.studies.granular.model_comparison."""

from __future__ import annotations

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..post.forces import PDF_EDGES, normalised  # noqa: E402
from .granular import first_forces  # noqa: E402
from .granular_plots import MODEL_STYLE, by_fraction  # noqa: E402
from .plotting import save_figure  # noqa: E402

PAPER_PEARSON = 0.9  # sec. 6, Fig. 10
PAPER_WEAK = 0.6  # sec. 6, Fig. 11: "around 60 % of the contacts"


def _draw_per_fraction(ax, x, values, color, label, offset):
    """Every seed's value and the mean +- SE over the seeds, at each matrix fraction."""
    for k, xv in enumerate(x):
        v = values[k][np.isfinite(values[k])]
        ax.plot(np.full(v.size, k + offset), v, "o", color=color, alpha=0.35, ms=4)
        if v.size:
            se = v.std(ddof=1) / np.sqrt(v.size) if v.size > 1 else 0.0
            ax.errorbar(k + offset + 0.08, v.mean(), yerr=se, fmt="s", color=color, capsize=3,
                        label=label if k == 0 else None)
    ax.set_xticks(range(len(x)), [f"{xv:g}" for xv in x])
    ax.set_xlabel("matrix fraction of the pore space")


def plot_dem_variants(ds, runs, path_png, path_pdf, title):
    """(a) Pearson against the LEM per variant and matrix fraction, the paper's 0.9; (b, c)
    the weak fractions in compression and tension, the paper's 60 %; (d, e) the densities of
    |f_n| / <|f_n|> pooled over the seeds at the lowest matrix fraction (Fig. 11a, b); (f) the
    cost of each model."""
    x = ds.matrix_fraction.values
    kinds = [str(k) for k in ds.model_type.values]
    offsets = {k: 0.25 * (i - (len(kinds) - 1) / 2) for i, k in enumerate(kinds)}
    fig, axes = plt.subplots(2, 3, figsize=(17, 10), constrained_layout=True)
    ax = axes[0, 0]
    for kind in ds.compared_model.values:
        kind = str(kind)
        if kind not in kinds:
            continue
        v = by_fraction(ds.pearson.sel(compared_model=kind)).transpose("matrix_fraction", "seed")
        _draw_per_fraction(ax, x, v.values, MODEL_STYLE[kind][0], MODEL_STYLE[kind][1],
                           offsets[kind])
    ax.axhline(PAPER_PEARSON, color="0.4", ls="--", lw=1, label="paper: 0.9")
    ax.set_ylabel("Pearson correlation of f_n by particle pair, against the LEM")
    ax.legend(fontsize=7)
    ax.set_title("(a) agreement with the LEM's contact forces", fontsize=9)
    for ax, sign, letter in ((axes[0, 1], "compression", "b"), (axes[0, 2], "tension", "c")):
        for kind in kinds:
            v = by_fraction(ds[f"weak_fraction_{sign}"].sel(model_type=kind)).transpose(
                "matrix_fraction", "seed")
            _draw_per_fraction(ax, x, v.values, MODEL_STYLE[kind][0], MODEL_STYLE[kind][1],
                               offsets[kind])
        ax.axhline(PAPER_WEAK, color="0.4", ls="--", lw=1, label="paper: around 60 %")
        ax.set_ylabel(f"fraction of {sign} contacts below the mean force")
        ax.legend(fontsize=7)
        ax.set_title(f"({letter}) weak forces in {sign}", fontsize=9)
    by = {}
    for run in runs:
        scene = json.loads(run.attrs["scene"])
        by.setdefault((scene["model"]["type"], scene["matrix"]["fraction"]), []).append(run)
    centres = 0.5 * (PDF_EDGES[1:] + PDF_EDGES[:-1])
    for ax, sign, letter in ((axes[1, 0], "compression", "d"), (axes[1, 1], "tension", "e")):
        for kind in kinds:
            pooled = np.concatenate([normalised(first_forces(r), sign)
                                     for r in by.get((kind, float(x[0])), [])] or [[]])
            if not pooled.size:
                continue
            counts, _ = np.histogram(pooled, bins=PDF_EDGES)
            dens = counts / (pooled.size * np.diff(PDF_EDGES))
            ax.semilogy(centres[counts > 0], dens[counts > 0], "o-", ms=3,
                        color=MODEL_STYLE[kind][0],
                        label=f"{MODEL_STYLE[kind][1]}: weak {np.mean(pooled < 1):.0%}")
        ax.axvline(1.0, color="0.6", ls=":", lw=1)
        ax.set_xlabel(rf"$|f_n| / \langle |f_n| \rangle$ ({sign})")
        ax.set_ylabel("probability density")
        ax.legend(fontsize=7)
        ax.set_title(f"({letter}) Fig. 11{'a' if sign == 'compression' else 'b'}: {sign}, "
                     f"matrix fraction {x[0]:g}, seeds pooled", fontsize=9)
    ax = axes[1, 2]
    for k, kind in enumerate(kinds):
        t = by_fraction(ds.wall_time.sel(model_type=kind)).values.ravel()
        ax.semilogy(np.full(t.size, k), t, "o", color=MODEL_STYLE[kind][0], alpha=0.6)
    ax.set_xticks(range(len(kinds)), [MODEL_STYLE[k][1] for k in kinds], fontsize=7,
                  rotation=15)
    ax.set_ylabel("wall time of the run [s]")
    ax.set_title("(f) cost", fontsize=9)
    save_figure(fig, path_png, path_pdf, title)
