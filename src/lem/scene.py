"""Scenes: what one simulation is, validated once, as frozen dataclasses.

One table (``SPEC``) holds every key with its type, default, allowed values and meaning: the
generic sections here, the ``element`` section from the registered element families and their
failure criteria (lem.elements, each family declaring its own keys). It drives validation, the
defaults, ``lem --help`` and the JSON schema of the workflow, so they cannot drift apart. Any
key may be omitted. A bad value raises :class:`SceneError` naming the key and what is allowed.
``MODEL_TYPES`` is the one table of what each ``model.type`` is.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import yaml

from .elements import COMMON_KEYS, CRITERIA, FAMILIES, criteria_of
from .errors import SceneError
from .geometry.phases import PHASES
from .keys import Key, check, describe

__all__ = ["SPEC", "MODEL_TYPES", "Key", "Scene", "SceneError", "scene_from_dict", "load_scene",
           "element_keys", "phase_keys", "json_schema", "spec_text", "apply_overrides",
           "read_scene_file", "PHASES"]


@dataclass(frozen=True)
class ModelType:
    """What one value of ``model.type`` is."""

    help: str
    mesh: str  # "lattice": the lattice meshes particles and matrix; "bonds": the contact graph
    phases: bool  # phases.* apply (a lattice meshing the phases)
    method: str | None = None  # the one solver it runs on (drive/methods.py), else solver.method
    exact: bool = False  # its forced solver is geometrically exact (can buckle)
    fixed: tuple = ()  # (dotted key, value, allowed in words): keys it needs at one value
    theory: str | None = None  # the bonds' element.theory, set whatever was given (a sweep's
    # element section is its lattice's too)
    contacts: bool = False  # particles touching without a bond repel (model.friction)


# the keys LAMMPS's one elastic equilibrium needs at one value (model.type dem, cohesive-dem)
LAMMPS_FIXED = (("loading.steps", 1, "1 (one elastic equilibrium)"),
                ("element.threshold", float("inf"), ".inf (LAMMPS bonds do not break here)"),
                ("loading.grips", "frictionless", "frictionless"),
                ("solver.method", "auto", "auto (LAMMPS solves it)"))

MODEL_TYPES = {
    "lattice": ModelType("the LEM, a lattice meshing particles and matrix (sec. 2-6)",
                         "lattice", True),
    "beam-particle": ModelType("one beam between the centres of each bonded pair of particles "
                               "of the packing (sec. 7; element.type beam)", "bonds", False),
    "dem": ModelType("that network solved by LAMMPS bpm/rotational, the bonded-particle DEM "
                     "reference (one elastic step; lem.reference.lammps_bpm)", "bonds", False,
                     method="lammps", exact=True, fixed=LAMMPS_FIXED),
    "cohesive-dem": ModelType("the pair-wise cohesive DEM of sec. 6 on that contact graph: "
                              "each bond a normal and a tangential spring at the contact, "
                              "no bending (element.theory set to pair), particles touching "
                              "without a bond repel with friction (LAMMPS bpm/rotational "
                              "without bending or twisting stiffness, pair granular; one "
                              "elastic step; lem.reference.lammps_bpm)", "bonds", False,
                              method="lammps", exact=True, fixed=LAMMPS_FIXED,
                              theory="pair", contacts=True),
}

SECTIONS: dict[str, dict[str, Key]] = {
    "lattice": {
        "nx": Key("int", 50, "nodes in even rows (odd rows hold nx-1), sec. 2", low=2),
        "ny": Key("int", 50, "number of rows, sec. 2", low=2),
        "spacing": Key("float", 1.0, "element rest length a of the regular lattice", low=0,
                       low_open=True, unit="length"),
        "alpha": Key("float", 0.0, "geometric disorder: node moved uniformly in a square of side "
                     "2 alpha a, sec. 5.2", low=0, high=0.5),
        "beta": Key("float", 0.0, "fraction of elements removed at random, sec. 5.2", low=0,
                    high=1, high_open=True),
        "seed": Key("int", 1, "integer seed of every random draw of the sample", low=0),
        "notch": Key("notch", None, "null, one segment [x0, y0, x1, y1] or a list of them, in "
                     "fractions of the node span; elements crossing a segment are removed"),
        "shape": Key("choice", "auto", "the sample cut from the lattice: rectangle (the "
                     "whole lattice), disk (the largest inscribed, for loading.mode "
                     "brazilian; the cut's counts are in the run's notes), or auto: the disk "
                     "for a Brazilian test, else the rectangle",
                     choices=("auto", "rectangle", "disk")),
        "kind": Key("choice", "triangular", "triangular: the regular lattice of sec. 2 (moved by "
                    "alpha); random: the Delaunay triangulation of a hard-core random point "
                    "set with the triangular lattice's density and sides "
                    "(lem.geometry.random_lattice; alpha 0, no particles, not periodic); "
                    "named kind, not type: element.type keeps the dim name type",
                    choices=("triangular", "random")),
        "min_distance": Key("float", 0.6, "random lattice: no two nodes closer than this, in "
                            "spacings (random sequential adsorption jams above about 0.78 at "
                            "this density)", low=0, high=1, low_open=True),
        "periodic": Key("choice", "none", "none, or a periodic cell (lem.drive.cell): its "
                        "moduli, then its fracture event by event under uniaxial stress; x "
                        "wraps the rows (every row nx nodes) between the loading's grips on "
                        "the y sides, the lateral strain free; xy wraps the rows too (ny "
                        "even) and imposes mean strains: E, nu, G, K and the stiffness "
                        "tensor, no edges at all",
                        choices=("none", "x", "xy")),
    },
    "model": {
        "type": Key("choice", "lattice", "; ".join(f"{name}: {m.help}"
                                                    for name, m in MODEL_TYPES.items()),
                    choices=tuple(MODEL_TYPES)),
        "bond_gap": Key("float", 0.05, "beam-particle: particles within this gap (a fraction "
                        "of the mean radius) of contact are bonded; also which touch a wall",
                        low=0),
        "friction": Key("float", 0.5, "cohesive-dem: Coulomb friction coefficient of "
                        "particles that touch without a bond (pair granular: Hooke normal and "
                        "tangential springs of the bonds' median stiffnesses)", low=0),
    },
    "packing": {
        "particles": Key("int", 0, "number of disks packed in the lattice's box (sec. 5.3, 6); "
                         "0: no particles, the homogeneous lattice", low=0),
        "size_ratio": Key("float", 1.5, "large over small disk diameter (bidisperse), or "
                          "largest over smallest (uniform)", low=1),
        "small_fraction": Key("float", 0.5, "number fraction of small disks (bidisperse)",
                              low=0, high=1),
        "distribution": Key("choice", "bidisperse", "disk sizes: bidisperse (two diameters) or "
                            "uniform (diameters uniform between the two)",
                            choices=("bidisperse", "uniform")),
        "fraction": Key("float", 0.0, "area fraction to pack to; 0: grow the disks until the "
                        "packing jams (about 0.82-0.84)", low=0, high=1, high_open=True),
        "seed": Key("int", 1, "seed of the packing (radii, packer), independent of "
                    "lattice.seed", low=0),
        "file": Key("file", None, "null (pack disks), or a packing of your own: .csv (columns "
                    "x, y, r or radius or diameter; optional id; '# box: x0 y0 x1 y1'), .nc "
                    "(x, y, radius), LAMMPS .data (atom_style sphere) or .dump; sets "
                    "packing.particles (docs/granular.md)"),
        "diameter_nodes": Key("float", 8.0, "packing.file: lattice spacings per mean diameter "
                              "(the file's unit is scaled to it)", low=0, low_open=True),
        "lattice": Key("choice", "given", "packing.file, packing.image: given (lattice.nx, ny as "
                       "set, which must hold the box or image) or fit (the smallest lattice "
                       "that holds it: a resolution sweep varies diameter_nodes or pixel_size "
                       "alone)", choices=("given", "fit")),
        "image": Key("file", None, "null, or phases from a labelled image: .png, .tif (imageio) "
                     "or .npy, one integer label per pixel (label_pore, label_matrix, "
                     "label_particle); its particles are the particle label's connected "
                     "components, any shape; matrix.fraction is not read "
                     "(lem.geometry.images, docs/granular.md)"),
        "pixel_size": Key("float", 0.25, "packing.image: a pixel's width in lattice lengths (the "
                          "lattice samples the image at its nodes)", low=0, low_open=True,
                          unit="length"),
        "label_pore": Key("int", 0, "packing.image: the pores' label", low=0),
        "label_matrix": Key("int", 1, "packing.image: the matrix's label", low=0),
        "label_particle": Key("int", 2, "packing.image: the particles' label", low=0),
    },
    "matrix": {
        "fraction": Key("float", 0.2, "fraction of the pore space filled with binding matrix, "
                        "bridges at the contacts first (docs/granular.md); the rest are pores, "
                        "where no element exists", low=0, high=1),
    },
    "phases": {
        name: Key("phase", None, f"element keys of the {name.replace('_', '-')} "
                  f"{'phase' if name in ('particle', 'matrix') else 'interface'} (null or a "
                  "mapping of per-phase element keys; unset keys: the element section's)")
        for name in PHASES
    },
    "loading": {
        "mode": Key("choice", "tension", "uniaxial tension or compression (sec. 4.3); simple "
                    "shear: the loaded grip moved across the load by strain x L, both grips "
                    "clamped (springs, beams); brazilian: a disk (lattice.shape) between two "
                    "rigid platens along the axis; bending: three-point bending, supports on "
                    "the low side, the load on the high side's middle (docs/running.md)",
                    choices=("tension", "compression", "shear", "brazilian", "bending")),
        "axis": Key("choice", "y", "loading direction", choices=("x", "y")),
        "grips": Key("choice", "frictionless", "frictionless: grip nodes slide freely across the "
                     "load, one node pinned; clamped: grip nodes fixed across the load",
                     choices=("frictionless", "clamped")),
        "max_strain": Key("float", 0.02, "imposed strain at the last step", low=0, high=0.5,
                          low_open=True),
        "steps": Key("int", 100, "number of equal strain steps", low=1),
        "contact": Key("float", 3.0, "brazilian: width of each platen's contact, in "
                       "spacings: the rim nodes within half of it of the diameter across the "
                       "load; bending: width of the loaded patch at mid-span", low=0,
                       low_open=True),
        "confinement": Key("float", 0.0, "tension, compression: a pressure on the free sides "
                           "(dead loads on their nodes by tributary length), applied first at "
                           "zero strain, then the axial strain (a biaxial test); 0: none",
                           low=0, unit="force / length"),
        "strip": Key("float", 0.0, "brazilian: elements within this many spacings of a "
                     "platen's nodes do not break (bearing strips: the split starts inside, "
                     "not at the contact); 0: none", low=0),
        "strip_stiffness": Key("float", 1.0, "brazilian: the bearing strips' stiffness (k, "
                               "E_b) as a fraction of the element's: below 1 a soft strip "
                               "spreads the platen's load as a laboratory's packing does",
                               low=0, low_open=True),
        "span": Key("float", 0.8, "bending: support span S as a fraction of the node span "
                    "across the load", low=0, high=1, low_open=True),
        "path": Key("path", None, "null (monotonic to max_strain), or strain targets to go "
                    "to in turn, each in [0, max_strain] along the mode (unload-reload cycles: "
                    "[0.01, 0, 0.02]); the steps keep the size max_strain / steps, each leg "
                    "ending on its target"),
    },
    "failure": {
        "rule": Key("choice", "all-above", "all-above: break every element over its threshold; "
                    "most-critical: break only the one with the largest f/f_c; either way with "
                    "relaxation cycles until none exceeds it, sec. 4.3",
                    choices=("all-above", "most-critical")),
        "max_cycles": Key("int", 100000, "relaxation cycles allowed in one strain step", low=1),
        "stop_stress_ratio": Key("float", 1.0e-2, "stop once elements broke and the stress fell "
                                 "below this fraction of its peak (0: run every step)", low=0,
                                 high=1, high_open=True),
    },
    "solver": {
        "method": Key("choice", "auto", "cg: geometrically exact energy minimisation by "
                      "nonlinear conjugate gradient (sec. 4.1); linear: small-displacement sparse "
                      "solve; event: exact event-driven failure of linear springs (one break "
                      "per event at its exact strain; loading.steps unused, failure.max_cycles "
                      "caps the events); dynamic: damped explicit dynamics to rest (FIRE) on the "
                      "exact energy; newton: Newton's method on the exact energy, its tangent "
                      "shifted until positive definite (converges where NCG stalls: "
                      "compression, fragments; cg falls back to it); auto: chosen for the "
                      "scene, reason in the result",
                      choices=("auto", "cg", "newton", "linear", "event", "dynamic")),
        "tol": Key("float", 1.0e-8, "equilibrium tolerance: largest free-dof force over the "
                   "typical element force k a |strain|", low=0, high=1, low_open=True,
                   high_open=True),
        "accuracy": Key("float", 0.01, "auto: relative error in E and sigma_Y the method may "
                        "add (model and solver error); auto picks the cheapest method expected "
                        "within it (docs/solvers.md). tol is the equilibrium residual",
                        low=0, high=1, low_open=True, high_open=True),
        "max_iter": Key("int", 20000, "iterations allowed to one equilibrium", low=1),
        "residual_stiffness": Key("float", 1.0e-10, "linear, event: stiffness a broken element "
                                  "keeps, relative to its own, so that one factor serves the "
                                  "whole run (error of this order against deleting it; "
                                  "docs/solvers.md)", low=0, high=1e-3, low_open=True),
        "ordering": Key("choice", "auto", "elimination order of the small-displacement factor "
                        "(linear, event): metis (PARDISO's parallel METIS); geometric (nested "
                        "dissection of the network, lem.geometry.ordering: 35-50 % less "
                        "analysis time, solves 1.5-1.8x slower); auto: geometric where no element "
                        "can break (one factorisation, no solve per event), metis otherwise",
                        choices=("auto", "metis", "geometric")),
        "preconditioner": Key("choice", "stiffness", "cg preconditioner: stiffness (factorised "
                              "small-displacement stiffness) or none (plain NCG)",
                              choices=("stiffness", "none")),
        "time_step": Key("float", 0.5, "dynamic: initial time step in units of the critical "
                         "step 2/omega_max (unit nodal masses)", low=0, low_open=True),
        "damping": Key("float", 0.1, "dynamic: FIRE velocity mixing alpha_start", low=0,
                       high=1, low_open=True, high_open=True),
        "processes": Key("int", 1, "model.type dem, cohesive-dem: MPI processes LAMMPS runs "
                         "on (mpirun -np N lmp: its own domain decomposition); 1: the "
                         "library in this process", low=1),
    },
}


def element_table(family: str | None = None) -> dict[str, Key]:
    """The element section's keys: of one family (its own keys, its criteria's, every
    family's), or of all of them (None: the union, each key naming the families it belongs
    to), in the order ``type``, family keys, ``criterion``, criterion keys, common keys."""
    names = list(FAMILIES) if family is None else [family]
    table = {"type": Key("choice", "spring", "element family: " + ", ".join(
        FAMILIES[f].help for f in FAMILIES), choices=tuple(FAMILIES))}
    for f in names:
        for name, key in FAMILIES[f].keys.items():
            owners = table[name].families if name in table else ()
            table[name] = _owned(key, owners + (f,))
    choices = [c for c in CRITERIA if any(f in CRITERIA[c].families for f in names)]
    default = FAMILIES[names[0]].default_criterion
    table["criterion"] = Key("choice", default, "failure criterion: " + "; ".join(
        CRITERIA[c].help for c in choices) + " (default: " + ", ".join(
        f"{f} {FAMILIES[f].default_criterion}" for f in names) + ")", choices=tuple(choices))
    for c in choices:
        mine = tuple(f for f in names if f in CRITERIA[c].families)
        for name, key in CRITERIA[c].keys.items():
            owners = table[name].families if name in table else ()
            table[name] = _owned(key, tuple(dict.fromkeys(owners + mine)))
    for name, key in COMMON_KEYS.items():
        table[name] = key if family is None else _unit(key, name, FAMILIES[family])
    return table


def _owned(key: Key, families: tuple) -> Key:
    return Key(**{**asdict(key), "families": families})


def _unit(key: Key, name: str, family) -> Key:
    """A common key in the family's units (the threshold is a force or a current)."""
    return Key(**{**asdict(key), "unit": family.threshold_units}) if name == "threshold" else key


