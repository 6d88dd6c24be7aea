"""The netCDF result of one run: the contract notebooks and the workflow rely on.

:data:`CONTRACT` is the one table of what a result holds: every variable with its dims, units,
long name and the runs that have it (a group of lem.post.quantities.APPLIES), every attribute
with its meaning. The rows of a family's own quantities (its macroscopic quantities by role,
its dofs and forces, its threshold's units) come from the family's declarations
(lem.elements.base.ElementModel). :func:`to_dataset` maps the quantities post-processing
computed (lem.post.quantities) to an xarray Dataset through the table, nothing else; the CLI's
help text, the README's result table and docs/results.md are generated from it
(``lem contract`` prints docs/results.md; tests check they agree). Units are those of the scene: lengths in
units of the spacing's unit, forces in those of stiffness x length; 2D stresses are forces per
unit length (unit thickness).
"""

from __future__ import annotations

import json
import re

import numpy as np

from .drive.cell import CellRecord
from .drive.record import RunRecord
from .elements.base import FORCE_PER_LENGTH, ROLES
from .elements.registry import FAMILIES
from .geometry.phases import NODE_PHASES, PHASES
from .loading import CELL_CONTRACT, LOADINGS
from .outcomes import flag_attrs
from .post.cell import VOIGT, cell_moduli
from .post.quantities import run_quantities
from .provenance import provenance
from .variables import Attribute, Variable


PHASE_STRESS = "area-weighted mean sigma_{} of the phase's nodes"
# The family's rows, filled from its declarations (family_rows): "role:<role>" takes the
# name, units and long name of that role (MECHANICAL / ELECTRICAL in lem.elements.base).
ROLE_DIMS = {"modulus": (), "strength": (), "peak_load": (), "load": ("step",),
             "response": ("step",), "elastic": ("step",), "energy": ("step",)}

