"""Figures of the granular studies: the force network and force densities (Figs. 10-11), the
cracks of notched granular samples on two meshes (Fig. 8), the sweep over matrix content and
stiffness contrast."""

from __future__ import annotations

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402

from ..post.forces import PDF_EDGES, normalised  # noqa: E402
from .granular import first_forces  # noqa: E402
from .plotting import draw_lattice, draw_spread, finish_sweep_figure, save_figure  # noqa: E402


def _particles(ax, run, color="0.85"):
    """The particles: disks, or for grains from an image (any shape) their nodes."""
    if "image" in run.attrs:
        inside = run.particle.values >= 0
        ax.scatter(run.x.values[inside], run.y.values[inside], s=9, c="0.7", marker="s",
                   edgecolors="none")
        return
    patches = [plt.Circle((x, y), r) for x, y, r in zip(run.particle_x.values,
                                                        run.particle_y.values,
                                                        run.particle_radius.values)]
    ax.add_collection(PatchCollection(patches, facecolor=color, edgecolor="0.6", lw=0.3))


def draw_force_network(ax, run, title):
    """Fig. 10: particles, and a line between the centres of each contact, width ~ |f_n|
    (first step), compression black and tension red."""
    _particles(ax, run)
    f = first_forces(run)
    if not f.size:  # not converged: no forces to draw
        ax.set_aspect("equal")
        ax.set_title(f"{title}: not converged ({run.attrs['status'][:60]})", fontsize=8)
        return
    i, j = run.particle_i.values, run.particle_j.values
    cx, cy = run.particle_x.values, run.particle_y.values
    seg = np.stack([np.column_stack([cx[i], cy[i]]), np.column_stack([cx[j], cy[j]])], axis=1)
    width = 4.0 * np.abs(f) / np.abs(f).max()
    for mask, color, label in ((f < 0, "k", "compression"), (f > 0, "tab:red", "tension")):
        ax.add_collection(LineCollection(seg[mask], colors=color, linewidths=width[mask],
                                         label=f"{label} ({mask.sum()})"))
    ax.set_aspect("equal")
    ax.autoscale()
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(title, fontsize=9)


def draw_force_density(ax, forces, sign):
    """Fig. 11: p(f/<f>) of one sign, log-linear, with the weak fraction and the exponential
    of the strong network (maximum-likelihood decay, post/forces.py)."""
    pooled = np.concatenate([normalised(f, sign) * 1.0 for f in forces])
    if not pooled.size:
        ax.set_title(f"no contacts in {sign}")
        return
    counts, _ = np.histogram(pooled, bins=PDF_EDGES)
    density = counts / (pooled.size * np.diff(PDF_EDGES))
    centres = 0.5 * (PDF_EDGES[1:] + PDF_EDGES[:-1])
    ax.semilogy(centres[counts > 0], density[counts > 0], "o", ms=4,
                label=f"LEM, {pooled.size} contacts")
    weak = float((pooled < 1).mean())
    strong = pooled[pooled > 1]
    if strong.size >= 5:
        b = 1.0 / (strong - 1.0).mean()
        xs = np.linspace(1, PDF_EDGES[-1], 50)
        ax.semilogy(xs, (1 - weak) * b * np.exp(-b * (xs - 1)), "k-", lw=1,
                    label=f"strong: exp(-{b:.2f} x)")
    ax.axvline(1.0, color="0.5", ls=":", lw=1, label=f"weak (x < 1): {weak:.0%}")
    ax.set_xlabel(r"$x = |f_n| / \langle |f_n| \rangle$")
    ax.set_ylabel("probability density")
    ax.set_title(f"normal forces in {sign}", fontsize=9)
    ax.legend(fontsize=7)