class _Spec(Mapping):
    """The scene table: section -> key -> Key, the element section built from the registry
    at each look-up (a family registered later is in it)."""

    order = ("lattice", "element", "model", "packing", "matrix", "phases", "loading", "failure",
             "solver")

    def __getitem__(self, section):
        return element_table() if section == "element" else SECTIONS[section]

    def __iter__(self):
        return iter(self.order)

    def __len__(self):
        return len(self.order)


SPEC = _Spec()


@dataclass(frozen=True)
class LatticeScene:
    nx: int
    ny: int
    spacing: float
    alpha: float
    beta: float
    seed: int
    notch: tuple[tuple[float, float, float, float], ...]
    shape: str
    kind: str
    min_distance: float
    periodic: str


@dataclass(frozen=True)
class ElementScene:
    """The element section: the family and the values of its keys (element_table(type));
    each key reads as an attribute (``scene.element.threshold``)."""

    type: str
    values: tuple  # ((key, value), ...) in table order

    def __getattr__(self, name):
        for key, value in object.__getattribute__(self, "values"):
            if key == name:
                return value
        raise AttributeError(f"element.{name} is not a key of element.type "
                             f"{object.__getattribute__(self, 'type')!r}")

    def to_dict(self) -> dict:
        return {"type": self.type, **dict(self.values)}