CONTRACT = (
    Variable("step", ("step",), "1", "load row (0 = unloaded)", "all", coord=True),
    Variable("n_broken", ("step",), "1", "elements broken so far", "all"),
    Variable("iterations", ("step",), "1", "solver iterations in the row (all relaxation "
             "cycles)", "all"),
    Variable("cycles", ("step",), "1", "relaxation cycles (break, re-equilibrate) in the row",
             "all"),
    Variable("residual", ("step",), "1", "final residual: max free-dof force / (k a |strain|)",
             "all"),
    Variable("converged", ("step",), "1", "1 if every equilibrium of the row met the "
             "tolerance", "all"),
    Variable("outcome", ("step",), "1", "how the row's equilibria ended: converged, or why "
             "the last did not (lem.outcomes)", "all", flag_attrs()),
    Variable("step_wall_time", ("step",), "s", "wall time of the row", "all"),
    Variable("x", ("node",), "length", "reference x position", "all"),
    Variable("y", ("node",), "length", "reference y position", "all"),
    Variable("damage", ("node",), "1", "damage map: fraction of the node's elements broken",
             "all"),
    Variable("node_i", ("element",), "1", "first node of the element", "all"),
    Variable("node_j", ("element",), "1", "second node of the element", "all"),
    Variable("broken_step", ("element",), "1", "step (event) at which the element broke, -1 "
             "if intact", "all"),
    Variable("axis", ("element",), "1", "lattice axis: 0, 1, 2 for 0, 60, 120 degrees",
             "lattice"),
    Variable("break_element", ("break",), "1", "element broken, in order of breaking", "all"),
    Variable("break_energy_released", ("break",), "energy", "elastic energy released at "
             "fixed grips by the break (shared within a cycle)", "all"),
    Variable("dissipated_energy", ("step",), "energy", "energy dissipated so far: the elastic "
             "energy released at fixed grips by every failure event (breaks and softening "
             "teeth) up to the row", "softening"),
    Variable("element_damage", ("element",), "1", "damage at the last step: 1 - the "
             "element's secant stiffness over its own (1: broken)", "softening"),
    Variable("element_fracture_area_ratio", ("element",), "1", "the area the element "
             "dissipates its fracture energy over, over its facet's: 1, or its facet's "
             "projection on the crack plane at its onset (element.fracture_area projected; NaN "
             "where it never softened)", "softening"),
    Variable("break_tooth", ("break",), "1", "the saw-tooth step the event left the element "
             "in (element.teeth: it broke)", "softening"),
    Variable("burst_size", ("burst",), "1", "elements broken in each burst at one imposed load "
             "(post/bursts.py)", "all"),
    *(Variable(f"stress_{c}", ("node",), FORCE_PER_LENGTH, f"node stress sigma_{c} (virial of "
               "its elements over its cell area, tension positive; last step)", "cells")
      for c in ("xx", "yy")),
    Variable("stress_xy", ("node",), FORCE_PER_LENGTH, "node shear stress sigma_xy (symmetric "
             "part; last step)", "cells"),
    Variable("cell_area", ("node",), "length^2", "area the node stands for", "cells"),
    Variable("solid_phase", ("solid_phase",), "1", "solid phase of the phase means",
             "phase_stress", coord=True),
    *(Variable(f"phase_stress_{c}", ("solid_phase",), FORCE_PER_LENGTH, PHASE_STRESS.format(c),
               "phase_stress") for c in ("xx", "yy", "xy")),
    Variable("particle_i", ("contact",), "1", "first particle (p < q)", "contacts"),
    Variable("particle_j", ("contact",), "1", "second particle", "contacts"),
    Variable("normal_force", ("contact",), "force", "normal contact force: sum over the "
             "contact section, tension positive (eq. 25)", "contacts"),
    Variable("tangential_force", ("contact",), "force", "tangential contact force along "
             "t = n turned +90 deg", "contacts"),
    Variable("normal_x", ("contact",), "1", "contact normal n (branch vector, centre of "
             "particle_i to centre of particle_j), x", "contacts"),
    Variable("normal_y", ("contact",), "1", "contact normal n, y", "contacts"),
    Variable("contact_length", ("contact",), "length", "length L of the contact section "
             "(line-crossing count)", "contacts"),
    Variable("stress_normal_force", ("contact",), "force", "L n.sigma.n: eq. 25 integrated "
             "over the section", "contacts"),
    Variable("stress_tangential_force", ("contact",), "force", "-L t.sigma.n: eq. 25 "
             "integrated over the section", "contacts"),
    Variable("contact_elements", ("contact",), "1", "elements in the contact's section",
             "contacts"),
    Variable("elastic_normal_force", ("contact",), "force", "normal contact force at the "
             "first step's equilibrium (before any break), tension positive", "first_contacts"),
    Variable("elastic_tangential_force", ("contact",), "force", "tangential contact force at "
             "the first step's equilibrium", "first_contacts"),
    *(row for sign in ("compression", "tension") for row in (
        Variable(f"contacts_{sign}", (), "1", f"contacts in {sign} (first step)",
                 "first_contacts"),
        Variable(f"weak_fraction_{sign}", (), "1", f"fraction of the contacts in {sign} "
                 "carrying less than their mean force (first step; Fig. 11)", "first_contacts"),
        Variable(f"strong_decay_{sign}", (), "1", f"decay rate b of p(f/<f>) ~ exp(-b f/<f>) "
                 f"above the mean, {sign} (first step; post/forces.py)", "first_contacts"))),
    Variable("phase", ("node",), "1", "phase of the node", "granular",
             {"flag_values": np.arange(len(NODE_PHASES), dtype=np.int8),
              "flag_meanings": " ".join(NODE_PHASES)}),
    Variable("particle", ("node",), "1", "particle the node lies in (-1: matrix or pore)",
             "granular"),
    Variable("element_phase", ("element",), "1", "phase of the element", "granular",
             {"flag_values": np.arange(len(PHASES), dtype=np.int8),
              "flag_meanings": " ".join(PHASES)}),
    Variable("particle_x", ("particle",), "length", "particle centre x", "granular"),
    Variable("particle_y", ("particle",), "length", "particle centre y", "granular"),
    Variable("particle_radius", ("particle",), "length", "particle radius", "granular"),
)

