"""Everything a finished run measures, by name (sec. 5, 6): the one post-processing stage.

:func:`run_quantities` reads a :class:`lem.drive.record.RunRecord` and nothing else (no model,
no kernel) and returns each quantity under its result name: the macroscopic measures
(measure.py), the history, the final state, the damage map, node stresses (stress.py), phase
means, contact forces (contacts.py) with their statistics (forces.py), the break log and the
bursts (bursts.py), and the run's attributes. ``APPLIES`` says which runs have which group of
quantities; lem.result's contract table names a group for every quantity, and a test holds the
two together.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from ..drive.record import RunRecord
from ..geometry.phases import MATRIX, PARTICLE
from ..outcomes import Outcome
from .bursts import burst_sizes
from .contacts import contact_forces
from .forces import force_statistics
from .measure import measure
from .stress import mean_stress, node_stress

# which runs have a group of quantities (lem.result.CONTRACT names one per quantity)
APPLIES = {
    "all": lambda r: True,
    "mechanical": lambda r: r.length_dofs >= 2,  # displacements: springs and beams
    "confined": lambda r: r.scene.loading.confinement > 0,
    "softening": lambda r: r.teeth > 1,  # a saw-tooth softening law (lem.elements.softening)
    "gauged": lambda r: bool(np.isfinite(r.history.gauge).any()),  # the test's gauge
    "lattice": lambda r: "axis" in r.network.labels,  # made by the triangular lattice
    "cells": lambda r: r.length_dofs >= 2 and r.network.triangles is not None,  # node areas
    "granular": lambda r: r.network.particles is not None,  # particles
    "contacts": lambda r: r.length_dofs >= 2 and r.network.particles is not None,
    "phase_stress": lambda r: (r.length_dofs >= 2 and r.network.particles is not None
                               and r.network.triangles is not None),
    "first_contacts": lambda r: (r.length_dofs >= 2 and r.network.particles is not None
                                 and r.elastic_end_forces is not None),
}
STRESS = (("xx", 0, 0), ("yy", 1, 1))
SOLID_PHASES = ("particle", "matrix")


@dataclass(frozen=True)
class Quantities:
    """A run's quantities: variables (name -> value: scalar, array along the contract's dims,
    or a coordinate) and attributes (name -> scalar or text)."""

    variables: dict
    attributes: dict


def run_quantities(run: RunRecord) -> Quantities:
    m = measure(run)
    h = run.history
    net = run.network
    names = {role: row[0] for role, row in run.quantities.items()}
    out = {
        "step": np.arange(h.strain.size),
        names["modulus"]: m.young_modulus,
        names["strength"]: m.failure_stress,
        names["peak_load"]: m.failure_strain,
        names["load"]: h.strain,
        names["response"]: h.stress,
        names["elastic"]: h.elastic_stress,
    }
    out.update(run.scene.mode.derived(run, m))  # the test's own (lem.loading)
    out.update({
        names["energy"]: h.energy, "n_broken": h.n_broken, "iterations": h.iterations,
        "cycles": h.cycles, "residual": h.residual, "converged": h.converged.astype(np.int8),
        "outcome": h.outcome,
        "step_wall_time": h.wall_time,
        "x": net.positions[:, 0], "y": net.positions[:, 1],
    })
    for c, (name, _, _) in enumerate(run.node_variables):
        out[name] = run.u_final[:, c]
    broken = run.broken_step >= 0
    degree = np.bincount(net.node_i, minlength=net.n_nodes) + np.bincount(
        net.node_j, minlength=net.n_nodes)
    lost = np.bincount(net.node_i[broken], minlength=net.n_nodes) + np.bincount(
        net.node_j[broken], minlength=net.n_nodes)
    out["damage"] = np.divide(lost, degree, out=np.zeros(net.n_nodes), where=degree > 0)
    out.update({"node_i": net.node_i, "node_j": net.node_j, "broken_step": run.broken_step,
                "threshold": run.threshold})
    if APPLIES["lattice"](run):
        out["axis"] = net.labels["axis"].astype(np.int8)
    for c, (name, _, _) in enumerate(run.force_variables):
        out[name] = run.forces[:, c]
    b = run.breaks
    out.update({"break_element": b.element, "break_" + names["response"]: b.stress,
                "break_energy_released": b.energy_released,
                "burst_size": burst_sizes(b.stress)})
    if APPLIES["softening"](run):
        out.update(softening_quantities(run))
    if APPLIES["mechanical"](run):
        out.update(stress_quantities(run))
    if APPLIES["granular"](run):
        out.update(phase_quantities(net))
    return Quantities(out, run_attributes(run))


def softening_quantities(run: RunRecord) -> dict:
    """A softening run's dissipation (the energy released at fixed grips by every failure
    event so far, row by row: each event's elastic energy lost is dissipated by the teeth),
    each element's final damage and each event's tooth."""
    released = np.concatenate([[0.0], np.cumsum(np.nan_to_num(run.breaks.energy_released))])
    return {"dissipated_energy": released[run.history.failures],
            "element_damage": run.element_damage, "break_tooth": run.breaks.tooth,
            "element_fracture_area_ratio": run.fracture_area_ratio}


def stress_quantities(run: RunRecord) -> dict:
    """Node stresses (stress.py) and, on a granular network, the phase means and the contact
    forces (contacts.py) at the last step; the contacts' normal forces also at the first
    step's equilibrium (before any break), with their statistics (forces.py)."""
    net = run.network
    out = {}
    sigma = None
    if APPLIES["cells"](run):
        sigma = node_stress(net, run.chords, run.end_forces)
        out.update({f"stress_{c}": sigma[:, a, b] for c, a, b in STRESS})
        out["stress_xy"] = 0.5 * (sigma[:, 0, 1] + sigma[:, 1, 0])
        out["cell_area"] = net.cell_area
    if not APPLIES["contacts"](run):
        return out
    con = contact_forces(net, run.end_forces, sigma,
                         None if sigma is not None else run.section_width)
    if APPLIES["phase_stress"](run):
        phase = net.node_labels["phase"]
        means = np.array([mean_stress(sigma, net.cell_area, np.flatnonzero(phase == code))
                          for code in (PARTICLE, MATRIX)])
        out["solid_phase"] = list(SOLID_PHASES)
        for c, a, b in STRESS + (("xy", 0, 1),):
            out[f"phase_stress_{c}"] = 0.5 * (means[:, a, b] + means[:, b, a])
    out.update({
        "particle_i": con.particle_i, "particle_j": con.particle_j,
        "normal_force": con.normal_force, "tangential_force": con.tangential_force,
        "normal_x": con.normal[:, 0], "normal_y": con.normal[:, 1],
        "contact_length": con.contact_length, "stress_normal_force": con.stress_normal_force,
        "stress_tangential_force": con.stress_tangential_force,
        "contact_elements": con.n_elements,
    })
    if not APPLIES["first_contacts"](run):
        return out
    first = contact_forces(net, run.elastic_end_forces, None)
    out["elastic_normal_force"] = first.normal_force
    out["elastic_tangential_force"] = first.tangential_force
    for sign, stats in force_statistics(first.normal_force).items():
        out[f"contacts_{sign}"] = stats["contacts"]
        out[f"weak_fraction_{sign}"] = stats["weak_fraction"]
        out[f"strong_decay_{sign}"] = stats["strong_decay"]
    return out