@dataclass(frozen=True)
class ModelScene:
    type: str
    bond_gap: float
    friction: float


@dataclass(frozen=True)
class PackingScene:
    particles: int
    size_ratio: float
    small_fraction: float
    distribution: str
    fraction: float
    seed: int
    file: str | None
    diameter_nodes: float
    lattice: str
    image: str | None
    pixel_size: float
    label_pore: int
    label_matrix: int
    label_particle: int


@dataclass(frozen=True)
class MatrixScene:
    fraction: float


@dataclass(frozen=True)
class PhasesScene:
    """Per phase, the element keys it sets (a tuple of (key, value) pairs; empty: none)."""

    particle: tuple
    matrix: tuple
    particle_matrix: tuple
    particle_particle: tuple

    def given(self) -> dict:
        """phase -> {key: value} of the keys set."""
        return {name: dict(getattr(self, name)) for name in PHASES}


@dataclass(frozen=True)
class LoadingScene:
    mode: str
    axis: str
    grips: str
    max_strain: float
    steps: int
    contact: float
    strip: float
    strip_stiffness: float
    confinement: float
    span: float
    path: tuple[float, ...]  # () for monotonic loading


@dataclass(frozen=True)
class FailureScene:
    rule: str
    max_cycles: int
    stop_stress_ratio: float


