"""Parameter sweeps (the workflow's logic, usable without Snakemake).

A workflow config has ``defaults`` (a scene) and ``sweeps``: name -> lists ``nx``, ``alpha``,
``beta``, ``seeds``, optionally ``vary`` (any other scene key, dotted, -> its list of values), a
``figure`` kind, and any scene keys to override for that sweep in the scene's nested form. A
point is one (nx, alpha, beta, varied values..., seed); its scene is the defaults, updated by
the sweep's overrides, then ``lattice.nx = lattice.ny = nx`` (square samples, as in the
paper), ``alpha``, ``beta``, the varied keys and ``lattice.seed = seed`` (and
``packing.seed = seed`` unless the defaults or the sweep set it: each seed a new packing). Each varied key is a
dim of the sweep's dataset, named like the key (``element.threshold_spread`` ->
``threshold_spread``; ``matrix.fraction`` -> ``matrix_fraction``, as fraction is in two sections). The seed of a point is its own seed value: it depends on nothing else
(not job order, not ``--cores``), and one seed gives common random numbers across the dims.
"""

from __future__ import annotations

import copy
import itertools
import json
from pathlib import Path

import numpy as np

from ..drive.sample import NETWORK_SECTIONS
from ..elements import FAMILIES
from ..keys import closest
from ..scene import SPEC, Scene, element_keys, element_table, scene_defs, scene_from_dict
from .figures import FIGURES, figures_text
from .granular import GRANULAR_SCALARS, force_densities

# scene keys a sweep sets through its own lists (or cannot vary: a notch is not a scalar)
NOT_VARIED = ("lattice.nx", "lattice.ny", "lattice.alpha", "lattice.beta", "lattice.seed",
              "lattice.notch", "phases.particle", "phases.matrix", "phases.particle_matrix",
              "phases.particle_particle", "loading.path")
# Sweep names whose files would collide with other outputs: results/runs/speed_accuracy/...,
# results/figures/stability_map.png, results/runs/stability/{mode}.nc
RESERVED_NAMES = ("speed_accuracy", "stability_map", "stability")
# a sweep's lists that may be left out (a regular lattice, nothing removed)
LIST_DEFAULTS = {"alpha": [0.0], "beta": [0.0]}

# moduli some runs of a sweep have (a cell's, a confined run's bulk modulus), collected where
# any run of the sweep has them
EXTRA_SCALARS = ("shear_modulus", "bulk_modulus")


def sweep_list(sweep: dict, name: str) -> list:
    """One of a sweep's lists (nx, alpha, beta, seeds), with its default where it has one."""
    return sweep.get(name, LIST_DEFAULTS.get(name))


def _ref(section: str, name: str | None = None) -> dict:
    return {"$ref": f"#/$defs/scene_{section}" + (f"/properties/{name}" if name else "")}


def config_schema() -> dict:
    """JSON schema of the workflow config, built on the scene's ``$defs``."""
    defs = scene_defs()
    sweep_props = {
        "nx": {"type": "array", "items": {"type": "integer", "minimum": 2}, "minItems": 1,
               "uniqueItems": True, "description": "sample sizes N_x (N_y = aspect N_x)"},
        "aspect": {"type": "number", "exclusiveMinimum": 0, "default": 1.0,
                   "description": "N_y / N_x of every point (rounded; 1: square samples; a "
                                  "beam in bending: geometrically similar samples)"},
        "alpha": {"type": "array", "items": _ref("lattice", "alpha"), "minItems": 1,
                  "uniqueItems": True, "default": LIST_DEFAULTS["alpha"],
                  "description": "geometric disorder values"},
        "beta": {"type": "array", "items": _ref("lattice", "beta"), "minItems": 1,
                 "uniqueItems": True, "default": LIST_DEFAULTS["beta"],
                 "description": "removed fractions"},
        "seeds": {"type": "array", "items": {"type": "integer", "minimum": 0}, "minItems": 1,
                  "uniqueItems": True, "description": "random seeds (lattice.seed) per point"},
        "figure": {"type": "string", "enum": list(FIGURES), "default": "curves",
                   "description": figures_text()},
        "vary": {"$ref": "#/$defs/vary"},
        "calibrate": calibrate_schema(),
    }
    for section in SPEC:
        sweep_props[section] = {**_ref(section),
                                "description": f"overrides of the scene's {section} keys"}
    defs["vary"] = vary_schema()
    defs["sweep"] = {"type": "object", "properties": sweep_props, "required": ["nx", "seeds"],
                     "additionalProperties": False}
    defs["speed_case"] = speed_case_schema()
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "description": "lem workflow config: a default scene and named sweeps",
        "type": "object",
        "properties": {
            "defaults": {"$ref": "#/$defs/scene",
                         "description": "the scene every sweep starts from", "default": {}},
            "sweeps": {"type": "object", "description": "name -> sweep",
                       "additionalProperties": {"$ref": "#/$defs/sweep"},
                       "propertyNames": {"pattern": "^[A-Za-z0-9_-]+$",
                                         "not": {"enum": list(RESERVED_NAMES)}}},
            "speed_accuracy": speed_schema(),
            "stability_map": {"type": "boolean", "default": True,
                              "description": "run the stability map (lem.studies.stability): each "
                                             "failure mode, method x parameter -> outcome"},
            "run_sweeps": {"type": ["array", "null"], "items": {"type": "string"},
                           "uniqueItems": True, "default": None,
                           "description": "the names of the sweeps to run (null: all of "
                                          "sweeps); with --configfile, your own sweeps alone"},
        },
        "required": ["sweeps"],
        "additionalProperties": False,
        "$defs": defs,
    }


