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

import numpy as np
import xarray as xr

from ..post.forces import PDF_EDGES, SIGNS
from ..scene import SPEC, Scene, element_keys, json_schema, scene_from_dict
from .granular import COMPARED, GRANULAR_SCALARS, granular_variables

# scene keys a sweep sets through its own lists (or cannot vary: a notch is not a scalar)
NOT_VARIED = ("lattice.nx", "lattice.ny", "lattice.alpha", "lattice.beta", "lattice.seed",
              "lattice.notch", "phases.particle", "phases.matrix", "phases.particle_matrix",
              "phases.particle_particle")
# Sweep names whose files would collide with other outputs: results/runs/speed_accuracy/...,
# results/figures/stability_map.png, results/runs/stability/{mode}.nc
RESERVED_NAMES = ("speed_accuracy", "stability_map", "stability")
# curves: E and sigma_Y against the varied dim; cracks: broken elements per point (Fig. 5);
# beam: E and nu against C_r with eq. 10-11; fuse: conductivity against beta with EMT and the
# percolation threshold; bursts: burst-size distribution and exponent; spring_vs_beam: both
# families against a varied key (lem.studies.plotting)
# granular: E, sigma_Y and the force statistics against the matrix fraction; force_network:
# Figs. 10-11 from the runs; granular_cracks: Fig. 8, cracks on two meshes with and without
# particles; models: the LEM against the beam-particle model and the LAMMPS DEM (sec. 6-7);
# models_failure: the LEM's crack and peak against the beam-particle model's (sec. 7)
# (lem.studies.granular_plots)
FIGURES = ("curves", "cracks", "beam", "fuse", "bursts", "spring_vs_beam", "granular",
           "force_network", "granular_cracks", "models", "models_failure")

# the scalars collected from each run, by kind of element (lem.result.QUANTITIES)
SCALARS = {"mechanical": ("young_modulus", "failure_stress", "poisson_ratio", "failure_strain"),
           "electrical": ("conductivity", "failure_current", "failure_field")}


def config_schema() -> dict:
    """JSON schema of the workflow config, built on the scene schema."""
    scene = json_schema()
    sweep_props = {
        "nx": {"type": "array", "items": {"type": "integer", "minimum": 2}, "minItems": 1,
               "uniqueItems": True, "description": "sample sizes N_x (= N_y)"},
        "alpha": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 0.5},
                  "minItems": 1, "uniqueItems": True, "description": "geometric disorder values"},
        "beta": {"type": "array", "items": {"type": "number", "minimum": 0,
                                            "exclusiveMaximum": 1},
                 "minItems": 1, "uniqueItems": True, "description": "removed fractions"},
        "seeds": {"type": "array", "items": {"type": "integer", "minimum": 0}, "minItems": 1,
                  "uniqueItems": True, "description": "random seeds (lattice.seed) per point"},
        "figure": {"type": "string", "enum": list(FIGURES), "default": "curves",
                   "description": "curves: E and sigma_Y with spread over seeds; cracks: the "
                                  "lattice with its broken elements, one panel per point"},
    }
    sweep_props["vary"] = vary_schema(scene)
    sweep_props.update(copy.deepcopy(scene["properties"]))
    for section in SPEC:
        sweep_props[section]["description"] = f"overrides of the scene's {section} keys"
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "description": "lem workflow config: a default scene and named sweeps",
        "type": "object",
        "properties": {
            "defaults": {**scene, "description": "the scene every sweep starts from",
                         "default": {}},
            "sweeps": {"type": "object", "description": "name -> sweep",
                       "additionalProperties": {
                           "type": "object", "properties": sweep_props,
                           "required": ["nx", "alpha", "beta", "seeds"],
                           "additionalProperties": False},
                       "propertyNames": {"pattern": "^[A-Za-z0-9_-]+$",
                                         "not": {"enum": list(RESERVED_NAMES)}}},
            "speed_accuracy": speed_schema(scene),
            "stability_map": {"type": "boolean", "default": True,
                              "description": "run the stability map (lem.studies.stability): each "
                                             "failure mode, method x parameter -> outcome"},
        },
        "required": ["sweeps"],
        "additionalProperties": False,
    }


def vary_schema(scene: dict) -> dict:
    """Schema of a sweep's ``vary``: every scene key but NOT_VARIED, each a list of values of
    that key's own type and range."""
    props = {}
    for section, keys in SPEC.items():
        for name in keys:
            dotted = f"{section}.{name}"
            if dotted in NOT_VARIED:
                continue
            item = copy.deepcopy(scene["properties"][section]["properties"][name])
            item.pop("default", None)
            props[dotted] = {"type": "array", "items": item, "minItems": 1, "uniqueItems": True,
                             "description": f"values of {dotted}: the dataset's dim '{name}'"}
    return {"type": "object", "properties": props, "additionalProperties": False,
            "default": {}, "description": "other scene keys to sweep (dotted) -> values; each "
                                          "becomes a dim of the dataset, named like the key"}


