"""A published experiment predicted (figure ``experiment``; the tests and their data:
lem.reference.experiments): facet beams of a shipped test's geometry, each run's peak and its
post-peak loads at a few crack-mouth openings set against the measured band, beside the
cohesive crack of the same beam and material solved without the lattice (none where the notch
is off mid-span: the reference cracks there; docs/experiments.md). A point whose material is
not the published one is marked: it is then a fit or a sensitivity, not a prediction."""

from __future__ import annotations

import json

import numpy as np

from ..loading.bending import face_notch
from .size_effect import cohesive_curve, facet_beam

OPENINGS = (0.05, 0.1, 0.15, 0.2)  # mm: the post-peak openings compared


def shipped_test(run, figure: str, previous=None) -> tuple:
    """(beam, experiment) of a sweep's run on a shipped test's geometry, in mm and N, the same
    test as ``previous`` (the sweep's earlier runs'); one error naming the figure otherwise."""
    from ..reference.experiments import EXPERIMENTS, matching

    beam, (offset, depth) = facet_beam(run, figure), run_notch(run)
    geometry = (*beam[:3], depth, beam[4])  # the face notch's depth, at mid-span or off it
    found = matching(geometry, offset)
    if found is None:
        shipped = "; ".join(f"{e.name}: {e.geometry()}, offset {e.offset}"
                            for e in EXPERIMENTS.values())
        raise ValueError(f"figure '{figure}': the beam (length, depth, span, notch, "
                         f"thickness) = {geometry}, its notch {offset} off mid-span, is no "
                         f"shipped experiment's; shipped: {shipped} "
                         "(lem.reference.experiments)")
    if previous is not None and found is not previous:
        raise ValueError(f"figure '{figure}': one experiment per sweep; got {previous.name} "
                         f"and {found.name}")
    units = (run.cmod.attrs.get("units"), run.bending_load.attrs.get("units"))
    if units != ("mm", "N"):
        raise ValueError(f"figure '{figure}': the experiments are in mm and N; the "
                         f"sweep's units are {units} (units: {{length: mm, force: N}})")
    return beam, found


def run_notch(run) -> tuple[float, float]:
    """A facet beam's face notch (the one its gauge straddles): its mouth's distance from
    mid-span and its depth, in the scene's length unit ((0, 0): none)."""
    scene = json.loads(run.attrs["scene"])
    lat, axis = scene["lattice"], 1 if scene["loading"]["axis"] == "y" else 0
    notch = face_notch(lat["notch"] or (), axis)
    if notch is None:
        return 0.0, 0.0
    along, across = ("height", "width") if axis == 1 else ("width", "height")
    return (notch[0] - 0.5) * float(lat[across]), notch[1] * float(lat[along])


def edge_at(band_cmod, edge) -> np.ndarray:
    """A band's edge at the compared openings; NaN past the band's last row (not its end
    value: the measured curves stop there)."""
    openings = np.array(OPENINGS)
    return np.where(openings <= band_cmod.max(), np.interp(openings, band_cmod, edge), np.nan)


