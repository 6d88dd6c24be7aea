"""Element families (sec. 3): fuses (1 dof per node), springs (2), beams (3), and the draws of
their per-element properties. ``build_model`` is the one place a scene's ``element`` section
becomes a model; the solvers and the driver see only :class:`base.ElementModel`."""

from __future__ import annotations

import numpy as np

from ..geometry.network import Network
from ..scene import PHASES, phase_keys
from ..streams import stream
from .base import ElementModel
from .beam import BeamModel, shear_parameter
from .beam_particle import BeamParticleModel
from .fuse import FuseModel
from .spring import SpringModel

FAMILIES = {"spring": SpringModel, "beam": BeamModel, "fuse": FuseModel}


def draw_per_element(network: Network, value: float, spread: float, weibull_modulus: float,
                     rng: np.random.Generator) -> np.ndarray:
    """``value`` everywhere, or uniform in ``[v (1 - w), v (1 + w)]``, or Weibull of shape
    ``m`` and scale ``v``. One draw per key of the generator (every element it could have
    made), so that alpha, beta and notches never change which value an element gets."""
    if spread > 0:
        full = value * (1.0 + spread * rng.uniform(-1.0, 1.0, size=network.n_keys))
    elif np.isfinite(weibull_modulus):
        full = value * rng.weibull(weibull_modulus, size=network.n_keys)
    else:
        return np.full(network.n_elements, value)
    return full[network.key]


# the key of each family's per-element modulus-like property
PROPERTY = {"spring": "stiffness", "beam": "modulus", "fuse": "conductance"}


def phase_properties(element, phases: dict, network: Network, seed: int):
    """Per element: rupture threshold and the family's property (k, E_b or g), each element
    with the keys of its phase (sec. 5.3: ``phases.<phase>`` over the element section). The
    draws of every phase use the same variates (one stream per quantity), so phases given one
    set of keys reproduce the homogeneous sample exactly."""
    n = network.n_elements
    code = network.labels.get("phase")
    groups = [(np.ones(n, dtype=bool), {})] if code is None else [
        (code == c, phases.get(name) or {}) for c, name in enumerate(PHASES)]
    name = PROPERTY[element.type]
    threshold, value = np.empty(n), np.empty(n)
    for mask, given in groups:
        keys = {k: given.get(k, getattr(element, k)) for k in phase_keys(element.type)}
        th = draw_per_element(network, keys["threshold"], keys["threshold_spread"],
                              keys["weibull_modulus"], stream(seed, "threshold"))
        spread = draw_per_element(network, 1.0, keys["stiffness_spread"], np.inf,
                                  stream(seed, "stiffness"))
        threshold[mask] = th[mask]
        value[mask] = keys[name] * spread[mask]
    return threshold, value


def build_model(element, network: Network, seed: int, linear: bool,
                phases: dict | None = None) -> ElementModel:
    """The model of a scene's ``element`` section (and ``phases``, on a network labelled by
    phase) on ``network``; thresholds and stiffnesses drawn on their own streams of ``seed``
    (independent of alpha and beta)."""
    threshold, value = phase_properties(element, phases or {}, network, seed)
    if element.type == "fuse":
        return FuseModel(network, value, threshold)
    if element.type == "beam":
        phi = shear_parameter(element.ratio, element.poisson, element.theory)
        if element.criterion == "beam-particle":
            return BeamParticleModel(network, value, element.ratio, phi, threshold,
                                     element.rotation_threshold, linear)
        bending = element.bending_factor if element.criterion == "combined" else 0.0
        return BeamModel(network, value, element.ratio, phi, threshold, linear, bending)
    if element.stiffness_scaling == "inverse_length":
        value = value * network.spacing / network.lengths
    return SpringModel(network, value, threshold, linear)


__all__ = ["FAMILIES", "ElementModel", "SpringModel", "BeamModel", "BeamParticleModel",
           "FuseModel", "build_model",
           "draw_per_element"]