def vary_schema() -> dict:
    """Schema of a sweep's ``vary``: every scene key but NOT_VARIED, each a list of values of
    that key's own type and range."""
    props = {}
    for section, keys in SPEC.items():
        for name in keys:
            dotted = f"{section}.{name}"
            if dotted in NOT_VARIED:
                continue
            props[dotted] = {"type": "array", "items": _ref(section, name), "minItems": 1,
                             "uniqueItems": True,
                             "description": f"values of {dotted}: the dataset's dim "
                                            f"'{dim_name(dotted)}'"}
    return {"type": "object", "properties": props, "additionalProperties": False,
            "default": {}, "description": "other scene keys to sweep (dotted) -> values; each "
                                          "becomes a dim of the dataset, named like the key"}


def calibrate_schema() -> dict:
    """A ``calibrate`` sweep's predictions (lem.studies.calibrate)."""
    return {"type": "object", "additionalProperties": False, "default": {},
            "description": "figure calibrate: the sizes predicted with the fitted values",
            "properties": {
                "predict_scales": {"type": "array", "items": {"type": "number",
                                                              "exclusiveMinimum": 0},
                                   "uniqueItems": True, "default": [],
                                   "description": "width and height over the fitted test's "
                                                  "(thickness, spacing, platen kept)"},
                "step": {"type": "number", "exclusiveMinimum": 0, "maximum": 1,
                         "default": 0.1, "description": "the prediction probes' move of "
                                                        "each fitted value, in log"}}}


def speed_case_schema() -> dict:
    """One case of the speed chart: a method (not auto) and its knobs."""
    methods = [m for m in SPEC["solver"]["method"].choices if m != "auto"]
    return {"type": "object", "required": ["method"], "additionalProperties": False,
            "properties": {"method": {"type": "string", "enum": methods,
                                      "description": SPEC["solver"]["method"].help},
                           "steps": _ref("loading", "steps"), "tol": _ref("solver", "tol"),
                           "time_step": _ref("solver", "time_step"),
                           "damping": _ref("solver", "damping"),
                           "type": _ref("element", "type")}}


def speed_schema() -> dict:
    """Schema of the ``speed_accuracy`` section (lem.studies.speed): sizes, seeds, a base scene,
    the reference and the cases, each a method with its knobs."""
    return {
        "type": ["object", "null"], "additionalProperties": False,
        "description": "null: no chart; else the speed against accuracy chart: each case on "
                       "each (nx, seed), timed and compared with the reference run "
                       "(lem.studies.speed)",
        "required": ["nx", "seeds", "reference", "cases"],
        "properties": {
            "nx": {"type": "array", "items": {"type": "integer", "minimum": 4}, "minItems": 1,
                   "uniqueItems": True, "description": "sample sizes N_x (= N_y)"},
            "seeds": {"type": "array", "items": {"type": "integer", "minimum": 0},
                      "minItems": 1, "uniqueItems": True, "description": "lattice seeds"},
            "scene": {"$ref": "#/$defs/scene", "description": "overrides of the defaults"},
            "reference": {"$ref": "#/$defs/speed_case",
                          "description": "the converged reference run"},
            "cases": {"type": "array", "items": {"$ref": "#/$defs/speed_case"}, "minItems": 1,
                      "description": "method and knobs of each case"},
        },
    }