def phase_quantities(net) -> dict:
    """Node and element phases, particle ids and the particles of a granular network."""
    return {
        "phase": net.node_labels["phase"],
        "particle": net.node_labels["particle"].astype(np.int64),
        "element_phase": net.labels["phase"],
        "particle_x": net.particles["x"], "particle_y": net.particles["y"],
        "particle_radius": net.particles["radius"],
    }


def run_attributes(run: RunRecord) -> dict:
    """The run's attributes: the scene, the method and how it went, the sample's facts."""
    lx, ly = run.network.size
    attrs = {
        "scene": json.dumps(run.scene.to_dict()),
        "element_family": run.family,
        "solver_method": run.method,
        "solver_method_reason": run.method_reason,
        "solver_ordering": run.ordering,
        "status": run.status,
        "reason": run.reason.name.lower(),
        "converged": int(run.converged),
        "factorisations": run.factorisations,
        "low_rank_updates": run.updates,
        "wall_time_s": run.wall_time,
        "partial_history": partial_history(run),
        "notes": " | ".join(n.text for n in run.notes),
        "note_names": " ".join(n.name for n in run.notes),
        "strain_step_overshoot": run.step_overshoot,
        "L_x": lx,
        "L_y": ly,
        "n_nodes": run.network.n_nodes,
        "n_elements": int(run.network.n_elements),
        "dofs_per_node": run.dofs,
    }
    if APPLIES["softening"](run):
        attrs["saw_tooth_ripple"] = run.saw_tooth_ripple
    attrs.update(run.network.attrs)
    attrs.update(run.scene.mode.attribute_values(run))  # the test's geometry (lem.loading)
    return attrs


def partial_history(run: RunRecord) -> str:
    """Which scalars of a run that stopped come from its history before the stop, in words
    ("" for a run whose every row converged)."""
    ok = run.history.converged
    if ok.all():
        return ""
    stop = int(np.argmin(ok))
    names = [run.quantities[role][0] for role in ("strength", "peak_load")]
    what = ("the failure of a sample that collapsed" if run.reason is Outcome.SAMPLE_COLLAPSED
            else "a lower bound if the sample had not failed yet")
    return (f"stopped at row {stop} ({run.reason.name.lower()}): {', '.join(names)} are the "
            f"peak of the rows before it and of its first equilibrium ({what}); the moduli are "
            "the first strain step's, NaN if that step did not converge")
