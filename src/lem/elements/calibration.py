"""From a material's E and nu to a facet lattice's E_0 and shear ratio alpha (docs/materials.md).

A lattice of facets (lem.elements.facet) under an isotropic strain keeps the affine field on
any Delaunay triangulation (the shear springs carry nothing, and the Voronoi facets balance
every node: the cotangent identity), so its 2D bulk modulus is K = E_0 / 2 exactly; with
K = E / (2 (1 - nu)), ``E_0 = E / (1 - nu)``. Its shear modulus is the affine one,
E_0 (1 + alpha) / 4, on the regular lattice only: disorder relaxes it (non-affine shear), by
up to a third at small alpha. alpha is therefore found on the lattice's own shear curve
G(alpha) / E_0 such that G = E / (2 (1 + nu)): in closed form on the regular lattice
(alpha = (1 - 3 nu) / (1 + nu)), from :data:`RANDOM_SHEAR` (measured) on the random lattice of
the default point process, and for any other geometry (a disordered triangular lattice,
another min_distance) from periodic cells of that geometry measured when first asked for
(lem.elements.facet.shear_curve), once per process.
"""

from __future__ import annotations

import numpy as np

# G / E_0 of periodic random facet cells against alpha: lattice.kind random, min_distance 0.6,
# 40 x 40, the mean of seeds 1-8 (standard errors 0 at alpha = 1, 1e-4 ... 9e-4 below; the
# measurement: measure_shear_curve; tests/test_facet.py re-measures three points)
RANDOM_SHEAR = (
    (0.05, 0.13780), (0.065, 0.15333), (0.08, 0.16675), (0.1, 0.18243), (0.12, 0.19634),
    (0.14, 0.20897), (0.17, 0.22616), (0.2, 0.24180), (0.25, 0.26539), (0.3, 0.28677),
    (0.35, 0.30653), (0.4, 0.32505), (0.45, 0.34258), (0.5, 0.35930), (0.6, 0.39078),
    (0.7, 0.42021), (0.8, 0.44803), (0.9, 0.47455), (1.0, 0.50000))
DEFAULT_MIN_DISTANCE = 0.6
AFFINE = ((0.0, 0.25), (1.0, 0.5))  # G / E_0 = (1 + alpha) / 4: the regular lattice, exactly


def target_shear(poisson: float) -> float:
    """G / E_0 of the material: (1 - nu) / (2 (1 + nu))."""
    return (1.0 - poisson) / (2.0 * (1.0 + poisson))


def affine_poisson(alpha: float) -> float:
    """The regular lattice's nu at the shear ratio alpha: (1 - alpha) / (3 + alpha)."""
    return (1.0 - alpha) / (3.0 + alpha)


def calibrate(young, poisson: float, curve) -> tuple[np.ndarray, float]:
    """(E_0, alpha) of facets whose lattice (shear curve ``curve``) has the material's E and
    nu; ValueError (the allowed range in words) where the curve does not reach its G."""
    alphas, shear = np.array(curve).T
    target = target_shear(poisson)
    if not shear.min() - 1e-12 <= target <= shear.max() + 1e-12:
        lowest = (1.0 - 2.0 * shear.min()) / (1.0 + 2.0 * shear.min())
        raise ValueError(f"this lattice's facets reach nu <= {lowest:.3g} (shear ratio "
                         f"{alphas.min():g} and more)")
    return np.asarray(young, dtype=float) / (1.0 - poisson), float(np.interp(target, shear,
                                                                           alphas))
