"""Stability map: where each method fails, and how.

Each failure mode is a small scene family with one parameter pushed towards where methods
break; each (mode, value, method) cell runs and is classified against the right answer of that
cell (a reference run with the method that is exact there):

* ``right``: converged, within the mode's tolerance of the reference;
* ``noted``: converged but off the reference, with a note in the result that names the cause of
  the gap: one of the mode's ``explains`` note names (lem.outcomes.Note), whose cause is
  present (e.g. ``linear_cannot_buckle`` explains a gap only where the reference did buckle,
  its note ``buckled``);
* ``failed``: stopped with converged = 0 and a reason that says so (a failure of
  lem.outcomes.Outcome);
* a run that finds no load path between the grips is ``right`` where its reference finds
  none either (past rigidity percolation: the answer), ``wrong`` where the reference does;
* ``unchecked``: converged where no reference could (the exact model at the percolation
  threshold);
* ``wrong``: anything else: off the reference and silent (or with notes that do not explain
  the gap), or unconverged without saying so. The outcome that must not exist.
"""

from __future__ import annotations

import numpy as np

from ..outcomes import Outcome
from ..scene import load_scene
from ..solve.methods import CHOSEN

OUTCOMES = ("right", "noted", "failed", "unchecked", "wrong")
METHODS = CHOSEN  # every method a scene may ask for

_ELASTIC = ["element.threshold=.inf", "loading.steps=2", "loading.max_strain=0.002",
            "solver.max_iter=20000"]
_FRACTURE = ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", "loading.max_strain=0.03",
             "failure.rule=most-critical", "solver.max_iter=200000"]
# Finite thresholds in compression: the column's largest tensile force per unit strain is
# 0.51 k a (near the clamps), its largest compressive one 0.90 k a; with f_c = 0.02 k a the
# right answer breaks nothing below strain 0.039, while a method that broke *compressed*
# elements would do so from 0.022 on, below buckling (0.0286): the 0.025 cell catches it.
_COLUMN = ["lattice.nx=6", "lattice.ny=60", "loading.mode=compression", "loading.grips=clamped",
           "element.threshold=0.02", "failure.rule=most-critical", "solver.max_iter=20000"]

_FRAGMENTS = ["lattice.nx=24", "lattice.ny=28", "packing.particles=6", "phases.particle.stiffness=5",
              "phases.particle_matrix.threshold=0.001", "loading.mode=compression",
              "loading.max_strain=0.01", "loading.steps=20", "solver.max_iter=5000"]

_CONFINED = ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", "loading.mode=compression",
             "loading.max_strain=0.04", "loading.steps=100", "solver.max_iter=5000"]

_PLATENS = ["lattice.nx=40", "lattice.ny=48", "lattice.alpha=0.3", "loading.mode=brazilian",
            "loading.max_strain=0.03", "loading.steps=100", "failure.rule=most-critical",
            "solver.max_iter=20000"]

