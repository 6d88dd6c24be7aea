"""Scenes: what one simulation is, validated once, as frozen dataclasses.

One table (``SPEC``) holds every key with its type, default, allowed values and meaning. It drives
validation, the defaults, ``lem --help`` and the JSON schema of the workflow, so they cannot
drift apart. Any key may be omitted. A bad value raises :class:`SceneError` naming the key and
what is allowed.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import yaml


class SceneError(ValueError):
    """An invalid scene: the message names the key and the allowed values."""


@dataclass(frozen=True)
class Key:
    kind: str  # "int", "float", "choice", "notch"
    default: Any
    help: str
    low: float | None = None  # inclusive lower bound
    high: float | None = None  # inclusive upper bound
    low_open: bool = False  # lower bound excluded
    high_open: bool = False  # upper bound excluded
    choices: tuple[str, ...] = ()
    allow_inf: bool = False
    unit: str = "1"  # netCDF units of the key's value (a sweep dim); "1": a number or a name
    families: tuple[str, ...] = ()  # element types the key belongs to (empty: all)
    per_phase: bool = False  # an element key each phase may set (phases.<phase>.<key>)


SPEC: dict[str, dict[str, Key]] = {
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
    },
    "element": {
        "type": Key("choice", "spring", "element family: spring (sec. 3.1, 2 dofs per node), "
                    "beam (sec. 3.2, 3 dofs: u_x, u_y, rotation) or fuse (sec. 3, 1 dof: the "
                    "potential)", choices=("spring", "beam", "fuse")),
        "stiffness": Key("float", 1.0, "spring stiffness k (force/length), eq. 4", low=0,
                         low_open=True, unit="force / length", families=("spring",), per_phase=True),
        "stiffness_scaling": Key("choice", "uniform", "uniform: every element has stiffness k; "
                                 "inverse_length: k a / l0, an element of fixed section and "
                                 "modulus (k = EA/l) on a disordered mesh",
                                 choices=("uniform", "inverse_length"), families=("spring",)),
        "modulus": Key("float", 1.0, "beam Young modulus E_b (force/length^2), eq. 7-9", low=0,
                       low_open=True, unit="force / length^2", families=("beam",), per_phase=True),
        "ratio": Key("float", 0.3, "beam section ratio C_r = b / l (square section b = C_r l, "
                     "A = b^2, I = b^4 / 12), eq. 20", low=0, high=1, low_open=True,
                     families=("beam",)),
        "theory": Key("choice", "timoshenko", "beam theory: euler-bernoulli, or timoshenko "
                      "(shear deformation, Cowper's k_c = (10 + 10 nu) / (12 + 11 nu)), eq. 18",
                      choices=("euler-bernoulli", "timoshenko"), families=("beam",)),
        "poisson": Key("float", 0.2, "beam material Poisson ratio nu_b (G = E_b / (2 (1 + "
                       "nu_b)), Timoshenko only)", low=0, high=0.5, families=("beam",)),
        "criterion": Key("choice", "axial", "beam failure: axial (N > F_c, as springs), "
                         "combined (N / A + alpha_b max(|M_i|, |M_j|) / W > F_c / A, the tensile "
                         "stress at the beam's end; Schlangen & Garboczi 1997) or beam-particle "
                         "(eq. 30: (N+ / F_c)^2 + max(|psi_i|, |psi_j|) / psi_max >= 1)",
                         choices=("axial", "combined", "beam-particle"), families=("beam",)),
        "rotation_threshold": Key("float", float("inf"), "psi_max of the beam-particle "
                                  "criterion (eq. 30): end rotation from the chord at failure",
                                  low=0, low_open=True, allow_inf=True, unit="rad",
                                  families=("beam",)),
        "bending_factor": Key("float", 1.0, "alpha_b of the combined beam criterion (1: the "
                              "outer-fibre stress of a beam in bending)", low=0,
                              families=("beam",)),
        "conductance": Key("float", 1.0, "fuse conductance g (current / potential)", low=0,
                           low_open=True, unit="current / potential", families=("fuse",), per_phase=True),
        "threshold": Key("float", 0.01, "rupture threshold: force f_c (spring, eq. 4), axial "
                         "force F_c = sigma_c A (beam) or current i_c (fuse); .inf = unbreakable",
                         low=0, low_open=True, allow_inf=True, unit="force", per_phase=True),
        "threshold_spread": Key("float", 0.0, "threshold disorder: each threshold uniform in "
                                "[f_c (1 - w), f_c (1 + w)], w this value (0: none)", low=0,
                                high=1, high_open=True, per_phase=True),
        "weibull_modulus": Key("float", float("inf"), "threshold disorder: each threshold "
                               "Weibull of shape m = this value and scale f_c (.inf: none); not "
                               "with threshold_spread", low=0, low_open=True, allow_inf=True, per_phase=True),
        "stiffness_spread": Key("float", 0.0, "stiffness disorder: each element's k, E_b or g "
                                "times a factor uniform in [1 - w, 1 + w] (0: none)", low=0,
                                high=1, high_open=True, per_phase=True),
    },
    "model": {
        "type": Key("choice", "lattice", "lattice: the LEM, a lattice meshing particles and "
                    "matrix (sec. 2-6); beam-particle: one beam between the centres of each "
                    "bonded pair of particles of the packing (sec. 7; element.type beam); dem: "
                    "that network solved by LAMMPS bpm/rotational, the cohesive DEM reference "
                    "(one elastic step; lem.reference.lammps_bpm)",
                    choices=("lattice", "beam-particle", "dem")),
        "bond_gap": Key("float", 0.05, "beam-particle: particles within this gap (a fraction "
                        "of the mean radius) of contact are bonded; also which touch a wall",
                        low=0),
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
        for name in ("particle", "matrix", "particle_matrix", "particle_particle")
    },
    "loading": {
        "mode": Key("choice", "tension", "uniaxial tension or compression, sec. 4.3",
                    choices=("tension", "compression")),
        "axis": Key("choice", "y", "loading direction", choices=("x", "y")),
        "grips": Key("choice", "frictionless", "frictionless: grip nodes slide freely across the "
                     "load, one node pinned; clamped: grip nodes fixed across the load",
                     choices=("frictionless", "clamped")),
        "max_strain": Key("float", 0.02, "imposed strain at the last step", low=0, high=0.5,
                          low_open=True),
        "steps": Key("int", 100, "number of equal strain steps", low=1),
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
                      "exact energy; auto: chosen for the scene, reason in the result",
                      choices=("auto", "cg", "linear", "event", "dynamic")),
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
        "preconditioner": Key("choice", "stiffness", "cg preconditioner: stiffness (factorised "
                              "small-displacement stiffness) or none (plain NCG)",
                              choices=("stiffness", "none")),
        "time_step": Key("float", 0.5, "dynamic: initial time step in units of the critical "
                         "step 2/omega_max (unit nodal masses)", low=0, low_open=True),
        "damping": Key("float", 0.1, "dynamic: FIRE velocity mixing alpha_start", low=0,
                       high=1, low_open=True, high_open=True),
    },
}


@dataclass(frozen=True)
class LatticeScene:
    nx: int
    ny: int
    spacing: float
    alpha: float
    beta: float
    seed: int
    notch: tuple[tuple[float, float, float, float], ...]


@dataclass(frozen=True)
class ElementScene:
    type: str
    stiffness: float
    stiffness_scaling: str
    modulus: float
    ratio: float
    theory: str
    poisson: float
    criterion: str
    bending_factor: float
    rotation_threshold: float
    conductance: float
    threshold: float
    threshold_spread: float
    weibull_modulus: float
    stiffness_spread: float


@dataclass(frozen=True)
class ModelScene:
    type: str
    bond_gap: float


@dataclass(frozen=True)
class PackingScene:
    particles: int
    size_ratio: float
    small_fraction: float
    distribution: str
    fraction: float
    seed: int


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


PHASES = ("particle", "matrix", "particle_matrix", "particle_particle")


@dataclass(frozen=True)
class LoadingScene:
    mode: str
    axis: str
    grips: str
    max_strain: float
    steps: int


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
    preconditioner: str
    time_step: float
    damping: float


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
        d = asdict(self)
        notch = d["lattice"]["notch"]
        d["lattice"]["notch"] = [list(s) for s in notch] if notch else None
        keep = set(element_keys(self.element.type)) | {"type"}
        d["element"] = {k: v for k, v in d["element"].items() if k in keep}
        d["phases"] = {k: dict(v) or None for k, v in self.phases.given().items()}
        return d


_SECTIONS = {"lattice": LatticeScene, "element": ElementScene, "model": ModelScene,
             "packing": PackingScene,
             "matrix": MatrixScene, "phases": PhasesScene, "loading": LoadingScene,
             "failure": FailureScene, "solver": SolverScene}


def _describe(key: Key) -> str:
    if key.kind == "choice":
        return "one of " + ", ".join(repr(c) for c in key.choices)
    if key.kind == "notch":
        return "null, [x0, y0, x1, y1] or a list of such, each in [0, 1]"
    if key.kind == "phase":
        return "null or a mapping of " + ", ".join(phase_keys())
    parts = ["an integer" if key.kind == "int" else "a number"]
    if key.low is not None:
        parts.append(f"{'>' if key.low_open else '>='} {key.low:g}")
    if key.high is not None:
        parts.append(f"{'<' if key.high_open else '<='} {key.high:g}")
    if key.allow_inf:
        parts.append("or .inf")
    return " ".join(parts[:2]) + "".join(" and " + p for p in parts[2:])


def _check(name: str, key: Key, value: Any) -> Any:
    allowed = _describe(key)
    if key.kind == "choice":
        if not isinstance(value, str) or value not in key.choices:
            raise SceneError(f"scene key '{name}': got {value!r}; allowed: {allowed}")
        return value
    if key.kind == "notch":
        return _check_notch(name, value, allowed)
    if key.kind == "phase":
        if value is None:
            return ()
        if not isinstance(value, dict):
            raise SceneError(f"scene key '{name}': got {value!r}; allowed: {allowed}")
        unknown = sorted(set(value) - set(phase_keys()))
        if unknown:
            raise SceneError(f"unknown scene key '{name}.{unknown[0]}'; allowed: "
                             f"{', '.join(phase_keys())}")
        return tuple((k, _check(f"{name}.{k}", SPEC["element"][k], value[k]))
                     for k in sorted(value))
    if key.kind == "float" and isinstance(value, str):
        try:  # PyYAML reads 1e-4 (no dot) as a string: accept what is plainly a number
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(f"scene key '{name}': got {value!r} ({type(value).__name__}); "
                         f"allowed: {allowed}")
    if key.kind == "int":
        if not isinstance(value, int):
            raise SceneError(f"scene key '{name}': got {value!r}, not an integer; allowed: {allowed}")
    else:
        value = float(value)
        if math.isnan(value) or (math.isinf(value) and not (key.allow_inf and value > 0)):
            raise SceneError(f"scene key '{name}': got {value!r}; allowed: {allowed}")
    if math.isinf(value):
        return value
    if key.low is not None and (value < key.low or (key.low_open and value == key.low)):
        raise SceneError(f"scene key '{name}': {value!r} is out of range; allowed: {allowed}")
    if key.high is not None and (value > key.high or (key.high_open and value == key.high)):
        raise SceneError(f"scene key '{name}': {value!r} is out of range; allowed: {allowed}")
    return value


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


def scene_from_dict(data: dict | None) -> Scene:
    """Validate a nested mapping (any key may be missing) into a :class:`Scene`."""
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise SceneError(f"a scene must be a mapping of sections {sorted(SPEC)}; got "
                         f"{type(data).__name__}")
    unknown = sorted(set(data) - set(SPEC))
    if unknown:
        raise SceneError(f"unknown scene section '{unknown[0]}'; allowed: {', '.join(SPEC)}")
    sections = {}
    for section, keys in SPEC.items():
        given = data.get(section) or {}
        if not isinstance(given, dict):
            raise SceneError(f"scene key '{section}' must be a mapping of {', '.join(keys)}")
        unknown = sorted(set(given) - set(keys))
        if unknown:
            raise SceneError(f"unknown scene key '{section}.{unknown[0]}'; allowed: "
                             f"{', '.join(keys)}")
        values = {name: _check(f"{section}.{name}", key, given.get(name, key.default))
                  for name, key in keys.items()}
        sections[section] = _SECTIONS[section](**values)
    element = sections["element"]
    given = data.get("element") or {}
    for name in sorted(given):
        fam = SPEC["element"][name].families
        if fam and element.type not in fam:
            raise SceneError(f"scene key 'element.{name}' belongs to element.type "
                             f"{' or '.join(fam)}, not {element.type!r}; the keys of "
                             f"{element.type!r}: {', '.join(element_keys(element.type))}")
    _check_laws("element", dict(threshold_spread=element.threshold_spread,
                                weibull_modulus=element.weibull_modulus))
    model = sections["model"].type
    if model != "lattice" and (element.type != "beam" or sections["packing"].particles == 0):
        raise SceneError(f"scene key 'model.type': {model} needs element.type beam and "
                         "packing.particles > 0 (the bonds join the packing's particles); got "
                         f"element.type {element.type!r}, packing.particles "
                         f"{sections['packing'].particles}")
    if model == "dem":
        loading = sections["loading"]
        bad = [(k, v, want) for k, v, want in (
            ("loading.steps", loading.steps, "1 (one elastic equilibrium)"),
            ("element.threshold", element.threshold, ".inf (LAMMPS bonds do not break here)"),
            ("loading.grips", loading.grips, "frictionless"),
            ("solver.method", sections["solver"].method, "auto (LAMMPS solves it)"))
            if v != {"loading.steps": 1, "element.threshold": math.inf,
                     "loading.grips": "frictionless", "solver.method": "auto"}[k]]
        if bad:
            k, v, want = bad[0]
            raise SceneError(f"scene key '{k}': {v!r} with model.type dem; allowed: {want}")
    phases = sections["phases"].given()
    for phase, keys in phases.items():
        for name in keys:
            fam = SPEC["element"][name].families
            if fam and element.type not in fam:
                raise SceneError(f"scene key 'phases.{phase}.{name}' belongs to element.type "
                                 f"{' or '.join(fam)}, not {element.type!r}; allowed: "
                                 f"{', '.join(phase_keys(element.type))}")
        _check_laws(f"phases.{phase}", {**dict(threshold_spread=element.threshold_spread,
                                               weibull_modulus=element.weibull_modulus), **keys})
    return Scene(**sections)


def _check_laws(where: str, keys: dict) -> None:
    if keys["threshold_spread"] > 0 and math.isfinite(keys["weibull_modulus"]):
        raise SceneError(f"scene keys '{where}.threshold_spread' and '{where}.weibull_modulus' "
                         "are two threshold laws: set one (uniform spread > 0, or a finite "
                         "Weibull modulus), not both")


def phase_keys(family: str | None = None) -> list[str]:
    """The element keys a phase may set (all families, or one family's)."""
    return [n for n, k in SPEC["element"].items() if k.per_phase and
            (family is None or not k.families or family in k.families)]


def element_keys(family: str) -> list[str]:
    """The element keys that apply to one family."""
    return [n for n, k in SPEC["element"].items() if n != "type" and
            (not k.families or family in k.families)]


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Apply ``section.key=value`` strings (value parsed as YAML) to a nested mapping."""
    out = {s: dict(v) if isinstance(v, dict) else v for s, v in (data or {}).items()}
    for item in overrides:
        path, sep, text = item.partition("=")
        section, dot, name = path.strip().partition(".")
        if not sep or not dot or not name:
            raise SceneError(f"override {item!r} must read section.key=value, e.g. lattice.nx=80")
        if section not in SPEC:
            raise SceneError(f"unknown scene section '{section}'; allowed: {', '.join(SPEC)}")
        if name not in SPEC[section]:
            raise SceneError(f"unknown scene key '{section}.{name}'; allowed: "
                             f"{', '.join(SPEC[section])}")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise SceneError(f"override {item!r}: value is not valid YAML ({exc})") from None
        sec = out.setdefault(section, {})
        if not isinstance(sec, dict):
            raise SceneError(f"scene key '{section}' must be a mapping")
        sec[name] = value
    return out


def read_scene_file(path: str | Path) -> dict:
    """Read a YAML scene file into a mapping; an unreadable or malformed file is a SceneError."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SceneError(f"cannot read scene file '{path}': {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SceneError(f"scene file '{path}' is not valid YAML: {exc}") from None
    if data is not None and not isinstance(data, dict):
        raise SceneError(f"scene file '{path}' must hold a mapping of sections {', '.join(SPEC)}")
    return data or {}


def load_scene(path: str | Path | None, overrides: list[str] = ()) -> Scene:
    """Scene from a YAML file (or defaults if ``path`` is None) with ``--set`` overrides."""
    data = read_scene_file(path) if path is not None else {}
    return scene_from_dict(apply_overrides(data, list(overrides)))


def json_schema() -> dict:
    """JSON schema of a scene (draft 2020-12), generated from ``SPEC``."""
    sections = {}
    for section, keys in SPEC.items():
        props = {}
        for name, key in keys.items():
            if key.kind == "choice":
                prop = {"type": "string", "enum": list(key.choices)}
            elif key.kind == "phase":
                element = sections["element"]["properties"]
                prop = {"anyOf": [{"type": "null"}, {
                    "type": "object", "additionalProperties": False,
                    "properties": {k: {kk: vv for kk, vv in element[k].items()
                                       if kk != "default"} for k in phase_keys()}}]}
            elif key.kind == "notch":
                seg = {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
                       "minItems": 4, "maxItems": 4}
                prop = {"anyOf": [{"type": "null"}, seg, {"type": "array", "items": seg,
                                                          "minItems": 1}]}
            else:
                prop = {"type": "integer" if key.kind == "int" else "number"}
                if key.low is not None:
                    prop["exclusiveMinimum" if key.low_open else "minimum"] = key.low
                if key.high is not None:
                    prop["exclusiveMaximum" if key.high_open else "maximum"] = key.high
            prop["description"] = key.help
            prop["default"] = key.default
            props[name] = prop
        sections[section] = {"type": "object", "properties": props, "additionalProperties": False,
                             "default": {}}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "type": "object",
            "properties": sections, "additionalProperties": False}


def spec_text() -> str:
    """Every scene key with its default and allowed values, for ``lem --help``."""
    lines = []
    for section, keys in SPEC.items():
        lines.append(f"  {section}:")
        for name, key in keys.items():
            default = "null" if key.default is None else key.default
            lines.append(f"    {name} (default {default}; {_describe(key)}): {key.help}")
    return "\n".join(lines)
