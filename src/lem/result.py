"""The netCDF result of one run: the contract notebooks and the workflow rely on.

Scalars ``young_modulus``, ``poisson_ratio``, ``failure_stress``, ``failure_strain`` (fuses:
``conductivity``, ``failure_current``, ``failure_field``); along ``step``: ``strain``,
``stress`` (fuses: ``field``, ``current``), ``energy``, ``n_broken``, ``iterations``,
``residual``, ``converged``; along ``node``: ``x``, ``y``, the family's dofs (``ux``, ``uy``,
beams ``rotation``, fuses ``potential``), ``damage``; along ``element``: ``node_i``,
``node_j``, ``broken_step``, ``threshold``, the family's forces (springs ``force``; beams
``axial_force``, ``shear_force``, ``moment_i``, ``moment_j``; fuses ``element_current``); along
``break`` and ``burst``: the fracture statistics (post/bursts.py); attributes with the scene,
the method, the status, notes and the generator's facts (mesh counts). Units are those of the scene: lengths in units of the spacing's unit, forces
in those of stiffness x length; 2D stresses are forces per unit length (unit thickness).
"""

from __future__ import annotations

import functools
from dataclasses import replace
import hashlib
import json
from pathlib import Path

import numpy as np
import xarray as xr

from ._version import __version__
from .atomic import write_atomic  # noqa: F401 (re-exported: lem.write_atomic)
from .drive.driver import Run
from .post.bursts import burst_sizes
from .geometry.phases import MATRIX, NODE_PHASES, PARTICLE
from .post.contacts import contact_forces
from .post.forces import force_statistics
from .post.measure import measure
from .post.stress import mean_stress, node_stress
from .scene import PHASES

FORCE_PER_LENGTH = "force / length (2D stress, unit thickness)"


@functools.lru_cache(maxsize=None)
def source_hash() -> str:
    """SHA-256 (first 16 hex digits) of the package's Python sources: the workflow passes it as
    a rule parameter, so editing the code reruns what the code produces."""
    root = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _var(dims, data, units, long_name, **extra):
    attrs = {"units": units, "long_name": long_name}
    attrs.update(extra)
    return (dims, data, attrs)


# The macroscopic quantities by role, named per family: the same row layout serves springs and
# beams (mechanical) and fuses (electrical; sec. 3, Herrmann & Roux).
QUANTITIES = {
    "mechanical": {
        "modulus": ("young_modulus", FORCE_PER_LENGTH,
                    "Young modulus (initial slope of stress vs strain)"),
        "strength": ("failure_stress", FORCE_PER_LENGTH,
                     "failure stress sigma_Y (peak stress; negative in compression)"),
        "peak_load": ("failure_strain", "1", "strain at the peak stress"),
        "load": ("strain", "1", "imposed strain (grip displacement / L, eq. 2)"),
        "response": ("stress", FORCE_PER_LENGTH,
                     "stress (grip reaction / width, eq. 2) after the row's failures"),
        "elastic": ("elastic_stress", FORCE_PER_LENGTH,
                    "stress at the row's first equilibrium, before its failures"),
    },
    "electrical": {
        "modulus": ("conductivity", "current / potential",
                    "conductivity (current density over field, initial slope)"),
        "strength": ("failure_current", "current / length",
                     "failure current (peak current per unit width)"),
        "peak_load": ("failure_field", "potential / length", "field at the peak current"),
        "load": ("field", "potential / length", "imposed field (potential drop / L, eq. 2)"),
        "response": ("current", "current / length",
                     "current per unit width through the grips after the row's failures"),
        "elastic": ("elastic_current", "current / length",
                    "current per unit width at the row's first equilibrium, before failures"),
    },
}


def quantities(family: str) -> dict:
    return QUANTITIES["electrical" if family == "fuse" else "mechanical"]