# mode -> parameter, values, scene overrides for a value, measured quantity, relative
# tolerance, methods, and the reference: a method exact for the cell's question, per model
# (linear-model methods against ``reference``, exact-model ones against ``exact_reference``
# when given: near rigidity percolation the two models differ by more than any tolerance,
# docs/solvers.md).
MODES = {
    "percolation": dict(
        parameter="lattice.beta", values=(0.2, 0.3, 0.34, 0.4),
        base=lambda v: ["lattice.nx=30", "lattice.ny=30", *_ELASTIC],
        quantity="young_modulus", tol=1e-2, methods=METHODS, explains={},
        reference=["solver.method=linear"],
        exact_reference=["solver.method=cg", "solver.tol=1e-10", "solver.max_iter=50000"]),
    "strain_step": dict(
        parameter="loading.steps", values=(2, 5, 20, 100, 1000), base=lambda v: list(_FRACTURE),
        quantity="failure_stress", tol=5e-2, methods=METHODS,
        explains={"strain_steps_too_large": None}, reference=["solver.method=event"]),
    "time_step": dict(
        parameter="solver.time_step", values=(0.5, 1.0, 2.0, 5.0, 20.0),
        base=lambda v: ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3", *_ELASTIC],
        quantity="young_modulus", tol=1e-2, methods=("dynamic",), explains={},
        reference=["solver.method=linear"]),
    "disorder": dict(
        parameter="lattice.alpha", values=(0.3, 0.45, 0.5),
        base=lambda v: ["lattice.nx=16", "lattice.ny=16", "lattice.seed=2",
                        "element.threshold=.inf", "loading.steps=2", "loading.max_strain=1e-4",
                        "solver.max_iter=200000"],
        quantity="young_modulus", tol=1e-3, methods=METHODS, explains={},
        reference=["solver.method=linear"]),
    # beams: bending stiffness ~ C_r^4 against axial ~ C_r^2, so slender beams make the
    # rotations a slow, stiff-ratio mode: methods that factorise do not care, explicit dynamics
    # (time step set by the axial mode) runs out of iterations
    "slender_beams": dict(
        parameter="element.ratio", values=(0.01, 0.03, 0.1, 0.3),
        base=lambda v: ["lattice.nx=16", "lattice.ny=16", "lattice.alpha=0.3",
                        "element.type=beam", *_ELASTIC],
        quantity="young_modulus", tol=1e-2, methods=METHODS, explains={},
        reference=["solver.method=linear"],
        exact_reference=["solver.method=cg", "solver.tol=1e-10"]),
    "compression": dict(
        parameter="loading.max_strain", values=(0.01, 0.025, 0.03, 0.045),
        base=lambda v: [*_COLUMN, f"loading.steps={int(round(v * 1000))}"],
        quantity="failure_stress", tol=5e-2, methods=METHODS,
        explains={"linear_cannot_buckle": "buckled"}, reference=["solver.method=cg"]),
    # a compressed, cracking granular sample: loose fragments and pores leave near-mechanisms
    # (docs/solvers.md, "Newton on the exact energy"); the parameter is the matrix content,
    # the reference Newton at a tighter tolerance, for every method (the exact model is the
    # question in compression); the event method, whose load path (one break per event) is
    # another question, is not on this mode
    "fragments": dict(
        parameter="matrix.fraction", values=(0.3, 0.5, 0.8),
        base=lambda v: list(_FRAGMENTS), quantity="failure_stress", tol=1e-2,
        methods=("linear", "cg", "newton", "dynamic"), explains={"linear_cannot_buckle": None},
        reference=["solver.method=newton", "solver.tol=1e-10"]),
    # compression under a confining pressure (dead loads on the free sides): once cracks run,
    # fragments pushed by the pressure leave the small-displacement model's fixed pattern near
    # a mechanism (it stops, and says so); the exact model re-pins them and goes on
    "confinement": dict(
        parameter="loading.confinement", values=(0.0, 0.001, 0.002, 0.004),
        base=lambda v: list(_CONFINED), quantity="failure_stress", tol=1e-2,
        methods=("linear", "cg", "newton", "dynamic"), explains={"linear_cannot_buckle": None},
        reference=["solver.method=newton", "solver.tol=1e-10", "solver.max_iter=20000"]),
    # the Brazilian disk between rigid platens (D = 34 a, alpha 0.3): at a narrow contact the
    # elements next to it turn and break early in the exact model, which the small-
    # displacement model cannot follow (noted); the exact model is the question
    "platens": dict(
        parameter="loading.contact", values=(2.0, 3.0, 6.0, 12.0),
        base=lambda v: list(_PLATENS), quantity="tensile_strength", tol=1e-2,
        methods=METHODS, explains={"rigid_platens": None},
        reference=["solver.method=newton", "solver.tol=1e-10"]),
}
EXACT = ("cg", "newton", "dynamic")  # methods on the geometrically exact energy (eq. 15)


def _value(ds, quantity: str) -> float:
    return float(ds[quantity])


def explained(names: str, reference_names: str, explains: dict) -> bool:
    """Does a note name the cause of a gap? ``names``: the run's note names (the result's
    ``note_names``); ``explains`` maps a note name to a note name the reference must have for
    that cause to be present (None: always present)."""
    have, reference = set(names.split()), set(reference_names.split())
    return any(name in have and (cause is None or cause in reference)
               for name, cause in explains.items())


