"""A calibration's predictions (rule ``predict_calibration``; the fit: lem.studies.calibrate):
the lattice at the fitted f_t and G_F on the fitted test (the check that the response surface
did not mislead) and at the other sizes, each with two probes for the predicted peak's standard
error by first-order propagation of the fit's covariance."""

from __future__ import annotations

import json

import numpy as np

from ..reference.experiments import experiment
from .calibrate import DEFAULT_STEP, OBSERVABLES, PARAMETERS, measured, observed
from .sweep import point_scene, sweep_list


def prediction_scenes(defaults: dict, sweep: dict, dataset) -> tuple[list, list, float]:
    """The prediction runs, (scale, seed, probe, scene) each, with the scales and the step:
    the fitted values (probe 0) and each parameter moved by the step in log (probes 1, 2), at
    scale 1 (the fitted test) and at each of ``calibrate.predict_scales`` (width and height
    times the scale; thickness, spacing and platen unchanged)."""
    spec = sweep.get("calibrate") or {}
    step = float(spec.get("step", DEFAULT_STEP))
    scales = [1.0] + [float(s) for s in spec.get("predict_scales", []) if float(s) != 1.0]
    fitted = np.array([float(dataset.fitted_tensile_strength),
                       float(dataset.fitted_fracture_energy)])
    base = {k: v for k, v in sweep.items() if k not in ("vary", "calibrate")}
    out = []
    for scale in scales:
        for seed in sweep["seeds"]:
            point = (sweep["nx"][0], *(sweep_list(sweep, n)[0] for n in ("alpha", "beta")),
                     seed)
            for probe in range(3):
                values = fitted * np.exp(step * (np.arange(2) == probe - 1))
                own = json.loads(json.dumps(base))
                lat = own["lattice"]
                lat.update(width=lat["width"] * scale, height=lat["height"] * scale)
                own["element"] = dict(own.get("element") or {}, threshold=float(values[0]),
                                      fracture_energy=float(values[1]))
                out.append((scale, int(seed), probe, point_scene(defaults, own, point)))
    return out, scales, step


def predict(defaults: dict, sweep: dict, dataset, run=None):
    """The prediction runs (prediction_scenes) and the predicted peaks with their standard
    errors (first order: the probes' gradient of log peak and the fit's covariance) as one
    Dataset; the fitted test's curve at the fitted values beside its measured band."""
    import xarray as xr

    import lem

    run = run or lem.run_scene
    exp = experiment(dataset.measured_load.attrs["experiment"])
    tasks, scales, step = prediction_scenes(defaults, sweep, dataset)
    seeds = [int(s) for s in sweep["seeds"]]
    peak = np.full((len(scales), len(seeds), 3), np.nan)
    curves, depth = {}, np.zeros(len(scales))
    verified = np.full((len(seeds), len(OBSERVABLES)), np.nan)
    classes = np.full((len(seeds), len(OBSERVABLES)), "unreached", dtype=object)
    converged = np.ones((len(scales), len(seeds), 3), dtype=np.int8)
    for scale, seed, probe, scene in tasks:
        i, j = scales.index(scale), seeds.index(seed)
        ds = run(scene)
        peak[i, j, probe] = float(np.abs(ds.bending_load.values).max())
        converged[i, j, probe] = int(ds.attrs["converged"])
        depth[i] = float(scene.lattice.height)
        if probe == 0:
            curves[(i, j)] = (ds.cmod.values, np.abs(ds.bending_load.values))
            if scale == 1.0:
                verified[j], classes[j] = observed(exp, ds)
    cov = np.asarray(dataset.fit_covariance.values)
    grad = (np.log(peak[..., 1:]) - np.log(peak[..., :1])) / step  # d log peak / d x
    se = np.sqrt(np.einsum("...i,ij,...j->...", grad, cov, grad))
    rows = max(len(c[0]) for c in curves.values())
    cmod = np.full((len(scales), len(seeds), rows), np.nan)
    load = np.full_like(cmod, np.nan)
    for (i, j), (c, l) in curves.items():
        cmod[i, j, :len(c)], load[i, j, :len(l)] = c, l
    middle, _ = measured(exp)
    dims = ("scale", "seed")
    out = xr.Dataset(
        {"predicted_peak_load": (dims, peak[..., 0], {"units": "N", "long_name": "the "
                                 "lattice's peak at the fitted values (scale 1: the fitted "
                                 "test itself)"}),
         "predicted_peak_se": (dims, se, {"units": "1", "long_name": "standard error of log "
                               "peak from the fit's covariance (first order, the probes' "
                               "gradient)"}),
         "probe_peak_load": (dims + ("probe",), peak, {"units": "N", "long_name": "peak at "
                             "the fitted values (probe 0) and with f_t (1) or G_F (2) times "
                             f"exp({step:g})"}),
         "peak_gradient": (dims + ("parameter",), grad, {"units": "1", "long_name": "d log "
                           "peak / d (log f_t, log G_F), by the probes"}),
         "converged": (dims + ("probe",), converged, {"units": "1", "long_name": "1 if every "
                       "equilibrium of the run converged"}),
         "verified_load": (("seed", "observable"), verified, {"units": "N", "long_name":
                           "the fitted test's run at the fitted values: its peak and loads at "
                           "the openings past it"}),
         "verified_error": (("seed", "observable"), verified / middle - 1, {"units": "1",
                            "long_name": "verified_load relative to the measured band's "
                            "middle"}),
         "verified_class": (("seed", "observable"), classes.astype(str), {"long_name":
                            "verified_load against the measured band (compare's classes): "
                            "within, above, below, unreached"}),
         "cmod": (dims + ("row",), cmod, {"units": "mm", "long_name": "crack-mouth opening at "
                  "the fitted values (NaN past the run's last row)"}),
         "bending_load": (dims + ("row",), load, {"units": "N", "long_name": "load at the "
                          "fitted values"})},
        coords={"scale": ("scale", np.array(scales), {"units": "1", "long_name": "width and "
                          "height over the fitted test's"}),
                "seed": ("seed", np.array(seeds, dtype=np.int64), {"units": "1",
                         "long_name": "random seed of the sample"}),
                "depth": ("scale", depth, {"units": "mm", "long_name": "beam depth D"}),
                "parameter": ("parameter", np.array(PARAMETERS)),
                "observable": ("observable", np.array(OBSERVABLES))},
        attrs={"title": "lem calibration: predictions with the fitted values",
               "experiment": exp.name,
               "step": step, "fitted_tensile_strength": float(dataset.fitted_tensile_strength),
               "fitted_fracture_energy": float(dataset.fitted_fracture_energy)})
    return out
