"""The resolution figure (figure ``resolution``; the metrics are lem.studies.resolution)."""

from __future__ import annotations

import numpy as np

from .plotting import save_figure
from .resolution import DIM


def plot_resolution(ds, runs, path_png, path_pdf, title):
    """(a) each gap to the finest mesh against d/a; (b) the same gaps against the cost."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    d = ds[DIM].values
    cost = ds.wall_time.squeeze(drop=True)
    gaps = {"|E / E_finest - 1|": np.abs(ds.young_modulus_error),
            "|sigma_Y / sigma_Y,finest - 1|": np.abs(ds.strength_error),
            "1 - Pearson of contact forces": 1 - ds.force_pearson,
            "crack distance (diameters)": ds.crack_distance_diameters,
            "crack Hausdorff distance (diameters)": ds.crack_hausdorff_diameters}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    for k, (label, gap) in enumerate(gaps.items()):
        g = gap.squeeze(drop=True)
        mean = g.mean("seed").values if "seed" in g.dims else g.values
        t = cost.mean("seed").values if "seed" in cost.dims else cost.values
        keep = d < d.max()  # the finest is the reference: no gap to itself
        ax.plot(d[keep], mean[keep], "o-", color=f"C{k}", label=label)
        bx.plot(t[keep], mean[keep], "o-", color=f"C{k}", label=label)
        for x, y, n in zip(t[keep], mean[keep], d[keep]):
            bx.annotate(f"{n:g}", (x, y), fontsize=6, xytext=(2, 2), textcoords="offset points")
    for axis in (ax, bx):
        axis.set_yscale("log")
        axis.axhline(0.05, color="0.5", lw=0.7, ls=":")
        axis.legend(fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("lattice spacings per mean diameter d/a")
    ax.set_ylabel("gap to the finest mesh")
    bx.set_xscale("log")
    for axis in (ax, bx):
        axis.xaxis.set_minor_formatter(NullFormatter())  # log minor labels overlap
    bx.set_xlabel("wall time of the run (s)")
    bx.set_title("accuracy against cost (labels: d/a)", fontsize=9)
    save_figure(fig, path_png, path_pdf, title)