@dataclass(frozen=True)
class SolverScene:
    method: str
    tol: float
    accuracy: float
    max_iter: int
    residual_stiffness: float
    ordering: str
    preconditioner: str
    time_step: float
    damping: float
    processes: int


@dataclass(frozen=True)
class Scene:
    lattice: LatticeScene
    element: ElementScene
    model: ModelScene
    packing: PackingScene
    matrix: MatrixScene
    phases: PhasesScene
    loading: LoadingScene
    failure: FailureScene
    solver: SolverScene

    def to_dict(self) -> dict:
        """Plain nested dict (lists, not tuples) that ``scene_from_dict`` reads back; the
        element section holds the keys of its own family only."""
        d = {name: asdict(getattr(self, name)) for name in SPEC if name != "element"}
        notch = d["lattice"]["notch"]
        d["lattice"]["notch"] = [list(s) for s in notch] if notch else None
        d["loading"]["path"] = list(d["loading"]["path"]) or None
        d["element"] = self.element.to_dict()
        d["phases"] = {k: dict(v) or None for k, v in self.phases.given().items()}
        return {name: d[name] for name in SPEC}


_SECTIONS = {"lattice": LatticeScene, "model": ModelScene, "packing": PackingScene,
             "matrix": MatrixScene, "phases": PhasesScene, "loading": LoadingScene,
             "failure": FailureScene, "solver": SolverScene}


def _describe(key: Key) -> str:
    if key.kind == "file":
        return "null or a file path"
    if key.kind == "path":
        return "null or a list of strains in [0, max_strain], each differing from the one before"
    if key.kind == "notch":
        return "null, [x0, y0, x1, y1] or a list of such, each in [0, 1]"
    if key.kind == "phase":
        return "null or a mapping of " + ", ".join(phase_keys())
    return describe(key)


def _check(name: str, key: Key, value: Any, family: str | None = None) -> Any:
    if key.kind == "file":
        if value is not None and not (isinstance(value, str) and value):
            raise SceneError(f"scene key '{name}': got {value!r}; allowed: {_describe(key)}")
        return value
    if key.kind == "path":
        return _check_path(name, value, _describe(key))
    if key.kind == "notch":
        return _check_notch(name, value, _describe(key))
    if key.kind == "phase":
        if value is None:
            return ()
        if not isinstance(value, dict):
            raise SceneError(f"scene key '{name}': got {value!r}; allowed: {_describe(key)}")
        unknown = sorted(set(value) - set(phase_keys()))
        if unknown:
            raise SceneError(f"unknown scene key '{name}.{unknown[0]}'; allowed: "
                             f"{', '.join(phase_keys())}")
        table = element_table(family)
        for k in sorted(value):
            fam = element_table()[k].families
            if k not in table:
                raise SceneError(f"scene key '{name}.{k}' belongs to element.type "
                                 f"{' or '.join(fam)}, not {family!r}; allowed: "
                                 f"{', '.join(phase_keys(family))}")
        return tuple((k, check(f"{name}.{k}", table[k], value[k])) for k in sorted(value))
    return check(name, key, value)


