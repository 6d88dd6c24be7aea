"""Element families (sec. 3): fuses (1 dof per node), springs (2), beams (3), and the draws of
their per-element properties. ``build_model`` is the one place a scene's ``element`` section
becomes a model; the solvers and the driver see only :class:`base.ElementModel`."""

from __future__ import annotations

import numpy as np

from ..geometry.network import Network
from ..streams import stream
from .base import ElementModel
from .beam import BeamModel, shear_parameter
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


def build_model(element, network: Network, seed: int, linear: bool) -> ElementModel:
    """The model of a scene's ``element`` section on ``network``; thresholds and stiffnesses
    drawn on their own streams of ``seed`` (independent of alpha and beta)."""
    threshold = draw_per_element(network, element.threshold, element.threshold_spread,
                                 element.weibull_modulus, stream(seed, "threshold"))
    spread = draw_per_element(network, 1.0, element.stiffness_spread, np.inf,
                              stream(seed, "stiffness"))
    if element.type == "fuse":
        return FuseModel(network, element.conductance * spread, threshold)
    if element.type == "beam":
        phi = shear_parameter(element.ratio, element.poisson, element.theory)
        bending = element.bending_factor if element.criterion == "combined" else 0.0
        return BeamModel(network, element.modulus * spread, element.ratio, phi, threshold,
                         linear, bending)
    stiffness = element.stiffness * spread
    if element.stiffness_scaling == "inverse_length":
        stiffness = stiffness * network.spacing / network.lengths
    return SpringModel(network, stiffness, threshold, linear)


__all__ = ["FAMILIES", "ElementModel", "SpringModel", "BeamModel", "FuseModel", "build_model",
           "draw_per_element"]
