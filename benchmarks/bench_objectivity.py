"""Objectivity of the facets' softening (docs/materials.md): the concrete beam of
scenes/concrete_beam.yaml, a notched and an unnotched direct-tension strip at three spacings:
their peaks, the energy dissipated per unit ligament area over G_F and where it went (the
broken facets' area over the ligament's, the energy of the broken facets and of those left
damaged), with the wall time of each run. ``--set`` adds scene overrides to every run (e.g.
``element.fracture_area=projected``: the broken facets' projected area is then a column).
Every run starts from FORMER, the scene's configuration the docs' tables were made with.

    .venv/bin/python benchmarks/bench_objectivity.py [--spacings 10 5 2.5] [--set KEY=VALUE ...]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import lem
from lem.drive.sample import build_network
from lem.geometry.dual import facets

# the shipped concrete beam's configuration before its scene took projected areas, stretched
# teeth and the unilateral platen: the numbers docs/materials.md quotes were made with it
FORMER = ["element.fracture_area=facet", "element.teeth_fit=ripple", "loading.platen=bonded",
          "failure.stop_stress_ratio=0.02"]

ROOT = Path(__file__).resolve().parents[1]
G_F, F_T, THICKNESS = 0.1, 3.0, 50.0
STRIP = ["lattice.width=100", "lattice.height=100", "loading.mode=tension",
         "loading.grips=clamped", "failure.stop_stress_ratio=0.01"]


def beam(spacing: float, extra=()):
    return lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml",
                          [*FORMER, f"lattice.spacing={spacing}",
                           f"loading.contact={20 / spacing}", *extra])


def notched(spacing: float, extra=()):
    return lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml", [*FORMER,
        f"lattice.spacing={spacing}", *STRIP,
        "lattice.notch=[[0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]", *extra])


def unnotched(spacing: float, extra=()):
    return lem.load_scene(ROOT / "scenes" / "concrete_beam.yaml",
                          [*FORMER, f"lattice.spacing={spacing}", *STRIP, "lattice.notch=null",
                           *extra])


def where_it_went(scene, ds, ligament: float) -> tuple[float, float, float, float]:
    """(broken facets' area, their projected area (times element_fracture_area_ratio: the
    area they dissipate G_F over), energy released by the broken facets' events, by the
    damaged ones'), each over the ligament's area (times G_F for the energies)."""
    network = build_network(scene)
    facet = facets(network)[0] * network.lengths
    per = np.zeros(network.n_elements)
    np.add.at(per, ds.break_element.values, ds.break_energy_released.values)
    broken = ds.element_damage.values >= 1.0
    share = ds.element_fracture_area_ratio.values[broken]
    area = ligament * THICKNESS
    return (float(facet[broken].sum() * THICKNESS / area),
            float((facet[broken] * share).sum() * THICKNESS / area),
            float(per[broken].sum() / (G_F * area)), float(per[~broken].sum() / (G_F * area)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", type=float, nargs="+", default=[10.0, 5.0, 2.5])
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="scene overrides for every run")
    args = ap.parse_args()
    print("| test | spacing | nodes | peak | dissipated / (G_F ligament) | broken area / ligament "
          "| projected | in broken | in damaged | events | s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, make, ligament, peak_of in (
            ("beam", beam, 80.0, lambda ds: f"{abs(float(ds.peak_bending_load)):.0f} N"),
            ("notched strip", notched, 60.0,
             lambda ds: f"{float(ds.failure_stress) * 100 / 60 / F_T:.3f} f_t (net)"),
            ("strip", unnotched, 100.0,
             lambda ds: f"{float(ds.failure_stress) / F_T:.3f} f_t")):
        for spacing in args.spacings:
            scene = make(spacing, args.set)
            start = time.perf_counter()
            ds = lem.run_scene(scene)
            wall = time.perf_counter() - start
            ratio = float(ds.dissipated_energy[-1]) / (G_F * ligament * THICKNESS)
            area, projected, in_broken, in_damaged = where_it_went(scene, ds, ligament)
            print(f"| {name} | {spacing:g} | {ds.attrs['n_nodes']} | {peak_of(ds)} | "
                  f"{ratio:.3f} | {area:.3f} | {projected:.3f} | {in_broken:.3f} | "
                  f"{in_damaged:.3f} | "
                  f"{ds.sizes['break']} | {wall:.1f} |", flush=True)


if __name__ == "__main__":
    main()