def _check_path(name: str, value: Any, allowed: str) -> tuple[float, ...]:
    """The targets' form (their range against max_strain is checked with the section)."""
    if value is None:
        return ()
    ok = (isinstance(value, (list, tuple)) and value
          and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value))
    if not ok:
        raise SceneError(f"scene key '{name}': got {value!r}; allowed: {allowed}")
    return tuple(float(v) for v in value)


def _check_notch(name: str, value: Any, allowed: str):
    if value is None:
        return ()
    if not isinstance(value, (list, tuple)) or not value:
        raise SceneError(f"scene key '{name}': got {value!r}; allowed: {allowed}")
    segments = [value] if not isinstance(value[0], (list, tuple)) else value
    out = []
    for seg in segments:
        ok = (isinstance(seg, (list, tuple)) and len(seg) == 4
              and all(isinstance(c, (int, float)) and not isinstance(c, bool) and 0 <= c <= 1
                      for c in seg))
        if not ok:
            raise SceneError(f"scene key '{name}': segment {seg!r} is invalid; allowed: {allowed}")
        out.append(tuple(float(c) for c in seg))
    return tuple(out)


def _section(data: dict, section: str, keys) -> dict:
    given = data.get(section) or {}
    if not isinstance(given, dict):
        raise SceneError(f"scene key '{section}' must be a mapping of {', '.join(keys)}")
    unknown = sorted(set(given) - set(keys))
    if unknown:
        raise SceneError(f"unknown scene key '{section}.{unknown[0]}'; allowed: "
                         f"{', '.join(keys)}")
    return given


def _element(data: dict) -> ElementScene:
    given = _section(data, "element", element_table())
    family = check("element.type", element_table()["type"], given.get("type", "spring"))
    table = element_table(family)
    for name in sorted(given):
        if name not in table:
            raise SceneError(f"scene key 'element.{name}' belongs to element.type "
                             f"{' or '.join(element_table()[name].families)}, not {family!r}; "
                             f"the keys of {family!r}: {', '.join(element_keys(family))}")
    values = tuple((name, check(f"element.{name}", key, given.get(name, key.default)))
                   for name, key in table.items() if name != "type")
    return ElementScene(family, values)


def scene_from_dict(data: dict | None) -> Scene:
    """Validate a nested mapping (any key may be missing) into a :class:`Scene`."""
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise SceneError(f"a scene must be a mapping of sections {list(SPEC)}; got "
                         f"{type(data).__name__}")
    unknown = sorted(set(data) - set(SPEC))
    if unknown:
        raise SceneError(f"unknown scene section '{unknown[0]}'; allowed: {', '.join(SPEC)}")
    element = _element(data)
    sections = {"element": element}
    for section, keys in SECTIONS.items():
        given = _section(data, section, keys)
        values = {name: _check(f"{section}.{name}", key, given.get(name, key.default),
                               element.type) for name, key in keys.items()}
        sections[section] = _SECTIONS[section](**values)
    _check_laws("element", dict(threshold_spread=element.threshold_spread,
                                weibull_modulus=element.weibull_modulus))
    model = MODEL_TYPES[sections["model"].type]
    if model.theory is not None:
        element = sections["element"] = ElementScene(element.type, tuple(
            (name, model.theory if name == "theory" else value)
            for name, value in element.values))
    if element.type == "beam" and element.theory == "pair" and \
            element.criterion == "beam-particle":
        raise SceneError("scene key 'element.criterion': beam-particle with element.theory "
                         "pair; allowed: axial, absolute, combined (eq. 30 reads end "
                         "rotations from moments, and a pair bond carries none)")
    for dotted, want, allowed in model.fixed:
        section, _, name = dotted.partition(".")
        got = getattr(sections[section], name)
        if got != want:
            raise SceneError(f"scene key '{dotted}': {got!r} with model.type "
                             f"{sections['model'].type}; allowed: {allowed}")
    _check_path_range(sections["loading"])
    if sections["packing"].file is not None:
        sections["packing"], sections["lattice"] = _file_packing(
            sections["packing"], sections["lattice"], data.get("packing") or {})
    if sections["packing"].image is not None:
        sections["lattice"] = _image_lattice(sections, element.type)
    if model.mesh == "bonds" and (element.type != "beam" or sections["packing"].particles == 0):
        raise SceneError(f"scene key 'model.type': {sections['model'].type} needs element.type "
                         "beam and packing.particles > 0 or a packing.file (the bonds join the "
                         f"packing's particles); got element.type {element.type!r}, "
                         f"packing.particles {sections['packing'].particles}")
    if sections["lattice"].shape == "auto":
        shape = "disk" if sections["loading"].mode == "brazilian" else "rectangle"
        sections["lattice"] = replace(sections["lattice"], shape=shape)
    _check_shape(sections["lattice"], sections["loading"], sections["model"].type, element.type)
    _check_periodic(sections, element.type)
    _check_random(sections)
    _check_confinement(sections["loading"], sections["solver"].method, sections["model"].type,
                       element.type)
    sections["loading"] = _shear_grips(sections["loading"], data.get("loading") or {},
                                       element.type, sections["model"].type)
    for phase, keys in sections["phases"].given().items():
        _check_laws(f"phases.{phase}", {**dict(threshold_spread=element.threshold_spread,
                                               weibull_modulus=element.weibull_modulus), **keys})
    return Scene(**sections)


