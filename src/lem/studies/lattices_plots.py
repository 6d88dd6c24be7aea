"""The mesh-size figure of several lattices (figure ``lattices``): Fig. 3 for every value of
the sweep's other dims (e.g. lattice.kind x element.stiffness_scaling)."""

from __future__ import annotations

import itertools

from ..post.theory import E_SPRING
from .plotting import draw_spread, save_figure


def plot_lattices(ds, runs, path_png, path_pdf, title):
    """E and sigma_Y against N_x, one curve (mean, spread over seeds) per combination of the
    other dims' values."""
    import matplotlib.pyplot as plt

    other = [d for d in ds.young_modulus.dims if d not in ("nx", "seed") and ds.sizes[d] > 1]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    x = ds.nx.values
    for k, values in enumerate(itertools.product(*(ds[d].values for d in other))):
        sel = dict(zip(other, values))
        label = ", ".join(f"{d} {v}" for d, v in sel.items()) or "all"
        for ax, name in zip(axes, ("young_modulus", "failure_stress")):
            v = ds[name].sel(sel).where(ds.converged.sel(sel) == 1)
            v = v.squeeze([d for d in v.dims if d not in ("nx", "seed")], drop=True)
            draw_spread(ax, x, v, label=label, color=f"C{k}")
    axes[0].axhline(E_SPRING, color="k", lw=0.8, label=r"regular lattice $2k/\sqrt{3}$")
    for ax, name in zip(axes, ("E", r"$\sigma_Y$")):
        ax.set_xscale("log")
        ax.set_xlabel("N_x")
        ax.set_ylabel(name)
        ax.legend(fontsize=6)
    save_figure(fig, path_png, path_pdf, title)
