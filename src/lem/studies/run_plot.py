"""One run at a glance (``lem plot RUN.nc``): the load against the displacement of its test,
breaks marked, the peak starred; the crack on the mesh and the damage map; for granular
samples the force network and the force densities (Figs. 10-11). Reads the result file alone."""

from __future__ import annotations

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..elements import FAMILIES  # noqa: E402
from ..scene import scene_from_dict  # noqa: E402
from .granular_plots import draw_force_density, draw_force_network  # noqa: E402
from .granular import first_forces  # noqa: E402
from .plotting import draw_lattice  # noqa: E402


def curve_names(ds) -> tuple[str, str, str, str]:
    """(load, response, elastic response, strength) of a run's test: the result's names for
    them (lem.loading roles; a cell's strain and stress)."""
    if "stiffness" in ds:  # a periodic cell
        return "strain", "stress", "stress", "failure_stress"
    scene = json.loads(ds.attrs["scene"])
    family = FAMILIES[scene["element"]["type"]]
    q = scene_from_dict(scene).mode.quantities(family.quantities)
    return q["load"][0], q["response"][0], q["elastic"][0], q["strength"][0]


def draw_load_curve(ax, ds) -> None:
    """|response| against |load| row by row (events' saw-teeth, unloading legs); the rows
    with breaks marked at their state just before (the elastic response), the peak starred,
    a row that did not converge crossed."""
    load, response, elastic, strength = curve_names(ds)
    x, y = np.abs(ds[load].values), np.abs(ds[response].values)
    ax.plot(x, y, "-", lw=1, color="C0", label=response)
    if "cycles" in ds:
        broke = ds.cycles.values > 0
        ax.plot(x[broke], np.abs(ds[elastic].values)[broke], "x", ms=4, color="tab:red",
                label=f"rows with breaks ({int(broke.sum())})")
    if "converged" in ds and not ds.converged.values.all():
        bad = ds.converged.values == 0
        ax.plot(x[bad], np.abs(ds[elastic].values)[bad], "s", mfc="none", color="k",
                label="not converged")
    peak = float(ds[strength]) if strength in ds else np.nan
    if np.isfinite(peak):
        at = int(np.nanargmax(np.abs(ds[elastic].values)))
        ax.plot(x[at], abs(peak), "*", ms=12, color="gold", mec="k",
                label=f"peak {strength} = {peak:.4g}")
    ax.set_xlabel(f"|{load}| [{ds[load].attrs.get('units', '')}]")
    ax.set_ylabel(f"|{response}| [{ds[response].attrs.get('units', '').split(' (')[0]}]")
    ax.legend(fontsize=7)
    ax.set_title(f"(a) {ds.attrs.get('status', '')[:70]}", fontsize=8)


def draw_cmod(ax, ds) -> None:
    """A notched beam's load against its crack-mouth opening (the softening's record)."""
    _, response, _, _ = curve_names(ds)
    ax.plot(ds.cmod.values, np.abs(ds[response].values), "-", lw=1, color="C1")
    ax.set_xlabel(f"CMOD [{ds.cmod.attrs.get('units', '')}]")
    ax.set_ylabel(f"|{response}| [{ds[response].attrs.get('units', '')}]")
    ax.set_title("(c) load against crack-mouth opening", fontsize=9)


def draw_damage(ax, ds) -> None:
    """Each node coloured by the fraction of its elements broken."""
    sc = ax.scatter(ds.x.values, ds.y.values, c=ds.damage.values, s=6, cmap="magma_r",
                    vmin=0, vmax=1)
    plt.colorbar(sc, ax=ax, shrink=0.8, label="damage")
    ax.set_aspect("equal")
    ax.set_title("damage map", fontsize=9)


def plot_run(ds, path_png) -> list[str]:
    """Draw a run to ``path_png``; returns the panels' titles (what it drew)."""
    granular = "elastic_normal_force" in ds
    panels = 3 + (2 if granular else 0) - ("damage" not in ds) + ("cmod" in ds)
    fig, axes = plt.subplots(1, panels, figsize=(4.6 * panels, 4.4), constrained_layout=True)
    draw_load_curve(axes[0], ds)
    broken = int((ds.broken_step.values >= 0).sum())
    draw_lattice(axes[1], ds, f"(b) crack: {broken} broken elements")
    k = 2
    if "cmod" in ds:
        draw_cmod(axes[k], ds)
        k += 1
    if "damage" in ds:
        draw_damage(axes[k], ds)
        k += 1
    if granular:
        draw_force_network(axes[k], ds, "(d) force network, first step")
        forces = first_forces(ds)
        for sign in ("compression", "tension"):
            if forces.size:
                draw_force_density(axes[k + 1], [forces], sign)
        axes[k + 1].set_title("(e) force densities, first step", fontsize=9)
    scene = json.loads(ds.attrs["scene"])
    fig.suptitle(f"{scene['loading']['mode']}, {ds.attrs['element_family']}, "
                 f"{ds.attrs['n_nodes']} nodes, {ds.attrs['solver_method']}", fontsize=10)
    fig.savefig(path_png, dpi=130)
    titles = [ax.get_title() for ax in axes]
    plt.close(fig)
    return titles