def coerce_numbers(obj, schema: dict | None = None):
    """Strings become numbers where, and only where, the config schema wants a number.
    Snakemake's ``--config`` hands nested values over as strings
    (``defaults={'element': {'threshold': 0.02}}``); a string key stays a string, so a wrong
    value still meets the schema's error naming the key."""
    root = config_schema() if schema is None else schema
    return _coerce(obj, root, root)


def _resolve(schema: dict, root: dict) -> dict:
    while "$ref" in schema:
        target = root
        for part in schema["$ref"].removeprefix("#/").split("/"):
            target = target[part]
        schema = target
    return schema


def _coerce(obj, schema: dict, root: dict):
    schema = _resolve(schema, root)
    if "anyOf" in schema:  # the first alternative the coerced value satisfies (notch)
        import jsonschema

        alternatives = [_resolve(alt, root) for alt in schema["anyOf"]]
        tries = [_coerce(obj, alt, root) for alt in alternatives]
        return next((t for t, alt in zip(tries, alternatives)
                     if jsonschema.Draft202012Validator({**alt, "$defs": root.get("$defs", {})})
                     .is_valid(t)), obj)
    if isinstance(obj, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        extra = extra if isinstance(extra, dict) else {}
        return {k: _coerce(v, props.get(k, extra), root) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_coerce(v, schema.get("items", {}), root) for v in obj]
    if isinstance(obj, str):
        types = schema.get("type", ())
        types = (types,) if isinstance(types, str) else types
        for name, kind in (("integer", int), ("number", float)):
            if name in types:
                try:
                    return kind(obj)
                except ValueError:
                    pass
    return obj


def validate_config(config: dict) -> None:
    """The config against its schema, with one short error naming the first bad key by its
    path (``sweeps.disorder.alpah``) and what is allowed there, instead of the schema dump."""
    import jsonschema

    schema = config_schema()
    validator = jsonschema.Draft202012Validator(schema)
    error = jsonschema.exceptions.best_match(validator.iter_errors(config))
    if error is None:
        return
    where = ".".join(str(p) for p in error.absolute_path) or "(top level)"
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        key = f"{where}.{extra[0]}" if error.absolute_path else extra[0]
        guess = closest(extra[0], allowed)
        listed = (f"allowed there: {', '.join(allowed)}" if len(allowed) <= 20 or not guess
                  else f"{len(allowed)} keys are allowed there (lem --help lists them)")
        raise ValueError(f"config key '{key}': unknown; {guess}{listed}")
    if error.validator == "enum":
        raise ValueError(f"config key '{where}': {error.instance!r} is not allowed; allowed: "
                         f"{', '.join(map(str, error.validator_value))}")
    raise ValueError(f"config key '{where}': {error.message}")


def selected_sweeps(config: dict) -> list[str]:
    """The sweeps a run makes: ``run_sweeps`` (by name) if given, else every sweep."""
    names = config.get("run_sweeps") or list(config["sweeps"])
    unknown = [n for n in names if n not in config["sweeps"]]
    if unknown:
        raise ValueError(f"config key 'run_sweeps': no sweep named {unknown[0]!r}; the sweeps "
                         f"are: {', '.join(config['sweeps'])}")
    return list(names)


OUTPUT_NAMES = ("speed_accuracy", "stability_map")  # outputs named like sweeps, not sweeps


def no_such_sweep(name: str, sweeps: list[str]) -> str:
    """What to say of a target ``results/<name>...`` that names no sweep of this config."""
    return (f"no sweep named {name!r} in this config; the sweeps are: {', '.join(sweeps)} "
            f"(and {', '.join(OUTPUT_NAMES)})")


def dim_name(key: str) -> str:
    """The dataset dim of a varied key: its name without the section (``element.ratio`` ->
    ``ratio``); where a later section of the scene table reuses a name, ``section_name`` for it
    (``matrix.fraction`` -> ``matrix_fraction``, ``model.type`` -> ``model_type``,
    ``packing.seed`` -> ``packing_seed``), so dims never clash."""
    section, _, field = key.partition(".")
    first = next(s for s, keys in SPEC.items() if field in keys)
    return field if first == section else f"{section}_{field}"


def merge_nested(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_nested(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def sweep_overrides(sweep: dict) -> dict:
    """The scene sections a sweep overrides."""
    return {k: v for k, v in sweep.items() if k in SPEC}


def sized(sweep: dict) -> bool:
    """A sweep whose samples are sized in length (lattice.width and height, fixed or varied):
    their node counts follow from the sizes and the spacing, not from nx."""
    given = set(sweep.get("lattice") or {}) | {k.partition(".")[2] for k in sweep.get("vary")
                                               or {} if k.startswith("lattice.")}
    return {"width", "height"} <= given


def check_sweep(name: str, sweep: dict) -> None:
    """What the schema cannot say: a varied key that the sweep also fixes is ambiguous, a
    sweep over element.type cannot mix fuses (other quantities) with springs or beams, and a
    calibration varies its two fitted keys over a grid."""
    types = (sweep.get("vary") or {}).get("element.type", [])
    if "fuse" in types and len(types) > 1:
        raise ValueError(f"sweep '{name}': element.type varies over {types}; fuses measure "
                         "conductivity, springs and beams moduli: sweep fuses on their own")
    if sized(sweep) and len(sweep["nx"]) > 1:
        raise ValueError(f"sweep '{name}': nx lists {sweep['nx']} with lattice.width and "
                         "height, which size the sample (its nx and ny follow from them and "
                         "lattice.spacing); allowed: one nx, unused (vary lattice.spacing or "
                         "the sizes instead)")
    for key in sweep.get("vary") or {}:
        section, _, field = key.partition(".")
        if field in (sweep.get(section) or {}):
            raise ValueError(f"sweep '{name}': '{key}' is both varied (vary) and fixed "
                             f"({section}: {{{field}: ...}}); keep one")
    calibrating = sweep.get("figure") == "calibrate"
    if "calibrate" in sweep and not calibrating:
        raise ValueError(f"sweep '{name}': 'calibrate' is the calibrate figure's key; the "
                         f"sweep's figure is {sweep.get('figure', 'curves')!r} (figure: "
                         "calibrate, or drop the key)")
    if calibrating:
        from .calibrate import MIN_LEVELS, PARAMETERS

        vary = sweep.get("vary") or {}
        short = {k: len(vary.get(k, [])) for k in PARAMETERS}
        if min(short.values()) < MIN_LEVELS:
            raise ValueError(f"sweep '{name}': figure calibrate fits {', '.join(PARAMETERS)} "
                             f"over a design grid: vary each over at least {MIN_LEVELS} "
                             f"values; got {short}")
        lists = {n: sweep_list(sweep, n) for n in ("nx", "alpha", "beta")}
        if max(map(len, lists.values())) > 1 or set(vary) - set(PARAMETERS):
            raise ValueError(f"sweep '{name}': figure calibrate varies only "
                             f"{', '.join(PARAMETERS)} (and seeds), with one nx, alpha and "
                             f"beta; got {lists}, vary {list(vary)}")


def anchor_files(sweep: dict, base: str) -> None:
    """A sweep's relative ``packing.file`` and ``packing.image`` made absolute against ``base`` (the workflow's
    directory), in place: the same file wherever the workflow runs."""
    packing = sweep.get("packing") or {}
    for key in ("file", "image"):
        path = packing.get(key)
        if path and not Path(path).is_absolute():
            packing[key] = str(Path(base) / path)


def point_scene(defaults: dict, sweep: dict, point: tuple) -> Scene:
    """The scene of one point: a tuple (nx, alpha, beta, varied values..., seed), as
    ``points`` gives it."""
    data = merge_nested(defaults or {}, sweep_overrides(sweep))
    nx, alpha, beta, *varied, seed = point
    lattice = data.setdefault("lattice", {})
    ny = max(2, int(round(nx * float(sweep.get("aspect", 1.0)))))
    lattice.update(alpha=float(alpha), beta=float(beta), seed=int(seed))
    if not sized(sweep):  # a sized sample's nodes follow from its size and spacing
        lattice.update(nx=int(nx), ny=ny)
    if "seed" not in (data.get("packing") or {}) and "packing.seed" not in (sweep.get("vary")
                                                                              or {}):
        data.setdefault("packing", {})["seed"] = int(seed)  # a new seed: a new packing too
    for key, value in zip(sweep.get("vary") or {}, varied):
        section, _, field = key.partition(".")
        data.setdefault(section, {})[field] = value
    if "element.type" in (sweep.get("vary") or {}):
        data = family_keys(data)
    return scene_from_dict(data)


def family_keys(data: dict) -> dict:
    """A study that sets element.type per point (a sweep varying it, a speed case's ``type``)
    gives each family its own element keys (stiffness for springs, ratio for beams...); the
    keys of the other families are dropped here, not silently ignored later."""
    element = data.get("element") or {}
    keep = set(element_keys(element.get("type", SPEC["element"]["type"].default))) | {"type"}
    return {**data, "element": {k: v for k, v in element.items() if k in keep}}


def points(sweep: dict):
    """Every point (nx, alpha, beta, varied values..., seed) of a sweep, in a fixed order."""
    varied = list((sweep.get("vary") or {}).values())
    return list(itertools.product(*(sweep_list(sweep, n) for n in ("nx", "alpha", "beta")),
                                  *varied, sweep_list(sweep, "seeds")))


def chunks(sweep: dict) -> dict[str, list[tuple]]:
    """The sweep's points by chunk, the workflow's jobs: the points on one network but for
    the seed (nx, alpha, beta and the varied keys of the network's sections), every seed and
    every value of the other varied keys together. Within a chunk the points of one seed come
    together, so that points on one network follow each other (they share it, and a factor's
    analysis: lem.studies.batch). Chunk names are path-safe: ``nx~50_alpha~0.3_beta~0.0``."""
    varied = list(sweep.get("vary") or {})
    network = [i for i, key in enumerate(varied) if key.split(".")[0] in NETWORK_SECTIONS
               and key != "packing.seed"]
    out: dict[str, list[tuple]] = {}
    order = {p: i for i, p in enumerate(points(sweep))}
    for point in order:
        out.setdefault("_".join(_path_parts(varied, point, network)), []).append(point)
    for name, members in out.items():
        members.sort(key=lambda p: (p[-1], order[p]))
    return out


def _text(value, kind: str) -> str:
    """Path text of a value: a float key's value by repr (it round-trips), others as they are."""
    return repr(float(value)) if kind == "float" else str(value)


def _path_parts(varied: list[str], point: tuple, which) -> list[str]:
    """``nx~..``, ``alpha~..``, ``beta~..`` and ``key~value`` of the varied keys ``which``
    (indices into ``varied``) of a point: the words of its path and of its chunk's name."""
    nx, alpha, beta, *values, _ = point
    parts = [f"nx~{nx}", f"alpha~{_text(alpha, 'float')}", f"beta~{_text(beta, 'float')}"]
    for i in which:
        section, _, field = varied[i].partition(".")
        parts.append(f"{varied[i]}~{_text(values[i], SPEC[section][field].kind)}")
    return parts


def point_path(name: str, sweep: dict, point: tuple) -> str:
    """``results/runs/<sweep>/nx~../alpha~../beta~../[key~../]seed~...nc``."""
    varied = list(sweep.get("vary") or {})
    parts = _path_parts(varied, point, range(len(varied)))
    seed = point[-1]
    return "/".join(["results", "runs", name, *parts, f"seed~{seed}.nc"])


def collect(name: str, sweep: dict, defaults: dict, runs: dict):
    """One Dataset of the sweep: dims nx, alpha, beta, the varied keys, seed. ``runs`` maps
    each point to the Dataset of its run (the netCDF contract of lem.result); the sweep's
    figure may collect more (lem.studies.figures)."""
    import xarray as xr

    example = point_scene(defaults, sweep, points(sweep)[0])
    coords = {d: np.asarray(sweep_list(sweep, d), dtype=t)
              for d, t in (("nx", np.int64), ("alpha", float), ("beta", float))}
    coord_attrs = {"nx": ("1", f"nodes per row N_x (N_y = {float(sweep.get('aspect', 1.0)):g} "
                              "N_x, rounded)"),
                   "alpha": ("1", "geometric disorder alpha"),
                   "beta": ("1", "fraction of elements removed beta")}
    for key, values in (sweep.get("vary") or {}).items():
        section, _, field = key.partition(".")
        spec = (element_table(example.element.type).get(field) if section == "element"
                else None) or SPEC[section][field]
        kind = {"int": np.int64, "float": float}.get(spec.kind, str)
        coords[dim_name(key)] = np.asarray(values, dtype=kind)
        coord_attrs[dim_name(key)] = (spec.unit, f"{key}: {spec.help}")
    coords["seed"] = np.asarray(sweep["seeds"], dtype=np.int64)
    coord_attrs["seed"] = ("1", "random seed of the sample")
    shape = tuple(len(v) for v in coords.values())
    dim_names = tuple(coords)
    point = {ix: tuple(coords[d][i].item() for d, i in zip(dim_names, ix))
             for ix in np.ndindex(shape)}
    first = runs[point[(0,) * len(shape)]]
    # what the first point's test measures (lem.loading); a sweep over lattice.periodic mixes
    # runs and cells, one over loading.confinement free and confined runs: the scalars of
    # either, NaN where a run has none (a rectangle has no bulk modulus; a cell has no
    # iterations)
    family = FAMILIES[example.element.type]
    kind, own = example.mode.kind(family), example.mode.sweep_scalars(family)
    scalars = own + tuple(n for n in EXTRA_SCALARS if n not in own
                          and any(n in ds for ds in runs.values()))
    scalars += GRANULAR_SCALARS if "weak_fraction_compression" in first else ()
    names = list(scalars) + ["wall_time", "iterations", "converged", "n_broken", "dofs"]
    arrays = {n: np.full(shape, np.nan) for n in names}
    attrs = {}
    for index in np.ndindex(shape):
        ds = runs[point[index]]
        for n in scalars:
            if n in ds:
                arrays[n][index] = float(ds[n])
                attrs.setdefault(n, dict(ds[n].attrs))
        arrays["wall_time"][index] = float(ds.attrs["wall_time_s"])
        arrays["iterations"][index] = float(ds["iterations"].sum()) if "iterations" in ds else 0
        arrays["converged"][index] = float(ds.attrs["converged"])
        arrays["n_broken"][index] = float(ds["n_broken"][-1])
        arrays["dofs"][index] = float(ds.attrs["n_nodes"] * ds.attrs["dofs_per_node"])
    out = xr.Dataset(coords=coords)
    for n in scalars:
        out[n] = (dim_names, arrays[n], attrs[n])
    hooks = [force_densities] if "elastic_normal_force" in first else []
    figure = FIGURES[sweep.get("figure", "curves")]
    hooks += [figure.collect] if figure.collect else []
    for hook in hooks:
        variables, extra_coords = hook(dim_names, shape, coords, runs, point)
        for c, (dim, values, c_attrs) in extra_coords.items():
            out = out.assign_coords({c: (dim, values, c_attrs)})
        for n, v in variables.items():
            out[n] = v
    out["wall_time"] = (dim_names, arrays["wall_time"],
                        {"units": "s", "long_name": "wall time of the run"})
    out["iterations"] = (dim_names, arrays["iterations"].astype(np.int64),
                         {"units": "1", "long_name": "solver iterations, all steps"})
    out["converged"] = (dim_names, arrays["converged"].astype(np.int8),
                        {"units": "1", "long_name": "1 if every equilibrium converged"})
    out["n_broken"] = (dim_names, arrays["n_broken"].astype(np.int64),
                       {"units": "1", "long_name": "elements broken at the end of the run"})
    out["dofs"] = (dim_names, arrays["dofs"].astype(np.int64),
                   {"units": "1", "long_name": "degrees of freedom of the run (nodes x dofs)"})
    for d, (units, long) in coord_attrs.items():
        out[d].attrs = {"units": units, "long_name": long}
    out.attrs = {"title": f"lem sweep '{name}'",
                 "quantities": kind,
                 "modulus": own[0], "strength": own[1],  # the figures' two scalars
                 "sweep": name,
                 "sweep_config": json.dumps(sweep),
                 "defaults": json.dumps(defaults),
                 "scene_example": json.dumps(example.to_dict())}
    return out


def schema_yaml() -> str:
    """The committed workflow/schemas/config.schema.yaml (a test checks they agree)."""
    import yaml

    return ("# Generated by: python -m lem.studies.sweep --schema (do not edit; a test checks it)\n"
            + yaml.safe_dump(config_schema(), sort_keys=False, width=100,
                             default_flow_style=None))


if __name__ == "__main__":
    import sys

    if sys.argv[1:] != ["--schema"]:
        sys.exit("usage: python -m lem.studies.sweep --schema")
    sys.stdout.write(schema_yaml())
