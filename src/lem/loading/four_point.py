"""Four-point bending (``loading.mode: four-point``): the supports of three-point bending
(lem.loading.bending), the load on two points ``loading.load_span`` of the support span S
apart about the middle, both moved towards the supports by ``strain * S``. Each load point is
one node, as each support is: a roller, free to turn (a rigid patch of several nodes would
hold the beam's top face flat under it and carry a couple, lowering the moment between the
loads). Between the load points the moment is constant, M = P (S - s) / 4 for the total load
P and the load span s, and the flexural strength is 3 P_max (S - s) / (2 h^2) over the net
section (the three-point one at s = 0). Timoshenko's deflection of the load points:
delta = F a^2 (3 S - 4 a) / (6 E I) + F a / (kappa G h), F = P / 2 on each, a = (S - s) / 2
(docs/running.md)."""

from __future__ import annotations

from ..keys import Key
from ..variables import Attribute, Variable
from .base import FORCE_PER_LENGTH, Grips, Loading
from .bending import (BEAM_ATTRIBUTES, BENDING, CMOD, REQUIRES, SPAN, beam_attributes,
                      beam_grips, gauged, ligament, mouth_gauge)

FOUR_POINT_QUANTITIES = {
    **BENDING,
    "strength": ("peak_bending_load", "force", "peak load P of the load points together "
                 "(negative: downwards)"),
    "response": ("bending_load", "force", "load per unit thickness P of the load points "
                 "together after the row's failures (negative: downwards)"),
}


class FourPointBending(Loading):
    name = "four-point"
    roles = FOUR_POINT_QUANTITIES
    help = ("four-point: two loads loading.load_span x S apart about the middle, the "
            "supports of bending (a constant moment between the loads)")
    keys = {"span": SPAN,
            "load_span": Key("float", 1 / 3, "four-point: distance between the two load "
                             "points as a fraction of the support span S (third-point "
                             "loading: 1/3)", low=0, high=1, low_open=True, high_open=True)}
    requires = REQUIRES
    attributes = (*BEAM_ATTRIBUTES, Attribute("load_points_apart", "distance s between the "
                                              "two load points (length)"))
    sign = -1.0  # towards the supports
    variables = (Variable("flexural_strength", (), FORCE_PER_LENGTH, "flexural strength "
                          "3 P_max (S - s) / (2 h^2), s the load span, h the net section's "
                          "depth (less the mid-span notch)", "all"), CMOD)

    def grips(self, model, loading) -> Grips:
        half = loading.load_span / 2
        return beam_grips(model, loading.axis, loading.span, 0.0, (-half, half))

    def attribute_values(self, run) -> dict:
        return {**beam_attributes(run),
                "load_points_apart": float(run.grips.length * run.scene.loading.load_span)}

    def derived(self, run, measures) -> dict:
        arm = run.grips.length * (1 - run.scene.loading.load_span)  # S - s
        return {"flexural_strength": 3 * abs(measures.failure_stress) * arm
                / (2 * ligament(run) ** 2 * run.thickness), **gauged(run)}

    def gauge(self, model, scene):
        return mouth_gauge(model, scene)


FOUR_POINT = FourPointBending()