def speed_schema(scene: dict) -> dict:
    """Schema of the ``speed_accuracy`` section (lem.studies.speed): sizes, seeds, a base scene,
    the reference and the cases, each a method with its knobs."""
    solver = scene["properties"]["solver"]["properties"]
    loading = scene["properties"]["loading"]["properties"]
    element = scene["properties"]["element"]["properties"]
    case = {"type": "object", "required": ["method"], "additionalProperties": False,
            "properties": {"method": {**solver["method"],
                                      "enum": [m for m in solver["method"]["enum"]
                                               if m != "auto"]},
                           "steps": loading["steps"], "tol": solver["tol"],
                           "time_step": solver["time_step"], "damping": solver["damping"],
                           "type": copy.deepcopy(element["type"])}}
    for p in case["properties"].values():
        p.pop("default", None)
    return {
        "type": ["object", "null"], "additionalProperties": False,
        "description": "null: no chart; else the speed against accuracy chart: each case on "
                       "each (nx, seed), timed and compared with the reference run (lem.studies.speed)",
        "required": ["nx", "seeds", "reference", "cases"],
        "properties": {
            "nx": {"type": "array", "items": {"type": "integer", "minimum": 4}, "minItems": 1,
                   "uniqueItems": True, "description": "sample sizes N_x (= N_y)"},
            "seeds": {"type": "array", "items": {"type": "integer", "minimum": 0},
                      "minItems": 1, "uniqueItems": True, "description": "lattice seeds"},
            "scene": {**{k: v for k, v in copy.deepcopy(scene).items() if k != "$schema"},
                      "description": "overrides of the defaults"},
            "reference": {**case, "description": "the converged reference run"},
            "cases": {"type": "array", "items": case, "minItems": 1,
                      "description": "method and knobs of each case"},
        },
    }


def coerce_numbers(obj, schema: dict | None = None):
    """Strings become numbers where, and only where, the config schema wants a number.
    Snakemake's ``--config`` hands nested values over as strings
    (``defaults={'element': {'threshold': 0.02}}``); a string key stays a string, so a wrong
    value still meets the schema's error naming the key."""
    return _coerce(obj, config_schema() if schema is None else schema)