ATTRIBUTES = (
    Attribute("title", "lem: lattice element method run"),
    Attribute("length_unit", "the unit of lengths (units.length; length: lattice units)"),
    Attribute("force_unit", "the unit of forces (units.force; force: lattice units)"),
    Attribute("lem_version", "the package version"),
    Attribute("lem_source_hash", "hash of the sources that made it (lem.provenance)"),
    Attribute("scene", "the resolved scene, JSON"),
    Attribute("element_family", "element.type"),
    Attribute("dofs_per_node", "dofs per node of the family"),
    Attribute("solver_method", "the method that ran (auto resolved)"),
    Attribute("solver_method_reason", "why that method"),
    Attribute("solver_ordering", "the elimination order of the factor (auto resolved)"),
    Attribute("status", "how the run ended, in words (not converged: why)"),
    Attribute("reason", "how the run ended, by name: one of the outcome variable's "
              "flag_meanings (lem.outcomes)"),
    Attribute("converged", "1 if the run ended for a reason that is not a solver's failure "
              "(every row converged, or the last is a confined sample's collapse)"),
    Attribute("partial_history", "for a run that stopped: which scalars come from the rows "
              "before the stop, and what they are (empty for a whole run)"),
    Attribute("notes", "what a user must read, ' | '-separated (strain steps too large, "
              "buckling, folded mesh, ...)"),
    Attribute("note_names", "the notes by name, space-separated, in the order of notes "
              "(strain_steps_too_large, buckled, ...)"),
    Attribute("strain_step_overshoot", "largest failure index - 1 found at a step's first "
              "check"),
    Attribute("factorisations", "sparse factorisations made"),
    Attribute("low_rank_updates", "rank-1 terms added to factors instead (solve/updates.py)"),
    Attribute("wall_time_s", "wall time of the simulation, s"),
    Attribute("L_x", "sample size along x (eq. 2)"),
    Attribute("L_y", "sample size along y (eq. 2)"),
    Attribute("n_nodes", "nodes"),
    Attribute("n_elements", "elements"),
    Attribute("triangles", "triangles of the full lattice", "lattice"),
    Attribute("inverted_triangles", "of them, folded by alpha (non-positive area)", "lattice"),
    Attribute("shortest_element", "shortest element over the spacing", "lattice"),
    Attribute("short_elements", "elements shorter than a/10", "lattice"),
    Attribute("periodic", "lattice.periodic of a cell: x or xy", "periodic"),
    Attribute("image_nodes", "image nodes the wrapped elements end on", "periodic"),
    Attribute("disk_diameter", "diameter D of the disk cut from the lattice", "disk"),
    Attribute("particles", "particles of the packing (or of the image)", "granular"),
    Attribute("image", "packing.image: the labelled image the phases came from", "image"),
    Attribute("image_pixels", "packing.image: its width x height in pixels", "image"),
    Attribute("pixel_size", "packing.image: a pixel's width in lengths", "image"),
    Attribute("saw_tooth_ripple", "how far the softening teeth stand off their law, the "
              "largest over the elements: element.teeth_fit ripple, the factor s they ride above "
              "it (~ (w_c E_0 / (f_t l))^(1/(2 element.teeth))), the peaks biased up by a part "
              "of s - 1; stretch, the factor the law's openings are stretched by "
              "(docs/materials.md); at each facet's whole G_F: with element.fracture_area "
              "projected an upper bound (both fall with the G_F a facet's share leaves it)",
              "softening"),
    Attribute("random_nodes", "nodes of the random lattice (lattice.kind random)", "random"),
    Attribute("packing_fraction", "area fraction of the disks in their box", "granular"),
    Attribute("packing_status", "why the packer stopped", "granular"),
    Attribute("contact_friction", "Coulomb friction of particles touching without a bond "
              "(model.friction; cohesive-dem only)", "granular"),
)
GRANULAR_LATTICE_ATTRIBUTES = ("area_fraction_particle", "area_fraction_matrix",
                               "area_fraction_pore", "matrix_fraction_nodes",
                               *(f"nodes_{p}" for p in NODE_PHASES),
                               *(f"elements_{p}" for p in PHASES))
BOND_ATTRIBUTES = ("bonds", "bond_gap", "mean_coordination")


def family_rows(quantities: dict, node_variables: tuple, force_variables: tuple,
                threshold_units: str) -> tuple[Variable, ...]:
    """The rows a family's declarations give: its quantities by role, its dofs along node,
    its forces along element, its threshold and its break stress."""
    rows = [Variable(quantities[role][0], ROLE_DIMS[role], quantities[role][1],
                     quantities[role][2], "all") for role in ROLES]
    rows += [Variable(n, ("node",), u, ln, "all") for n, u, ln in node_variables]
    rows += [Variable(n, ("element",), u, ln, "all") for n, u, ln in force_variables]
    rows.append(Variable("threshold", ("element",), threshold_units,
                         "rupture threshold of the element (drawn where disordered)", "all"))
    rows.append(break_row(quantities["response"], "all"))
    return tuple(rows)


def break_row(response: tuple, has: str) -> Variable:
    """The break log's row of a response role (name, units, long_name)."""
    name, units, _ = response
    return Variable("break_" + name, ("break",), units,
                    f"macroscopic {name} of the state it broke from", has)