def _check_shape(lattice: LatticeScene, loading: LoadingScene, model: str,
                 family: str) -> None:
    """A Brazilian test needs its disk, and a disk has no grips but the platens."""
    if loading.mode == "brazilian" and family == "fuse":
        raise SceneError("scene key 'loading.mode': brazilian with element.type fuse; allowed: "
                         "tension (platens press; a fuse network carries a current)")
    if loading.mode == "brazilian" and lattice.shape != "disk":
        raise SceneError(f"scene key 'lattice.shape': {lattice.shape} with loading.mode "
                         "brazilian; allowed: disk (the test splits a disk between platens)")
    if lattice.shape == "disk" and loading.mode != "brazilian":
        raise SceneError(f"scene key 'loading.mode': {loading.mode} with lattice.shape disk; "
                         "allowed: brazilian (a disk is loaded between two platens)")
    if loading.mode == "bending" and family == "fuse":
        raise SceneError("scene key 'loading.mode': bending with element.type fuse; allowed: "
                         "tension (a fuse network carries a current, it does not bend)")
    if loading.mode == "bending" and model != "lattice":
        raise SceneError(f"scene key 'loading.mode': bending with model.type {model}; allowed: "
                         "tension, compression, shear (the bonded models have no beam to bend)")
    if lattice.shape == "disk" and model != "lattice":
        raise SceneError(f"scene key 'lattice.shape': disk with model.type {model}; allowed: "
                         "rectangle (the bonded models have no lattice to cut)")


def _check_random(sections: dict) -> None:
    """A random lattice is its own disorder, on its own (no packing, no period)."""
    lattice = sections["lattice"]
    if lattice.kind != "random":
        return
    for key, value, allowed in (("lattice.alpha", lattice.alpha, 0.0),
                                ("packing.particles", sections["packing"].particles, 0)):
        if value != allowed:
            raise SceneError(f"scene key '{key}': {value} with lattice.kind random; allowed: "
                             f"{allowed} (the random points are the disorder; particles on a "
                             "random lattice are not built)")
    if lattice.periodic != "none" or sections["model"].type != "lattice":
        raise SceneError(f"scene key 'lattice.kind': random with lattice.periodic "
                         f"{lattice.periodic}, model.type {sections['model'].type}; allowed: "
                         "triangular (periodic cells and the bonded models are built on it)")


def _check_periodic(sections: dict, family: str) -> None:
    """A periodic cell is measured elastically on the lattice: what it cannot be is refused."""
    lattice, loading = sections["lattice"], sections["loading"]
    if lattice.periodic == "none":
        return
    name = f"scene key 'lattice.periodic': {lattice.periodic}"
    if family == "fuse":
        raise SceneError(f"{name} with element.type fuse; allowed: none (periodic cells of "
                         "springs and beams)")
    if sections["model"].type != "lattice" or sections["packing"].particles:
        raise SceneError(f"{name} with model.type {sections['model'].type} and "
                         f"packing.particles {sections['packing'].particles}; allowed: none "
                         "(a packing is not periodic: a periodic cell is a lattice without "
                         "particles)")
    if lattice.shape != "rectangle":
        raise SceneError(f"{name} with lattice.shape {lattice.shape}; allowed: none (a cell "
                         "is the whole rectangle)")
    if loading.mode not in ("tension", "compression") or loading.confinement or loading.path:
        raise SceneError(f"{name} with loading.mode {loading.mode}, confinement "
                         f"{loading.confinement:g}, path {loading.path}; allowed: none (a "
                         "cell is measured in tension or compression without confinement or "
                         "path, lem.drive.cell)")
    if lattice.periodic == "x" and loading.axis != "y":
        raise SceneError(f"{name} with loading.axis {loading.axis}; allowed: y (the grips "
                         "hold the rows' ends of a cell wrapped along x)")
    if lattice.periodic == "xy" and lattice.ny % 2:
        raise SceneError(f"scene key 'lattice.ny': {lattice.ny} with lattice.periodic xy; "
                         "allowed: an even number (rows alternate their offset, so a cell "
                         "wraps after an even number of them)")
    if lattice.nx < 3 or (lattice.periodic == "xy" and lattice.ny < 4):
        raise SceneError(f"scene key 'lattice.nx': {lattice.nx}, ny {lattice.ny} with "
                         f"lattice.periodic {lattice.periodic}; allowed: nx >= 3 (and ny >= 4 "
                         "for xy): a wrapped element must not double another")


def _check_confinement(loading: LoadingScene, solver_method: str, model: str,
                       family: str) -> None:
    """Dead loads and a strain: the response is no longer proportional to one load."""
    if not loading.confinement:
        return
    if loading.mode not in ("tension", "compression"):
        raise SceneError(f"scene key 'loading.confinement': {loading.confinement:g} with "
                         f"loading.mode {loading.mode}; allowed: 0, or a tension or "
                         "compression test")
    if solver_method == "event":
        raise SceneError("scene key 'solver.method': event with loading.confinement > 0; "
                         "allowed: linear, cg, newton, dynamic (the event method needs a "
                         "response proportional to one load)")
    if family == "fuse" or model != "lattice":
        raise SceneError(f"scene key 'loading.confinement': {loading.confinement:g} with "
                         f"element.type {family}, model.type {model}; allowed: 0 (a pressure "
                         "acts on springs and beams of a lattice)")


