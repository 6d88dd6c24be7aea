"""Figures of the mesh-influence study (paper Figs. 3, 5, 6, 7)."""

from __future__ import annotations

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

E_REGULAR = 2.0 / np.sqrt(3.0)  # Young modulus of the regular spring lattice / k (derivations.md)
K_BULK = np.sqrt(3.0) / 2.0  # eq. 5's value: the bulk modulus / k
LABELS = {"nx": "sample size $N_x$ (= $N_y$)", "alpha": r"disorder $\alpha$",
          "beta": r"removed fraction $\beta$"}


def varied_dim(ds) -> str:
    """The first dim (seed aside) with more than one value: the figure's x axis."""
    for d in ds.young_modulus.dims:
        if d != "seed" and ds.sizes[d] > 1:
            return d
    return "nx"


def plot_curves(ds, path_png, path_pdf):
    """E and sigma_Y against the varied parameter: mean and spread (min-max and +-1 std)
    over seeds, with the theory lines that exist."""
    dim = varied_dim(ds)
    other = [d for d in ds.young_modulus.dims if d not in (dim, "seed")]
    sub = ds.isel({d: 0 for d in other})
    k = json.loads(ds.attrs["scene_example"])["element"]["stiffness"]
    x = sub[dim].values
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for ax, name, title in ((axes[0], "young_modulus", "(a) Young modulus"),
                            (axes[1], "failure_stress", "(b) failure stress")):
        v = sub[name].where(sub.converged == 1)
        mean, std = v.mean("seed").values, v.std("seed").values
        ax.fill_between(x, v.min("seed").values, v.max("seed").values, alpha=0.2,
                        label=f"min-max over {ds.sizes['seed']} seed(s)")
        ax.errorbar(x, mean, yerr=std, marker="o", capsize=3, label="mean $\\pm$ 1 std")
        ax.set_xlabel(LABELS.get(dim, ds[dim].attrs.get("long_name", dim).split(":")[0]))
        ax.set_ylabel(f"{v.attrs.get('long_name', name).split(' (')[0]} "
                      f"[{v.attrs.get('units', '').split(' (')[0]}]")
        ax.set_title(title)
    ax = axes[0]
    if dim == "nx" or (dim == "alpha" and sub.beta.item() == 0):
        ax.axhline(E_REGULAR * k, color="k", ls="-", lw=1,
                   label=r"regular lattice $E = 2k/\sqrt{3}$")
    if dim == "nx":
        ax.axhline(K_BULK * k, color="r", ls="--", lw=1,
                   label=r"$\sqrt{3}k/2$: the paper's 'E' = bulk modulus (eq. 5)")
    if dim == "beta":
        e0 = float(sub.young_modulus.sel(beta=0.0).mean()) if 0.0 in x else E_REGULAR * k
        xs = np.linspace(0, min(1 / 3, x.max()), 50)
        ax.plot(xs, e0 * (1 - 3 * xs), "k-", lw=1,
                label=r"effective medium $E_0(1-3\beta)$")
    for a in axes:
        a.legend(fontsize=8)
    fixed = ", ".join(f"{d} = {sub[d].item():g}" if sub[d].dtype.kind in "iuf"
                      else f"{d} = {sub[d].item()}" for d in other)
    fig.suptitle(f"sweep '{ds.attrs['sweep']}' ({fixed})")
    fig.savefig(path_png, dpi=150)
    fig.savefig(path_pdf)
    plt.close(fig)


def draw_lattice(ax, run, title):
    """Intact elements thin grey, broken ones thick red (the crack)."""
    x, y = run.x.values, run.y.values
    i, j = run.node_i.values, run.node_j.values
    broken = run.broken_step.values >= 0
    seg = np.stack([np.column_stack([x[i], y[i]]), np.column_stack([x[j], y[j]])], axis=1)
    ax.add_collection(LineCollection(seg[~broken], colors="0.6", linewidths=0.3))
    ax.add_collection(LineCollection(seg[broken], colors="tab:red", linewidths=1.5))
    ax.set_aspect("equal")
    ax.autoscale()
    ax.set_xlabel("x [length]")
    ax.set_ylabel("y [length]")
    ax.set_title(title, fontsize=9)


def crack_label(run) -> str:
    """Panel title of one run: its lattice parameters and how many elements broke."""
    lat = json.loads(run.attrs["scene"])["lattice"]
    return (f"alpha = {lat['alpha']:g}, beta = {lat['beta']:g}, N_x = {lat['nx']}, "
            f"seed {lat['seed']}: {int((run.broken_step >= 0).sum())} broken")


def plot_cracks(runs, path_png, path_pdf, suptitle):
    labels = [crack_label(run) for run in runs]
    n = len(runs)
    fig, axes = plt.subplots(1, n, figsize=(5 * n, 5), constrained_layout=True, squeeze=False)
    for ax, run, label in zip(axes[0], runs, labels):
        draw_lattice(ax, run, label)
    fig.suptitle(suptitle)
    fig.savefig(path_png, dpi=150)
    fig.savefig(path_pdf)
    plt.close(fig)