def contract(run: RunRecord) -> dict[str, Variable]:
    """name -> row of every variable a run's result may hold (the family's rows with it)."""
    rows = family_rows(run.quantities, run.node_variables, run.force_variables,
                       run.threshold_units) + CONTRACT + run.scene.mode.variables
    energy = run.quantities["energy"][1]
    table = {}
    for row in rows:
        if row.units == "energy":  # in the units of the family's energy
            row = Variable(row.name, row.dims, energy, row.long_name, row.has, row.extra)
        table[row.name] = row
    return table


def cell_parts(run: CellRecord) -> tuple[dict, set, dict]:
    """:func:`result_parts` of a periodic cell."""
    moduli = cell_moduli(run)
    net = run.network
    fr = run.fracture
    broken_step = np.full(net.n_elements, -1, dtype=np.int64)
    broken_step[fr.breaks] = 2 * np.arange(1, fr.breaks.size + 1) - 1
    peak = int(np.argmax(np.abs(fr.stress))) if fr.breaks.size else None
    values = {**moduli, "step": np.arange(fr.strain.size), "strain": fr.strain,
              "stress": fr.stress, "n_broken": fr.n_broken,
              "failure_stress": fr.stress[peak] if peak is not None else np.nan,
              "failure_strain": fr.strain[peak] if peak is not None else np.nan,
              "break_element": fr.breaks, "broken_step": broken_step,
              "voigt": np.array(VOIGT), "voigt_strain": np.array(VOIGT),
              "load_case": np.array(run.cases), "cell_ux": run.u[:, :, 0],
              "cell_uy": run.u[:, :, 1], "x": net.positions[:, 0], "y": net.positions[:, 1],
              "master": net.images.master, "node_i": net.node_i, "node_j": net.node_j}
    variables = {row.name: (row.dims, values[row.name], {"units": row.units,
                                                        "long_name": row.long_name})
                 for row in CELL_CONTRACT}
    coords = {row.name for row in CELL_CONTRACT if row.coord}
    attrs = {"title": "lem: lattice element method run (periodic cell)", **provenance(),
             "scene": json.dumps(run.scene.to_dict()), "element_family": run.family,
             "dofs_per_node": run.dofs, "solver_method": "periodic cell",
             "solver_method_reason": "lattice.periodic: the tied stiffness's factor, the "
             "elastic moduli, then events under uniaxial stress (lem.drive.cell)",
             "status": fr.status, "reason": fr.reason.name.lower(), "converged": 1,
             "notes": " | ".join(n.text for n in run.notes),
             "note_names": " ".join(n.name for n in run.notes), "wall_time_s": run.wall_time,
             "L_x": net.size[0], "L_y": net.size[1], "n_nodes": net.n_nodes,
             "n_elements": net.n_elements, **{k: v for k, v in net.attrs.items()}}
    return variables, coords, attrs


def in_units(units: str, scene) -> str:
    """A contract row's units in the scene's (``units`` section): the words force and length
    replaced by the named units (N, mm, ...); lattice units as they are."""
    named = {"force": scene.units.force, "length": scene.units.length}
    return re.sub(r"\b(force|length)\b", lambda m: named[m.group(1)], units)


def with_units(parts: tuple, scene, family: str) -> tuple[dict, set, dict]:
    """Result parts with every variable's units in the scene's, and the units as
    attributes; a family whose stresses are per area (its ``stress_units``: a facet's
    thickness) has the loadings' 2D stresses per area too, and its loads are the sample's."""
    variables, coords, attrs = parts
    stress = FAMILIES[family].stress_units
    for _, _, var_attrs in variables.values():
        if stress != FORCE_PER_LENGTH:
            if var_attrs["units"] == FORCE_PER_LENGTH:
                var_attrs["units"] = stress
            var_attrs["long_name"] = var_attrs["long_name"].replace(" per unit thickness", "")
        var_attrs["units"] = in_units(var_attrs["units"], scene)
    attrs.update(length_unit=scene.units.length, force_unit=scene.units.force)
    return variables, coords, attrs


