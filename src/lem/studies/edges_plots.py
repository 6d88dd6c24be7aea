"""The edges figure (figure ``edges``; the split is lem.studies.edges)."""

from __future__ import annotations

import numpy as np

from .edges import DIM, GAPS
from .plotting import save_figure

LABELS = {"none": "rectangle (grips, free sides)", "x": "wrapped along x (grips only)",
          "xy": "periodic cell (no edges)"}


def plot_edges(ds, runs, path_png, path_pdf, title):
    """E against N for the three kinds of sample, per alpha (mean and min-max over seeds),
    and the gaps to the cell on log-log axes with their fitted power laws."""
    import matplotlib.pyplot as plt

    n = ds.nx.values
    fig, (ax, gx) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    for k, alpha in enumerate(ds.alpha.values):
        for kind, style in zip(ds[DIM].values, ("-", "--", ":")):
            e = ds.young_modulus.sel(alpha=alpha, **{DIM: kind})
            e = e.squeeze([d for d in e.dims if d not in ("nx", "seed")], drop=True)
            ax.plot(n, e.mean("seed"), style, marker="o", ms=3, color=f"C{k}",
                    label=f"alpha {alpha:g}: {LABELS.get(str(kind), kind)}")
            if e.sizes["seed"] > 1:
                ax.fill_between(n, e.min("seed"), e.max("seed"), color=f"C{k}", alpha=0.15)
        for name, marker in zip(GAPS.values(), ("o", "s")):
            g = np.abs(ds[name].sel(alpha=alpha))
            g = g.squeeze([d for d in g.dims if d not in ("nx", "seed")], drop=True)
            p = float(ds[f"{name}_exponent"].sel(alpha=alpha).squeeze())
            c = float(ds[f"{name}_amplitude"].sel(alpha=alpha).squeeze())
            gx.loglog(n, g.mean("seed"), marker, color=f"C{k}", ms=4,
                      label=f"alpha {alpha:g}, {name}: {c:.2f} N^-{p:.2f}")
            gx.loglog(n, c * n ** -p, "-", color=f"C{k}", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("N_x")
    ax.set_ylabel("E")
    ax.legend(fontsize=6)
    gx.set_xlabel("N_x")
    gx.set_ylabel("|E / E_cell - 1|")
    gx.legend(fontsize=6)
    save_figure(fig, path_png, path_pdf, title)