def plot_force_network(ds, runs, path_png, path_pdf, title):
    """Fig. 10 (the first run's network) and Fig. 11 (densities pooled over the runs)."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.2), constrained_layout=True,
                             gridspec_kw={"width_ratios": [1.4, 1, 1]})
    first = runs[0]
    draw_force_network(axes[0], first, f"(a) normal forces, {first.sizes['particle']} "
                       "particles (first step)")
    forces = [first_forces(run) for run in runs]
    for ax, sign, tag in ((axes[1], "compression", "(b)"), (axes[2], "tension", "(c)")):
        draw_force_density(ax, forces, sign)
        ax.set_title(f"{tag} {ax.get_title()}", fontsize=9)
    save_figure(fig, path_png, path_pdf, title)


def draw_crack_over_phases(ax, run, title):
    if "particle_x" in run:
        _particles(ax, run, color="tab:blue")
    x, y = run.x.values, run.y.values
    i, j = run.node_i.values, run.node_j.values
    broken = run.broken_step.values >= 0
    seg = np.stack([np.column_stack([x[i], y[i]]), np.column_stack([x[j], y[j]])], axis=1)
    ax.add_collection(LineCollection(seg[broken], colors="tab:red", linewidths=1.5))
    ax.set_xlim(x.min(), x.max())
    ax.set_ylim(y.min(), y.max())
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)


def plot_granular_cracks(ds, runs, path_png, path_pdf, title):
    """Fig. 8: the crack of a notched sample on the regular and the irregular mesh, with and
    without particles (first seed), and the distance between the two meshes' cracks over
    seeds (``crack_distance`` of the dataset)."""
    suptitle = f"{title}: broken elements in red"
    first = {}
    for run in runs:
        scene = json.loads(run.attrs["scene"])
        key = (scene["packing"]["particles"], scene["lattice"]["alpha"])
        first.setdefault(key, run)
    keys = sorted(first)
    fig, axes = plt.subplots(1, len(keys) + 1, figsize=(4.2 * (len(keys) + 1), 4.4),
                             constrained_layout=True, squeeze=False)
    for ax, key in zip(axes[0], keys):
        draw_crack_over_phases(ax, first[key], f"{key[0]} particles, alpha = {key[1]:g}")
    ax = axes[0, -1]
    if "crack_distance" not in ds:
        ax.text(0.5, 0.5, "one alpha: no second mesh to compare", ha="center",
                transform=ax.transAxes)
        save_figure(fig, path_png, path_pdf, suptitle)
        return
    d = ds.crack_distance
    labels = [f"{int(p)} particles" for p in d.particles.values]
    for k, p in enumerate(d.particles.values):
        v = d.sel(particles=p).values.ravel()
        ax.plot(np.full(v.size, k), v, "o", alpha=0.6)
        ax.errorbar(k + 0.15, np.nanmean(v), yerr=np.nanstd(v), fmt="ks", capsize=3)
    ax.set_xticks(range(len(labels)), labels)
    ax.set_ylabel("crack distance, regular vs irregular mesh [a]")
    ax.set_title("mean distance between the two cracks", fontsize=9)
    save_figure(fig, path_png, path_pdf, suptitle)


def plot_granular(ds, runs, path_png, path_pdf, title):
    """The granular sweep: E, sigma_Y, weak fraction and strong decay (compression) against
    the matrix fraction, one curve per matrix stiffness (particle over matrix contrast)."""
    dim = "matrix_fraction"
    other = [d for d in ds.converged.dims if d not in (dim, "seed", "stiffness")]
    sub = ds.isel({d: 0 for d in other})
    scene = json.loads(ds.attrs["scene_example"])
    k_p = (scene["phases"].get("particle") or {}).get("stiffness", scene["element"]
                                                       .get("stiffness", 1.0))
    stiff = sub.stiffness.values if "stiffness" in sub.dims else [None]
    fig, axes = plt.subplots(1, 4, figsize=(18, 4), constrained_layout=True)
    names = ("young_modulus", "failure_stress", "weak_fraction_compression",
             "strong_decay_compression")
    for ax, name in zip(axes, names):
        for k in stiff:
            v = sub[name] if k is None else sub[name].sel(stiffness=k)
            label = None if k is None else f"$k_p / k_m$ = {k_p / k:g}"
            draw_spread(ax, sub[dim].values, v.where(np.isfinite(v)), label=label)
        ax.set_xlabel("matrix fraction of the pore space")
        ax.set_ylabel(f"{name} [{ds[name].attrs.get('units', '1').split(' (')[0]}]")
        ax.legend(fontsize=7)
    axes[2].axhline(0.6, color="0.5", ls=":", lw=1, label="paper: about 60 %")
    axes[2].legend(fontsize=7)
    finish_sweep_figure(fig, ds, other, sub, path_png, path_pdf)


def by_fraction(v):
    """``v`` at the first value of every dim but the matrix fraction and the seed."""
    return v.isel({d: 0 for d in v.dims if d not in ("matrix_fraction", "seed")})


MODEL_STYLE = {"lattice": ("k", "LEM (lattice)"), "beam-particle": ("tab:blue", "beam-particle"),
               "dem": ("tab:orange", "bonded-particle DEM (LAMMPS)"),
               "cohesive-dem": ("tab:green", "pair-wise cohesive DEM (LAMMPS)")}


def plot_models(ds, runs, path_png, path_pdf, title):
    """The LEM against the pair-wise models on one packing (sec. 6-7, Figs. 10-11): the three
    force networks (first matrix fraction, first seed), the compressive force densities, the
    correlation with the LEM against the matrix fraction, and cost against accuracy."""
    by = {}
    for run in runs:
        scene = json.loads(run.attrs["scene"])
        by.setdefault((scene["model"]["type"], scene["matrix"]["fraction"]), []).append(run)
    kinds = [k for k in MODEL_STYLE if any(key[0] == k for key in by)]
    fracs = sorted({key[1] for key in by})
    ncols = max(3, len(kinds))  # a force network per model on top
    fig, axes = plt.subplots(2, ncols, figsize=(5.3 * ncols, 10), constrained_layout=True)
    for ax in axes[1, 3:]:
        ax.axis("off")
    for ax, kind in zip(axes[0], kinds):
        draw_force_network(ax, by[kind, fracs[0]][0], f"{MODEL_STYLE[kind][1]}, matrix fraction "
                           f"{fracs[0]:g}")
    ax = axes[1, 0]
    for kind in kinds:
        pooled = np.concatenate([normalised(first_forces(r), "compression")
                                 for r in by[kind, fracs[0]]])
        if not pooled.size:  # no converged run of this model
            continue
        counts, _ = np.histogram(pooled, bins=PDF_EDGES)
        dens = counts / (pooled.size * np.diff(PDF_EDGES))
        c = 0.5 * (PDF_EDGES[1:] + PDF_EDGES[:-1])
        ax.semilogy(c[counts > 0], dens[counts > 0], "o-", color=MODEL_STYLE[kind][0], ms=3,
                    label=f"{MODEL_STYLE[kind][1]}: weak {np.mean(pooled < 1):.0%}")
    ax.set_xlabel(r"$|f_n| / \langle |f_n| \rangle$ (compression)")
    ax.set_ylabel("probability density")
    ax.legend(fontsize=7)
    ax.set_title(f"(d) force densities, matrix fraction {fracs[0]:g}", fontsize=9)
    ax = axes[1, 1]
    x = ds.matrix_fraction.values
    for kind in ds.compared_model.values:
        v = by_fraction(ds.pearson.sel(compared_model=kind))
        ax.errorbar(x, v.mean("seed"), yerr=v.std("seed"), marker="o", capsize=3,
                    color=MODEL_STYLE[str(kind)][0], label=f"{MODEL_STYLE[str(kind)][1]} vs LEM")
    ax.axhline(0.9, color="0.5", ls=":", lw=1, label="paper: 0.9 (low matrix content)")
    ax.set_xlabel("matrix fraction of the pore space")
    ax.set_ylabel("Pearson correlation of f_n by particle pair")
    ax.legend(fontsize=7)
    ax.set_title("(e) agreement with the LEM", fontsize=9)
    ax = axes[1, 2]
    for kind in ds.model_type.values:
        t = by_fraction(ds.wall_time.sel(model_type=kind))
        if str(kind) == "lattice":
            err = np.full(t.shape, 1e-3)
        else:
            err = np.maximum(1.0 - by_fraction(ds.pearson.sel(compared_model=kind)).values, 1e-3)
        ax.loglog(t.values.ravel(), np.ravel(err), "o", color=MODEL_STYLE[str(kind)][0],
                  label=MODEL_STYLE[str(kind)][1])
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel("1 - Pearson against the LEM (LEM drawn at 1e-3)")
    ax.legend(fontsize=7)
    ax.set_title("(f) cost against agreement", fontsize=9)
    save_figure(fig, path_png, path_pdf, title)


def draw_broken_bonds(ax, run, title):
    """The beam-particle model's crack: its broken bonds, centre to centre, over the disks."""
    _particles(ax, run)
    draw_lattice(ax, run, title)