def result_parts(run: RunRecord | CellRecord) -> tuple[dict, set, dict]:
    """The result of a finished run as plain parts: variables (name -> (dims, values, attrs)),
    the names among them that are coordinates, and the attributes, in the scene's units."""
    if isinstance(run, CellRecord):
        return with_units(cell_parts(run), run.scene, run.family)
    q = run_quantities(run)
    table = contract(run)
    unknown = sorted(set(q.variables) - set(table))
    if unknown:
        raise KeyError(f"quantities without a row in lem.result.CONTRACT: {unknown}")
    variables = {}
    for name, value in q.variables.items():
        row = table[name]
        variables[name] = (row.dims, value, {"units": row.units, "long_name": row.long_name,
                                             **row.extra})
    coords = {name for name in variables if table[name].coord}
    attrs = {"title": "lem: lattice element method run", **provenance(), **q.attributes}
    return with_units((variables, coords, attrs), run.scene, run.family)


def to_dataset(run: RunRecord):
    """The result Dataset of a finished run (``lem.simulate``)."""
    import xarray as xr  # here, not at import: a run that writes a file needs no xarray

    variables, coords, attrs = result_parts(run)
    ds = xr.Dataset({k: v for k, v in variables.items() if k not in coords},
                    coords={k: v for k, v in variables.items() if k in coords})
    ds.attrs = attrs
    return ds


def write_result(run: RunRecord, path, keep_existing: bool = False) -> tuple[dict, dict]:
    """Write the result file of a finished run (atomically, netCDF4 alone: no xarray in the
    process; ``keep_existing`` for a cache: lem.atomic.atomic_path); returns its variables
    and attributes."""
    from .netcdf import write_netcdf

    variables, _, attrs = result_parts(run)
    write_netcdf(path, variables, attrs, keep_existing)
    return variables, attrs


# the runs of each APPLIES group, in words (the generated tables)
HAS_TEXT = {"all": "every run", "mechanical": "springs, beams",
            "confined": "with loading.confinement > 0",
            "lattice": "on the triangular lattice", "cells": "springs, beams on the lattice",
            "granular": "with particles", "contacts": "springs, beams with particles",
            "phase_stress": "springs, beams with particles on the lattice",
            "first_contacts": "springs, beams with particles (first equilibrium)",
            "periodic": "periodic cells (lattice.periodic)",
            "disk": "disks (lattice.shape disk)",
            "softening": "softening laws (element.softening, facets)",
            "gauged": "with a gauge (a notched beam's crack mouth)",
            "image": "with phases from an image", "random": "on a random lattice"}


def contract_rows() -> list[tuple[str, str, str, str, str]]:
    """(name, dims, units, long name, runs) of every variable of every registered family:
    a family's rows name the families that have them."""
    from .elements import FAMILIES

    merged: dict[str, list] = {}
    for fam in FAMILIES.values():
        for row in family_rows(fam.quantities, fam.node_variables, fam.force_variables,
                               fam.threshold_units):
            merged.setdefault(row.name, [row, {}])[1].setdefault(row.units, []).append(
                fam.family)
    out = []
    for row, units in merged.values():
        text = "; ".join(f"{u} ({', '.join(f)})" for u, f in units.items()) if len(units) > 1 \
            else next(iter(units))
        owners = sorted({f for fams in units.values() for f in fams}, key=list(FAMILIES).index)
        out.append((row.name, _dims(row.dims), text, row.long_name, ", ".join(owners)))
    energy = "; ".join(sorted({f"{fam.quantities['energy'][1]}" for fam in FAMILIES.values()}))
    for row in CONTRACT:
        units = energy if row.units == "energy" else row.units
        out.append((row.name, _dims(row.dims), units, row.long_name, HAS_TEXT[row.has]))
    out += loading_rows({o[0] for o in out})
    out += [(row.name, _dims(row.dims), row.units, row.long_name, HAS_TEXT[row.has])
            for row in CELL_CONTRACT]
    return out


def loading_rows(known: set) -> list[tuple[str, str, str, str, str]]:
    """The rows the registered loadings add: the roles a test names itself (shear, platens,
    bending) and its own variables, each with the modes that have it."""
    owners: dict[tuple, list] = {}
    for mode, loading in LOADINGS.items():
        roles = loading.roles or {}
        rows = [Variable(name, ROLE_DIMS[role], units, long_name, "mechanical")
                for role, (name, units, long_name) in roles.items()]
        if "response" in roles:
            rows.append(break_row(roles["response"], "mechanical"))
        for row in (*rows, *loading.variables):
            if row.name in known:
                continue
            key = (row.name, _dims(row.dims), row.units, row.long_name, row.has)
            owners.setdefault(key, []).append(mode)
    return [(name, dims, units, long_name, f"loading.mode {', '.join(modes)}"
             + ("" if has == "all" else f": {HAS_TEXT[has]}"))
            for (name, dims, units, long_name, has), modes in owners.items()]