def _shear_grips(loading: LoadingScene, given: dict, family: str, model: str) -> LoadingScene:
    """Simple shear holds both grips along the load: clamped, whatever the default says."""
    if loading.mode != "shear":
        return loading
    if family == "fuse":
        raise SceneError("scene key 'loading.mode': shear with element.type fuse; allowed: "
                         "tension (a fuse network has one potential per node, no shear)")
    if given.get("grips") == "frictionless":
        raise SceneError("scene key 'loading.grips': frictionless with loading.mode shear; "
                         "allowed: clamped (simple shear holds both grips along the load)")
    return replace(loading, grips="clamped")


def _file_packing(packing: PackingScene, lattice: LatticeScene,
                  given: dict) -> tuple[PackingScene, LatticeScene]:
    """A packing of one's own: read and validated here (its errors name the file and row), its
    scaled box checked against the lattice (or the lattice fitted to it), packing.particles
    set from it."""
    from .geometry.packing_files import PackingFileError, file_packing

    try:
        _, radii, box, _ = file_packing(packing.file, packing.diameter_nodes, lattice.spacing)
    except PackingFileError as exc:
        raise SceneError(f"scene key 'packing.file': {exc}") from None
    if given.get("particles") not in (None, radii.size):
        raise SceneError(f"scene key 'packing.particles': {given['particles']} with "
                         f"packing.file ({radii.size} disks); allowed: unset (the file's count)")
    # the box, a spacing beyond the node box on each side, within the lattice's (eq. 1)
    lattice = _fitted(lattice, packing.lattice, box[0] - 2 * lattice.spacing,
                      box[1] - 2 * lattice.spacing,
                      f"the packing's box is {box[0]:.4g} x {box[1]:.4g} spacings at "
                      f"packing.diameter_nodes {packing.diameter_nodes:g}")
    return replace(packing, particles=int(radii.size)), lattice


def _fitted(lattice: LatticeScene, mode: str, width: float, height: float,
            what: str) -> LatticeScene:
    """The lattice whose node span holds ``width`` x ``height`` (lengths): fitted to it
    (``packing.lattice: fit``) or checked to hold it (``given``), refused by name if not."""
    a = lattice.spacing
    need_x = max(2, math.ceil(width / a - 1e-9) + 1)
    need_y = max(2, math.ceil(height / (math.sqrt(3) / 2 * a) - 1e-9) + 1)
    if mode == "fit":
        lattice = replace(lattice, nx=need_x, ny=need_y)
    if lattice.nx < need_x or lattice.ny < need_y:
        raise SceneError(f"scene keys 'lattice.nx', 'lattice.ny': {lattice.nx} x {lattice.ny}; "
                         f"{what}; allowed: nx >= {need_x} and ny >= {need_y} (or "
                         "packing.lattice: fit)")
    return lattice


def _image_lattice(sections: dict, family: str) -> LatticeScene:
    """Phases from an image: read and validated here (its errors name the file and pixel),
    on the triangular lattice without packing, the lattice fitted to it or checked to hold
    it."""
    from .geometry.images import ImageError, image_cached

    packing, lattice = sections["packing"], sections["lattice"]
    if packing.file is not None or packing.particles or lattice.kind != "triangular" \
            or lattice.periodic != "none" or sections["model"].type != "lattice" \
            or family == "fuse":
        raise SceneError("scene key 'packing.image' with packing.file, packing.particles, "
                         "lattice.kind, lattice.periodic, model.type or element.type fuse; "
                         "allowed: an image alone on the triangular lattice of springs or "
                         "beams (packing.file null, particles 0, kind triangular, periodic "
                         "none, model.type lattice)")
    try:
        image = image_cached(packing.image, packing.pixel_size, packing.label_pore,
                             packing.label_matrix, packing.label_particle)
    except ImageError as exc:
        raise SceneError(f"scene key 'packing.image': {exc}") from None
    width, height = image.size
    return _fitted(lattice, packing.lattice, width, height,
                   f"the image is {width:.4g} x {height:.4g} lengths at packing.pixel_size "
                   f"{packing.pixel_size:g}")


def _check_path_range(loading: LoadingScene) -> None:
    previous = 0.0
    for k, target in enumerate(loading.path):
        if not 0 <= target <= loading.max_strain:
            raise SceneError(f"scene key 'loading.path': target {k} is {target:g}; allowed: "
                             f"strains in [0, loading.max_strain = {loading.max_strain:g}]")
        if target == previous:
            raise SceneError(f"scene key 'loading.path': target {k} is {target:g}, where the "
                             "path already is; allowed: each target differing from the one "
                             "before (the first from 0)")
        previous = target


def _check_laws(where: str, keys: dict) -> None:
    if keys["threshold_spread"] > 0 and math.isfinite(keys["weibull_modulus"]):
        raise SceneError(f"scene keys '{where}.threshold_spread' and '{where}.weibull_modulus' "
                         "are two threshold laws: set one (uniform spread > 0, or a finite "
                         "Weibull modulus), not both")