def experiment_comparison(dims, shape, coords, runs, point):
    from ..reference.experiments import compare

    nan = float("nan")
    n = len(OPENINGS)
    published = np.zeros(shape, dtype=np.int8)
    peak, peak_error, coh_peak, coh_error = (np.full(shape, nan) for _ in range(4))
    peak_class = np.full(shape, "", dtype=object)
    post, post_error, coh_post_error = (np.full(shape + (n,), nan) for _ in range(3))
    post_class = np.full(shape + (n,), "", dtype=object)
    solved, exp = {}, None
    for ix in np.ndindex(shape):
        run = runs[point[ix]]
        beam, exp = shipped_test(run, "experiment", exp)
        published[ix] = exp.is_published(beam[5:9])
        mine = compare(exp, run.cmod.values, run.bending_load.values, OPENINGS)
        peak[ix], peak_error[ix], peak_class[ix] = (mine["peak"], mine["peak_error"],
                                                    mine["peak_class"])
        post[ix] = [row[1] for row in mine["openings"]]
        post_error[ix] = [row[4] for row in mine["openings"]]
        post_class[ix] = [row[5] for row in mine["openings"]]
        if beam not in solved:  # the reference cracks at mid-span: none off it
            curve = (cohesive_curve(beam, beam[8], counts=(80, 100, 200)) if exp.offset == 0.0
                     else None)
            solved[beam] = (curve, None if curve is None else
                            compare(exp, curve.cmod, curve.load, OPENINGS))
        curve, theirs = solved[beam]
        if curve is not None and curve.resolved:  # else NaN: none, or its peak not reached
            coh_peak[ix], coh_error[ix] = theirs["peak"], theirs["peak_error"]
            coh_post_error[ix] = [row[4] for row in theirs["openings"]]
    low, high = exp.peak_band()
    band_cmod, band_low, band_high = exp.band()
    first = next(iter(solved.values()))[0]  # the first point's cohesive crack (none: empty)
    curve_cmod, curve_load = (first.cmod, first.load) if first is not None else ([], [])
    tag = {"experiment": exp.name, "source": exp.source, "material_source": exp.material_source}
    rel = "relative to the measured band's middle"
    variables = {
        "as_published": (dims, published, {"units": "1", "long_name": "1: the point's "
                         "material is the published one (a prediction); 0: it is not"}),
        "predicted_peak_load": (dims, peak, {"units": "N", "long_name": "the lattice's peak "
                                "load"}),
        "peak_error": (dims, peak_error, {"units": "1", "long_name": f"the lattice's peak {rel}",
                                          **tag}),
        "peak_class": (dims, peak_class.astype(str), {"long_name": "the lattice's peak against "
                       "the measured peaks' interval: within, above, below"}),
        "post_peak_load": (dims + ("opening",), post, {"units": "N", "long_name": "the "
                           "lattice's load when its mouth first opens to the opening past its "
                           "peak (NaN: unreached)"}),
        "post_peak_error": (dims + ("opening",), post_error, {"units": "1", "long_name":
                            f"the lattice's post-peak load {rel}"}),
        "post_peak_class": (dims + ("opening",), post_class.astype(str), {"long_name":
                            "within, above, below the measured band; unreached"}),
        "cohesive_peak_load": (dims, coh_peak, {"units": "N", "long_name": "the cohesive "
                               "crack's peak, same beam, material and law (lem.reference."
                               "cohesive_beam; NaN where not resolved)"}),
        "cohesive_peak_error": (dims, coh_error, {"units": "1", "long_name":
                                f"the cohesive crack's peak {rel}"}),
        "cohesive_post_peak_error": (dims + ("opening",), coh_post_error, {"units": "1",
                                     "long_name": f"the cohesive crack's post-peak load {rel}"}),
        "measured_peak_low": ((), low, {"units": "N", "long_name": "the lowest measured "
                              "peak bound (the band's lower edge's maximum)", **tag}),
        "measured_peak_high": ((), high, {"units": "N", "long_name": "the highest measured "
                               "peak bound (the band's upper edge's maximum)"}),
        "measured_low": (("opening",), edge_at(band_cmod, band_low), {
            "units": "N", "long_name": "the band's lower edge at the opening (NaN past its "
            "last row)"}),
        "measured_high": (("opening",), edge_at(band_cmod, band_high), {
            "units": "N", "long_name": "the band's upper edge at the opening (NaN past its "
            "last row)"}),
        "cohesive_cmod": (("cohesive_row",), curve_cmod, {"units": "mm", "long_name":
                          "the first point's cohesive crack: CMOD per tip position"}),
        "cohesive_load": (("cohesive_row",), curve_load, {"units": "N", "long_name":
                          "the first point's cohesive crack: load per tip position"}),
    }
    extra = {"opening": ("opening", np.array(OPENINGS), {"units": "mm", "long_name":
                         "crack-mouth opening past the peak where loads are compared"}),
             "cohesive_row": ("cohesive_row", np.arange(len(curve_load)),
                              {"units": "1", "long_name": "tip position of the cohesive crack"})}
    return variables, extra