def loading_attributes() -> dict[str, tuple]:
    """name -> (Attribute, modes) of the attributes the registered loadings add."""
    out: dict[str, tuple] = {}
    for mode, loading in LOADINGS.items():
        for attribute in loading.attributes:
            out[attribute.name] = (attribute, out.get(attribute.name, (attribute, ()))[1]
                                   + (mode,))
    return out


def attribute_names() -> set[str]:
    """Every attribute a result may hold (the table's, the granular and bonded networks',
    the loadings')."""
    return ({a.name for a in ATTRIBUTES} | set(GRANULAR_LATTICE_ATTRIBUTES)
            | set(BOND_ATTRIBUTES) | set(loading_attributes()))


def _dims(dims: tuple) -> str:
    return ", ".join(dims) if dims else "scalar"


def contract_document() -> str:
    """docs/results.md: the contract's tables under a title (``lem contract``)."""
    return ("# The result of a run\n\nGenerated from `lem.result.CONTRACT` by `lem contract > "
            "docs/results.md` (a test checks it is current).\n\n" + contract_markdown())


def contract_markdown() -> str:
    """The contract as markdown tables (docs/results.md): variables, then
    attributes."""
    lines = ["| variable | dims | units | long name | runs that have it |",
             "|---|---|---|---|---|"]
    lines += [f"| `{n}` | {d} | {u} | {ln} | {h} |" for n, d, u, ln, h in contract_rows()]
    lines += ["", "| attribute | meaning | runs that have it |", "|---|---|---|"]
    lines += [f"| `{a.name}` | {a.meaning} | {HAS_TEXT[a.has]} |" for a in ATTRIBUTES]
    lines += [f"| `{a.name}` | {a.meaning} | loading.mode {', '.join(modes)} |"
              for a, modes in loading_attributes().values()]
    lines += [f"| `{a}` | mesh counts of a granular lattice (docs/granular.md) | with particles "
              "on the lattice |" for a in GRANULAR_LATTICE_ATTRIBUTES]
    lines += [f"| `{a}` | the contact graph (docs/beam-particle.md) | beam-particle, dem, "
              "cohesive-dem |" for a in BOND_ATTRIBUTES]
    return "\n".join(lines) + "\n"


def contract_summary() -> str:
    """The README's short form of the contract: the variables by dims, grouped by the runs
    that have them."""
    groups: dict[str, dict[str, list]] = {}
    for name, dims, _, _, has in contract_rows():
        groups.setdefault(dims, {}).setdefault(has, []).append(f"`{name}`")
    lines = ["| dims | variables, by the runs that have them |", "|---|---|"]
    lines += [f"| {dims} | " + "; ".join(f"{has}: {', '.join(names)}"
                                        for has, names in by_runs.items()) + " |"
              for dims, by_runs in groups.items()]
    return "\n".join(lines) + "\n"


def contract_text() -> str:
    """The contract for ``lem --help``: the variables by dims and by the runs that have them,
    then the attributes."""
    groups: dict[str, dict[str, list]] = {}
    for name, dims, _, _, has in contract_rows():
        groups.setdefault(dims, {}).setdefault(has, []).append(name)
    lines = ["result (netCDF, written atomically; read with xarray.open_dataset; every variable "
             "has units and long_name; docs/results.md has the table):"]
    for dims, by_runs in groups.items():
        lines.append(f"  {dims}:")
        for has, names in by_runs.items():
            lines += _wrap(names, "" if has == "every run" else f"({has}) ")
    lines.append("  attributes:")
    lines += _wrap([a.name for a in ATTRIBUTES] + list(GRANULAR_LATTICE_ATTRIBUTES)
                   + list(BOND_ATTRIBUTES) + list(loading_attributes()), "")
    lines += ["  failure_stress is the peak of the stress carried just before a break (every",
              "  method); poisson_ratio is fitted over the nodes that carry load. A run whose",
              "  solver did not converge keeps converged = 0 on the failing step, its history",
              "  and the scalars of the rows before it (partial_history says which), its",
              "  reason by name; lem then exits with status 3 (no load path: NaN moduli)."]
    return "\n".join(lines) + "\n"


def _wrap(names: list[str], lead: str, width: int = 92) -> list[str]:
    lines, line = [], "    " + lead
    for name in names:
        piece = name + ", "
        if len(line) + len(piece) > width:
            lines.append(line.rstrip())
            line = "      "
        line += piece
    lines.append(line.rstrip().rstrip(","))
    return lines