def classify(ds, reference: float, quantity: str, tol: float,
             explains: dict, reference_names: str = "",
             reference_reason: str = "reached_end") -> str:
    if ds.attrs["reason"] == "no_load_path":  # an answer: right if the reference's too
        return "right" if reference_reason == "no_load_path" else "wrong"
    if not ds.attrs["converged"]:
        return "failed" if Outcome[ds.attrs["reason"].upper()].failed else "wrong"
    if not np.isfinite(reference):
        return "unchecked"
    value = _value(ds, quantity)
    close = np.isclose(value, reference, rtol=tol, atol=1e-9 * max(1.0, abs(reference)))
    if close:
        return "right"
    return "noted" if explained(ds.attrs.get("note_names", ""), reference_names, explains) \
        else "wrong"


def run_mode(mode: str, values=None):
    """Every cell of one mode (or of the given subset of its values): outcome, value,
    reference, status and notes."""
    from .. import run_scene

    m = MODES[mode]
    methods, quantity = m["methods"], m["quantity"]
    values = m["values"] if values is None else tuple(values)
    shape = (len(methods), len(values))
    outcome = np.empty(shape, dtype=object)
    status = np.empty(shape, dtype=object)
    notes = np.empty(shape, dtype=object)
    value = np.full(shape, np.nan)
    reference = np.full(shape, np.nan)
    wall = np.full(shape, np.nan)
    for b, v in enumerate(values):
        over = [*m["base"](v), f"{m['parameter']}={v}"]
        refs, ref_notes, ref_reasons, runs = {}, {}, {}, {}
        for kind in ("reference", "exact_reference"):
            if kind in m:
                ref = run_scene(load_scene(None, [*over, *m[kind]]))
                runs[tuple(m[kind])] = ref
                # a reference that cannot converge leaves its cells unchecked, never guessed
                refs[kind] = _value(ref, quantity) if ref.attrs["converged"] else np.nan
                ref_notes[kind] = ref.attrs["note_names"]
                ref_reasons[kind] = ref.attrs["reason"]
        for a, method in enumerate(methods):
            cell = (f"solver.method={method}",)
            ds = runs.get(cell) or run_scene(load_scene(None, [*over, *cell]))
            kind = "exact_reference" if method in EXACT and "exact_reference" in m \
                else "reference"
            reference[a, b] = refs[kind]
            outcome[a, b] = classify(ds, reference[a, b], quantity, m["tol"], m["explains"],
                                     ref_notes[kind], ref_reasons[kind])
            value[a, b] = _value(ds, quantity)
            status[a, b] = ds.attrs["status"]
            notes[a, b] = ds.attrs["notes"]
            wall[a, b] = ds.attrs["wall_time_s"]
    dims = ("solver", "value")
    import xarray as xr

    out = xr.Dataset(coords={"solver": list(methods), "value": np.asarray(values, float)})
    out["outcome"] = (dims, outcome.astype(str), {
        "units": "1", "long_name": " | ".join(OUTCOMES) + " (lem.studies.stability)"})
    out["measured"] = (dims, value, {"units": "as the quantity", "long_name": quantity})
    out["reference"] = (dims, reference, {"units": "as the quantity",
                                          "long_name": f"{quantity} of the cell's reference"})
    out["status"] = (dims, status.astype(str), {"units": "1", "long_name": "run status"})
    out["notes"] = (dims, notes.astype(str), {"units": "1", "long_name": "run notes"})
    out["wall_time"] = (dims, wall, {"units": "s", "long_name": "wall time of the run"})
    out["value"].attrs = {"units": "1", "long_name": m["parameter"]}
    out.attrs = {"mode": mode, "parameter": m["parameter"], "quantity": quantity,
                 "reference": " ".join(m["reference"]),
                 "exact_reference": " ".join(m.get("exact_reference", m["reference"])),
                 "tolerance": m["tol"]}
    return out