def to_dataset(run: Run) -> xr.Dataset:
    m = measure(run)
    h = run.history
    net = run.network
    model = run.model
    q = quantities(model.family)
    nsteps = len(h.strain)
    lx, ly = net.size

    def named(role, dims, data):
        name, units, long_name = q[role]
        return name, _var(dims, data, units, long_name)

    data = dict([
        named("modulus", (), m.young_modulus),
        named("strength", (), m.failure_stress),
        named("peak_load", (), m.failure_strain),
        named("load", ("step",), np.asarray(h.strain)),
        named("response", ("step",), np.asarray(h.stress)),
        named("elastic", ("step",), np.asarray(h.elastic_stress)),
    ])
    if model.length_dofs:
        data["poisson_ratio"] = _var((), m.poisson_ratio, "1", "Poisson ratio (homogeneous "
                                     "strain fitted to the load-carrying nodes' displacements)")
    data.update({
        "energy": _var(("step",), np.asarray(h.energy), "force length" if model.length_dofs
                       else "power", "elastic energy stored after the row (eq. 17)"),
        "n_broken": _var(("step",), np.asarray(h.n_broken, dtype=np.int64), "1",
                         "elements broken so far"),
        "iterations": _var(("step",), np.asarray(h.iterations, dtype=np.int64), "1",
                           "solver iterations in the row (all relaxation cycles)"),
        "cycles": _var(("step",), np.asarray(h.cycles, dtype=np.int64), "1",
                       "relaxation cycles (break, re-equilibrate) in the row"),
        "residual": _var(("step",), np.asarray(h.residual), "1",
                         "final residual: max free-dof force / (k a |strain|)"),
        "converged": _var(("step",), np.asarray(h.converged, dtype=np.int8), "1",
                          "1 if every equilibrium of the row met the tolerance"),
        "step_wall_time": _var(("step",), np.asarray(h.wall_time), "s", "wall time of the row"),
        "x": _var(("node",), net.positions[:, 0], "length", "reference x position"),
        "y": _var(("node",), net.positions[:, 1], "length", "reference y position"),
    })
    for c, (name, units, long_name) in enumerate(model.node_variables):
        data[name] = _var(("node",), run.u_final[:, c], units, long_name)
    broken = run.broken_step >= 0
    degree = np.bincount(net.node_i, minlength=net.n_nodes) + np.bincount(
        net.node_j, minlength=net.n_nodes)
    lost = np.bincount(net.node_i[broken], minlength=net.n_nodes) + np.bincount(
        net.node_j[broken], minlength=net.n_nodes)
    data["damage"] = _var(("node",), np.divide(lost, degree, out=np.zeros(net.n_nodes),
                                               where=degree > 0), "1",
                          "damage map: fraction of the node's elements broken")
    data.update({
        "node_i": _var(("element",), net.node_i, "1", "first node of the element"),
        "node_j": _var(("element",), net.node_j, "1", "second node of the element"),
        "broken_step": _var(("element",), run.broken_step, "1",
                            "step (event) at which the element broke, -1 if intact"),
        "threshold": _var(("element",), model.threshold, q_threshold(model.family),
                          "rupture threshold of the element (drawn where disordered)"),
    })
    if "axis" in net.labels:
        data["axis"] = _var(("element",), net.labels["axis"].astype(np.int8), "1",
                            "lattice axis: 0, 1, 2 for 0, 60, 120 degrees")
    forces = model.forces(run.u_final)
    for c, (name, units, long_name) in enumerate(model.force_variables):
        data[name] = _var(("element",), forces[:, c], units, long_name)
    b = run.breaks
    data.update({
        "break_element": _var(("break",), np.asarray(b.element, dtype=np.int64), "1",
                              "element broken, in order of breaking"),
        "break_" + q["response"][0]: _var(("break",), np.asarray(b.stress, dtype=float),
                                          q["response"][1], "macroscopic "
                                          f"{q['response'][0]} of the state it broke from"),
        "break_energy_released": _var(("break",), np.asarray(b.energy_released, dtype=float),
                                      data["energy"][2]["units"], "elastic energy released "
                                      "at fixed grips by the break (shared within a cycle)"),
        "burst_size": _var(("burst",), burst_sizes(np.asarray(b.stress, dtype=float)), "1",
                           "elements broken in each burst at one imposed load (post/bursts.py)"),
    })
    if model.length_dofs >= 2:
        data.update(stress_variables(model, run.u_final, run.elastic_end_forces))
    data.update(phase_variables(net))
    ds = xr.Dataset(data, coords={"step": np.arange(nsteps)})
    ds["step"].attrs = {"units": "1", "long_name": "load row (0 = unloaded)"}
    if net.particles is not None and "phase_stress_xx" in ds:
        ds = ds.assign_coords(solid_phase=["particle", "matrix"])
    ds.attrs = {
        "title": "lem: lattice element method run",
        "lem_version": __version__,
        "lem_source_hash": source_hash(),
        "scene": json.dumps(run.scene.to_dict()),
        "element_family": model.family,
        "solver_method": run.method,
        "solver_method_reason": run.method_reason,
        "status": run.status,
        "converged": int(all(h.converged)),
        "factorisations": run.factorisations,
        "low_rank_updates": run.updates,
        "wall_time_s": run.wall_time,
        "notes": " | ".join(run.notes),
        "strain_step_overshoot": run.step_overshoot,
        "L_x": lx,
        "L_y": ly,
        "n_nodes": net.n_nodes,
        "n_elements": int(net.n_elements),
        "dofs_per_node": model.dofs,
    }
    ds.attrs.update(net.attrs)
    return ds


STRESS = (("xx", 0, 0), ("yy", 1, 1))