METHOD_COLORS = {"event": "tab:green", "linear": "tab:blue", "cg": "tab:orange",
                 "dynamic": "tab:red"}
ERROR_FLOOR = 1e-7  # an exact match (error 0) is drawn here on the log axis


def plot_speed_accuracy(ds, path_png, path_pdf):
    """Wall time against error, log-log: one curve per method and size (points ordered by
    time), unconverged cases as crosses at the top, the Pareto front at the largest size as a
    black step line. Three panels: E, sigma_Y, crack (1 - Jaccard overlap)."""
    from .speed import ERRORS, pareto_front, summary

    titles = {"young_modulus_error": r"(a) Young modulus: $|E/E_{ref}-1|$",
              "failure_stress_error": r"(b) failure stress: $|\sigma_Y/\sigma_{Y,ref}-1|$",
              "crack_mismatch": "(c) crack: 1 - overlap with the reference"}
    sizes = [int(n) for n in ds.nx.values]
    markers = dict(zip(sizes, "os^Dv<>"))
    summaries = {nx: summary(ds, nx) for nx in sizes}
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
    for ax, err in zip(axes, ERRORS):
        top = ERROR_FLOOR
        for nx, s in summaries.items():
            for method, color in METHOD_COLORS.items():
                sel = s.where(s.method == method, drop=True)
                if sel.sizes["case"] == 0:
                    continue
                order = np.argsort(sel.wall_time.values)
                t = sel.wall_time.values[order]
                e = np.maximum(sel[err].values[order], ERROR_FLOOR)
                ok = np.isfinite(e)
                top = max(top, e[ok].max(initial=ERROR_FLOOR))
                ax.plot(t[ok], e[ok], marker=markers[nx], color=color, lw=1,
                        label=f"{method}, $N_x$ = {nx}")
        for nx, s in summaries.items():
            bad = ~np.isfinite(s[err].values)
            if bad.any():
                ax.plot(s.wall_time.values[bad], np.full(bad.sum(), 2 * top), "x", color="k",
                        ms=8, label=f"not converged, $N_x$ = {nx}" if err == ERRORS[0] else None)
        nx = max(sizes)
        s = summaries[nx]
        front = pareto_front(ds, nx, err)
        ft = [float(s.wall_time.sel(case=c)) for c in front]
        fe = [max(float(s[err].sel(case=c)), ERROR_FLOOR) for c in front]
        ax.step(ft, fe, where="post", color="k", lw=2, alpha=0.5,
                label=f"Pareto front, $N_x$ = {nx}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("relative error [1]" if err != "crack_mismatch" else "mismatch [1]")
        ax.set_title(titles[err], fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle(f"speed against accuracy (median over {ds.sizes['seed']} seeds; errors "
                 f"< {ERROR_FLOOR:g} drawn at {ERROR_FLOOR:g}); reference: "
                 f"{ds.attrs['reference']}", fontsize=10)
    fig.savefig(path_png, dpi=150)
    fig.savefig(path_pdf)
    plt.close(fig)


OUTCOME_COLORS = {"right": "#4daf4a", "noted": "#ffbf00", "failed": "#377eb8",
                  "unchecked": "#bbbbbb", "wrong": "#e41a1c"}


def plot_stability_map(modes, path_png, path_pdf):
    """One panel per failure mode: methods x parameter values, each cell coloured by its
    outcome (lem.stability: right / noted / failed with status / wrong)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from .stability import OUTCOMES

    cmap = ListedColormap([OUTCOME_COLORS[o] for o in OUTCOMES])
    fig, axes = plt.subplots(1, len(modes), figsize=(3.4 * len(modes), 3.6),
                             constrained_layout=True, squeeze=False)
    for ax, ds in zip(axes[0], modes):
        code = np.vectorize(OUTCOMES.index)(ds.outcome.values)
        ax.imshow(code, cmap=cmap, vmin=-0.5, vmax=len(OUTCOMES) - 0.5, aspect="auto")
        for (a, b), o in np.ndenumerate(ds.outcome.values):
            ax.text(b, a, o, ha="center", va="center", fontsize=7)
        ax.set_xticks(range(ds.sizes["value"]), [f"{v:g}" for v in ds.value.values])
        ax.set_yticks(range(ds.sizes["solver"]), list(ds.solver.values))
        ax.set_xlabel(ds.attrs["parameter"])
        ref = ds.attrs["reference"].replace("solver.method=", "")
        if ds.attrs["exact_reference"] != ds.attrs["reference"]:
            ref += " / " + ds.attrs["exact_reference"].split()[0].replace("solver.method=", "")
        ax.set_title(f"{ds.attrs['mode']}: {ds.attrs['quantity']}\nvs {ref}, "
                     f"rtol {ds.attrs['tolerance']:g}", fontsize=9)
    fig.legend(handles=[Patch(color=OUTCOME_COLORS[o], label=o) for o in OUTCOMES],
               loc="outside lower center", ncol=len(OUTCOMES), fontsize=8)
    fig.savefig(path_png, dpi=150)
    fig.savefig(path_pdf)
    plt.close(fig)