def phase_keys(family: str | None = None) -> list[str]:
    """The element keys a phase may set (all families, or one family's)."""
    return [n for n, k in element_table(family).items() if k.per_phase]


def element_keys(family: str) -> list[str]:
    """The element keys that apply to one family."""
    return [n for n in element_table(family) if n != "type"]


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Apply ``section.key[.sub...]=value`` strings (value parsed as YAML) to a nested mapping:
    ``phases.particle.stiffness=5`` reaches as deep as the scene goes."""
    out = _copy_nested(data or {})
    for item in overrides:
        path, sep, text = item.partition("=")
        parts = path.strip().split(".")
        if not sep or len(parts) < 2 or not all(parts):
            raise SceneError(f"override {item!r} must read section.key=value, e.g. lattice.nx=80")
        section, name = parts[0], parts[1]
        if section not in SPEC:
            raise SceneError(f"unknown scene section '{section}'; allowed: {', '.join(SPEC)}")
        if name not in SPEC[section]:
            raise SceneError(f"unknown scene key '{section}.{name}'; allowed: "
                             f"{', '.join(SPEC[section])}")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise SceneError(f"override {item!r}: value is not valid YAML ({exc})") from None
        node = out
        for depth, part in enumerate(parts[:-1]):
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise SceneError(f"scene key '{'.'.join(parts[:depth + 1])}' holds "
                                 f"{child!r}, not a mapping, so {path!r} cannot be set")
            node = child
        node[parts[-1]] = value
    return out


def _copy_nested(data: dict) -> dict:
    return {k: _copy_nested(v) if isinstance(v, dict) else v for k, v in data.items()}


def read_scene_file(path: str | Path) -> dict:
    """Read a YAML scene file (``-``: standard input) into a mapping; an unreadable, empty or
    malformed file is a SceneError (all defaults: a file holding ``{}``)."""
    name = "standard input" if str(path) == "-" else f"scene file '{path}'"
    try:
        text = sys.stdin.read() if str(path) == "-" else Path(path).read_text()
    except OSError as exc:
        raise SceneError(f"cannot read {name}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise SceneError(f"{name} is not a YAML text file") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SceneError(f"{name} is not valid YAML: {exc}") from None
    if data is None:
        raise SceneError(f"{name} is empty; a scene of all defaults is the mapping {{}}")
    if not isinstance(data, dict):
        raise SceneError(f"{name} must hold a mapping of sections {', '.join(SPEC)}")
    return data


def load_scene(path: str | Path | None, overrides: list[str] = ()) -> Scene:
    """Scene from a YAML file (or defaults if ``path`` is None) with ``--set`` overrides."""
    data = read_scene_file(path) if path is not None else {}
    return scene_from_dict(apply_overrides(data, list(overrides)))


def _key_schema(key: Key) -> dict:
    if key.kind == "choice":
        prop = {"type": "string", "enum": list(key.choices)}
    elif key.kind == "phase":
        prop = {"anyOf": [{"type": "null"}, {"$ref": "#/$defs/phase"}]}
    elif key.kind == "file":
        prop = {"anyOf": [{"type": "null"}, {"type": "string", "minLength": 1}]}
    elif key.kind == "path":
        prop = {"anyOf": [{"type": "null"},
                          {"type": "array", "items": {"type": "number", "minimum": 0},
                           "minItems": 1}]}
    elif key.kind == "notch":
        prop = {"anyOf": [{"type": "null"}, {"$ref": "#/$defs/segment"},
                          {"type": "array", "items": {"$ref": "#/$defs/segment"},
                           "minItems": 1}]}
    else:
        prop = {"type": "integer" if key.kind == "int" else "number"}
        if key.low is not None:
            prop["exclusiveMinimum" if key.low_open else "minimum"] = key.low
        if key.high is not None:
            prop["exclusiveMaximum" if key.high_open else "maximum"] = key.high
    prop["description"] = key.help
    return prop


def scene_defs() -> dict:
    """The ``$defs`` of a scene's JSON schema: one per section (``scene_<section>``), the
    scene itself (``scene``), a phase's keys and a notch segment. Other schemas (the
    workflow's) refer to them with ``$ref``."""
    defs = {}
    for section, keys in SPEC.items():
        props = {name: {**_key_schema(key), "default": key.default}
                 for name, key in keys.items()}
        defs[f"scene_{section}"] = {"type": "object", "properties": props,
                                    "additionalProperties": False, "default": {}}
    element = SPEC["element"]
    defs["phase"] = {"type": "object", "additionalProperties": False,
                     "properties": {k: _key_schema(element[k]) for k in phase_keys()}}
    defs["segment"] = {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
                       "minItems": 4, "maxItems": 4}
    defs["scene"] = {"type": "object", "additionalProperties": False,
                     "properties": {s: {"$ref": f"#/$defs/scene_{s}"} for s in SPEC}}
    return defs


def json_schema() -> dict:
    """JSON schema of a scene (draft 2020-12), generated from ``SPEC``."""
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$ref": "#/$defs/scene",
            "$defs": scene_defs()}


def spec_text() -> str:
    """Every scene key with its default and allowed values, for ``lem --help``."""
    lines = []
    for section, keys in SPEC.items():
        lines.append(f"  {section}:")
        for name, key in keys.items():
            default = "null" if key.default is None else key.default
            owner = f" [{', '.join(key.families)}]" if key.families else ""
            lines.append(f"    {name}{owner} (default {default}; {_describe(key)}): {key.help}")
    return "\n".join(lines)