def plot_models_failure(ds, runs, path_png, path_pdf, title):
    """The LEM's crack and the beam-particle model's on the same notched packing (first seed),
    and per seed the crack distance and the peak stress and strain ratios."""
    first = {}
    for run in runs:
        first.setdefault(json.loads(run.attrs["scene"])["model"]["type"], run)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5), constrained_layout=True)
    if "lattice" in first:
        draw_crack_over_phases(axes[0], first["lattice"], "LEM: broken elements")
    if "beam-particle" in first:
        draw_broken_bonds(axes[1], first["beam-particle"], "beam-particle (eq. 30): broken "
                          "bonds")
    ax = axes[2]
    if "model_crack_distance" in ds:
        seeds = ds.seed.values
        keep = {d: 0 for d in ds.model_crack_distance.dims if d != "seed"}
        ax.plot(seeds, ds.model_crack_distance.isel(keep).values, "o-",
                label="crack distance [spacings]")
        ax.plot(seeds, ds.failure_stress_ratio.isel(keep).values, "s-",
                label="peak stress ratio (beam-particle / LEM)")
        ax.plot(seeds, ds.failure_strain_ratio.isel(keep).values, "^-",
                label="peak strain ratio (beam-particle / LEM)")
        ax.set_xlabel("seed (packing)")
        ax.legend(fontsize=7)
    ax.set_title("the two models' failure, per packing", fontsize=9)
    save_figure(fig, path_png, path_pdf, f"{title}: broken elements in red")