def _coerce(obj, schema: dict):
    if "anyOf" in schema:  # the first alternative the coerced value satisfies (notch)
        import jsonschema

        tries = [_coerce(obj, alt) for alt in schema["anyOf"]]
        return next((t for t, alt in zip(tries, schema["anyOf"])
                     if jsonschema.Draft202012Validator(alt).is_valid(t)), obj)
    if isinstance(obj, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        extra = extra if isinstance(extra, dict) else {}
        return {k: _coerce(v, props.get(k, extra)) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_coerce(v, schema.get("items", {})) for v in obj]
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


def dim_name(key: str) -> str:
    """The dataset dim of a varied key: its name without the section (``element.ratio`` ->
    ``ratio``); where a later section of the scene table reuses a name, ``section_name`` for it
    (``matrix.fraction`` -> ``matrix_fraction``, ``model.type`` -> ``model_type``,
    ``packing.seed`` -> ``packing_seed``), so dims never clash."""
    section, _, field = key.partition(".")
    first = next(s for s, keys in SPEC.items() if field in keys)
    return field if first == section else f"{section}_{field}"


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def sweep_overrides(sweep: dict) -> dict:
    """The scene sections a sweep overrides."""
    return {k: v for k, v in sweep.items() if k in SPEC}


def check_sweep(name: str, sweep: dict) -> None:
    """What the schema cannot say: a varied key that the sweep also fixes is ambiguous, and a
    sweep over element.type cannot mix fuses (other quantities) with springs or beams."""
    types = (sweep.get("vary") or {}).get("element.type", [])
    if "fuse" in types and len(types) > 1:
        raise ValueError(f"sweep '{name}': element.type varies over {types}; fuses measure "
                         "conductivity, springs and beams moduli: sweep fuses on their own")
    for key in sweep.get("vary") or {}:
        section, _, field = key.partition(".")
        if field in (sweep.get(section) or {}):
            raise ValueError(f"sweep '{name}': '{key}' is both varied (vary) and fixed "
                             f"({section}: {{{field}: ...}}); keep one")


def point_scene(defaults: dict, sweep: dict, point: tuple) -> Scene:
    """The scene of one point: a tuple (nx, alpha, beta, varied values..., seed), as
    ``points`` gives it."""
    data = _merge(defaults or {}, sweep_overrides(sweep))
    nx, alpha, beta, *varied, seed = point
    lattice = data.setdefault("lattice", {})
    lattice.update(nx=int(nx), ny=int(nx), alpha=float(alpha), beta=float(beta), seed=int(seed))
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
    return list(itertools.product(sweep["nx"], sweep["alpha"], sweep["beta"], *varied,
                                  sweep["seeds"]))


def _text(value, kind: str) -> str:
    """Path text of a value: a float key's value by repr (it round-trips), others as they are."""
    return repr(float(value)) if kind == "float" else str(value)


def point_path(name: str, sweep: dict, point: tuple) -> str:
    """``results/runs/<sweep>/nx~../alpha~../beta~../[key~../]seed~...nc``."""
    nx, alpha, beta, *varied, seed = point
    parts = [f"nx~{nx}", f"alpha~{_text(alpha, 'float')}", f"beta~{_text(beta, 'float')}"]
    for key, value in zip(sweep.get("vary") or {}, varied):
        section, _, field = key.partition(".")
        parts.append(f"{key}~{_text(value, SPEC[section][field].kind)}")
    return "/".join(["results", "runs", name, *parts, f"seed~{seed}.nc"])


def collect(name: str, sweep: dict, defaults: dict, runs: dict) -> xr.Dataset:
    """One Dataset of the sweep: dims nx, alpha, beta, the varied keys, seed. ``runs`` maps
    each point to the Dataset of its run (the netCDF contract of lem.result)."""
    coords = {"nx": np.asarray(sweep["nx"], dtype=np.int64),
              "alpha": np.asarray(sweep["alpha"], dtype=float),
              "beta": np.asarray(sweep["beta"], dtype=float)}
    coord_attrs = {"nx": ("1", "nodes per row N_x (= N_y)"),
                   "alpha": ("1", "geometric disorder alpha"),
                   "beta": ("1", "fraction of elements removed beta")}
    for key, values in (sweep.get("vary") or {}).items():
        section, _, field = key.partition(".")
        spec = SPEC[section][field]
        kind = {"int": np.int64, "float": float}.get(spec.kind, str)
        coords[dim_name(key)] = np.asarray(values, dtype=kind)
        coord_attrs[dim_name(key)] = (spec.unit, f"{key}: {spec.help}")
    coords["seed"] = np.asarray(sweep["seeds"], dtype=np.int64)
    coord_attrs["seed"] = ("1", "random seed of the sample")
    shape = tuple(len(v) for v in coords.values())
    dim_names = tuple(coords)
    first = runs[tuple(coords[d][0].item() for d in dim_names)]
    kind = "electrical" if "conductivity" in first else "mechanical"
    scalars = SCALARS[kind] + (GRANULAR_SCALARS if "weak_fraction_compression" in first else ())
    names = list(scalars) + ["wall_time", "iterations", "converged", "n_broken", "dofs"]
    arrays = {n: np.full(shape, np.nan) for n in names}
    attrs = {}
    bursts = {}
    for index in np.ndindex(shape):
        point = tuple(coords[d][i].item() for d, i in zip(dim_names, index))
        ds = runs[point]
        if sweep.get("figure") == "bursts":
            bursts[index] = np.bincount(ds["burst_size"].values.astype(np.int64))
        for n in scalars:
            arrays[n][index] = float(ds[n])
            attrs.setdefault(n, dict(ds[n].attrs))
        arrays["wall_time"][index] = float(ds.attrs["wall_time_s"])
        arrays["iterations"][index] = float(ds["iterations"].sum())
        arrays["converged"][index] = float(ds.attrs["converged"])
        arrays["n_broken"][index] = float(ds["n_broken"][-1])
        arrays["dofs"][index] = float(ds.attrs["n_nodes"] * ds.attrs["dofs_per_node"])
    out = xr.Dataset(coords=coords)
    for n in scalars:
        out[n] = (dim_names, arrays[n], attrs[n])
    extra = granular_variables(dim_names, shape, coords, runs, sweep.get("figure"))
    if extra:
        out = out.assign_coords(sign=list(SIGNS), force_bin=0.5 * (PDF_EDGES[1:] + PDF_EDGES[:-1]))
        out["sign"].attrs = {"units": "1", "long_name": "sign of the normal force"}
        out["force_bin"].attrs = {"units": "1", "long_name": "bin centre of |f_n| / <|f_n|>"}
        if "pearson" in extra:
            out = out.assign_coords(compared_model=list(COMPARED))
            out["compared_model"].attrs = {"units": "1", "long_name": "pair-wise model "
                                           "compared with the LEM (model.type)"}
        for n, v in extra.items():
            out[n] = v
    if bursts:
        top = max(b.size for b in bursts.values())
        hist = np.zeros(shape + (top,), dtype=np.int64)
        for index, b in bursts.items():
            hist[index][:b.size] = b
        out = out.assign_coords(burst_size=np.arange(top))
        out["burst_size"].attrs = {"units": "1", "long_name": "burst size s (elements)"}
        out["burst_count"] = (dim_names + ("burst_size",), hist,
                              {"units": "1", "long_name": "number of bursts of size s "
                                                          "(post/bursts.py)"})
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
                 "sweep": name,
                 "sweep_config": json.dumps(sweep),
                 "defaults": json.dumps(defaults),
                 "scene_example": json.dumps(point_scene(defaults, sweep, points(sweep)[0])
                                             .to_dict())}
    return out


def schema_yaml() -> str:
    """The committed workflow/schemas/config.schema.yaml (a test checks they agree)."""
    import yaml

    return ("# Generated by: python -m lem.studies.sweep --schema (do not edit; a test checks it)\n"
            + yaml.safe_dump(config_schema(), sort_keys=False))


if __name__ == "__main__":
    import sys

    if sys.argv[1:] != ["--schema"]:
        sys.exit("usage: python -m lem.studies.sweep --schema")
    sys.stdout.write(schema_yaml())