def stress_variables(model, u: np.ndarray, elastic_end_forces=None) -> dict:
    """Node stresses (post/stress.py) and, on a granular network, the phase means and the
    contact forces (post/contacts.py) at the last step; the contacts' normal forces also at the
    first step's equilibrium (before any break), with their statistics (post/forces.py)."""
    net = model.network
    out = {}
    sigma = None
    if net.triangles is not None:
        sigma = node_stress(model, u)
        out.update({f"stress_{c}": _var(("node",), sigma[:, a, b], FORCE_PER_LENGTH,
                                        f"node stress sigma_{c} (virial of its elements over "
                                        "its cell area, tension positive; last step)")
                    for c, a, b in STRESS})
        out["stress_xy"] = _var(("node",), 0.5 * (sigma[:, 0, 1] + sigma[:, 1, 0]),
                                FORCE_PER_LENGTH, "node shear stress sigma_xy (symmetric part; "
                                "last step)")
        out["cell_area"] = _var(("node",), net.cell_area, "length^2",
                                "area the node stands for")
    if net.particles is None:
        return out
    con = contact_forces(net, model.end_forces(u), sigma)
    if sigma is None and net.triangles is None and hasattr(model, "ratio"):
        # the beam-particle model: each contact is one bond, its section the beam's width
        con = replace(con, contact_length=model.ratio * net.lengths)
    if sigma is not None:
        phase = net.node_labels["phase"]
        means = np.array([mean_stress(sigma, net.cell_area, np.flatnonzero(phase == code))
                          for code in (PARTICLE, MATRIX)])
        for c, a, b in STRESS + (("xy", 0, 1),):
            sym = 0.5 * (means[:, a, b] + means[:, b, a])
            out[f"phase_stress_{c}"] = _var(("solid_phase",), sym, FORCE_PER_LENGTH,
                                            f"area-weighted mean sigma_{c} of the phase's nodes")
    out.update({
        "particle_i": _var(("contact",), con.particle_i, "1", "first particle (p < q)"),
        "particle_j": _var(("contact",), con.particle_j, "1", "second particle"),
        "normal_force": _var(("contact",), con.normal_force, "force", "normal contact force: "
                             "sum over the contact section, tension positive (eq. 25)"),
        "tangential_force": _var(("contact",), con.tangential_force, "force",
                                 "tangential contact force along t = n turned +90 deg"),
        "normal_x": _var(("contact",), con.normal[:, 0], "1", "contact normal n (branch "
                         "vector, centre of particle_i to centre of particle_j), x"),
        "normal_y": _var(("contact",), con.normal[:, 1], "1", "contact normal n, y"),
        "contact_length": _var(("contact",), con.contact_length, "length",
                               "length L of the contact section (line-crossing count)"),
        "stress_normal_force": _var(("contact",), con.stress_normal_force, "force",
                                    "L n.sigma.n: eq. 25 integrated over the section"),
        "stress_tangential_force": _var(("contact",), con.stress_tangential_force, "force",
                                        "-L t.sigma.n: eq. 25 integrated over the section"),
        "contact_elements": _var(("contact",), con.n_elements, "1",
                                 "elements in the contact's section"),
    })
    if elastic_end_forces is None:
        return out
    first = contact_forces(net, elastic_end_forces, None)
    out["elastic_normal_force"] = _var(("contact",), first.normal_force, "force",
                                       "normal contact force at the first step's equilibrium "
                                       "(before any break), tension positive")
    out["elastic_tangential_force"] = _var(("contact",), first.tangential_force, "force",
                                           "tangential contact force at the first step's "
                                           "equilibrium")
    for sign, stats in force_statistics(first.normal_force).items():
        out[f"contacts_{sign}"] = _var((), stats["contacts"], "1",
                                       f"contacts in {sign} (first step)")
        out[f"weak_fraction_{sign}"] = _var((), stats["weak_fraction"], "1",
                                            f"fraction of the contacts in {sign} carrying less "
                                            "than their mean force (first step; Fig. 11)")
        out[f"strong_decay_{sign}"] = _var((), stats["strong_decay"], "1",
                                           f"decay rate b of p(f/<f>) ~ exp(-b f/<f>) above the "
                                           f"mean, {sign} (first step; post/forces.py)")
    return out


def phase_variables(net) -> dict:
    """Node and element phases, particle ids and the particles of a granular network."""
    if net.particles is None:
        return {}
    return {
        "phase": _var(("node",), net.node_labels["phase"], "1", "phase of the node",
                      flag_values=np.arange(len(NODE_PHASES), dtype=np.int8),
                      flag_meanings=" ".join(NODE_PHASES)),
        "particle": _var(("node",), net.node_labels["particle"].astype(np.int64), "1",
                         "particle the node lies in (-1: matrix or pore)"),
        "element_phase": _var(("element",), net.labels["phase"], "1", "phase of the element",
                              flag_values=np.arange(len(PHASES), dtype=np.int8),
                              flag_meanings=" ".join(PHASES)),
        "particle_x": _var(("particle",), net.particles["x"], "length", "particle centre x"),
        "particle_y": _var(("particle",), net.particles["y"], "length", "particle centre y"),
        "particle_radius": _var(("particle",), net.particles["radius"], "length",
                                "particle radius"),
    }


def q_threshold(family: str) -> str:
    return "current" if family == "fuse" else "force"


def load_runs(keys, paths) -> dict:
    """``key -> Dataset`` of run files, read whole and closed (the collect steps)."""
    runs = {}
    for key, path in zip(keys, paths):
        with xr.open_dataset(path) as ds:
            runs[key] = ds.load()
    return runs
