"""Macroscopic measurements of a run (paper sec. 5).

Stress is the grip reaction over the width, strain the grip displacement over the length, both
from eq. 2 (lem.drive.grips). The Young modulus is the initial slope, taken as the secant of the
first step's elastic equilibrium (before any break in that step): its geometric nonlinearity is
of the order of that strain. The Poisson ratio comes from the homogeneous strain fitted by least
squares to the same displacement field, over the nodes that carry load (a dangling node or a
loose fragment is held where it is and would bias the fit); under a confining pressure, whose
own lateral strain is in that field, from the free sides' strain increment over the first
strain step instead. A confined run also gives the 2D bulk modulus K: the pressure's state at
zero strain and the first strain step's increment, superposed (linear elasticity before any
break), reach the hydrostatic state sigma_axial = -p on a path of the biaxial test, and
K = p / (-eps_volumetric) there (docs/running.md, "Confinement"). Both are NaN if the first
strain step broke elements (its increment is then not elastic). The failure stress sigma_Y is one
thing for every method: the peak of the stress the sample carried, i.e. of the elastic stress
just before a break (``History.elastic_stress``: a step's first equilibrium, or an event's
pre-break state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..outcomes import Outcome


@dataclass(frozen=True)
class Measures:
    young_modulus: float
    poisson_ratio: float
    failure_stress: float
    failure_strain: float
    bulk_modulus: float = math.nan  # confined runs only


def fitted_strain(positions: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Least-squares displacement gradient ``H`` of ``u ~ c + H X``; returns the symmetric part."""
    design = np.column_stack([np.ones(len(positions)), positions - positions.mean(axis=0)])
    coef, *_ = np.linalg.lstsq(design, u, rcond=None)
    grad = coef[1:].T  # H[a, b] = d u_a / d X_b
    return 0.5 * (grad + grad.T)


def crack_overlap(broken_a: np.ndarray, broken_b: np.ndarray) -> float:
    """Jaccard index of two broken sets (bool per element), |A & B| / |A | B|: the crack
    agreement of two runs of one sample; 1 when both are empty."""
    union = np.count_nonzero(broken_a | broken_b)
    return 1.0 if union == 0 else np.count_nonzero(broken_a & broken_b) / union


def crack_distance(points_a: np.ndarray, points_b: np.ndarray) -> tuple[float, float]:
    """Mean and Hausdorff distance between two cracks given as point sets (K, 2) (broken
    elements' midpoints): each point's distance to the other crack's nearest; the mean is the
    average of the two directions' means, the Hausdorff distance the largest of all (both 0
    for a crack against itself, NaN if either has no point). Where two broken sets differ
    (a Jaccard index below 1), these say how far apart the cracks lie."""
    if not len(points_a) or not len(points_b):
        return math.nan, math.nan
    from scipy.spatial import cKDTree  # here: 0.2 s of every start-up otherwise

    a_to_b = cKDTree(points_b).query(points_a)[0]
    b_to_a = cKDTree(points_a).query(points_b)[0]
    return (float(0.5 * (a_to_b.mean() + b_to_a.mean())),
            float(max(a_to_b.max(), b_to_a.max())))


def measure(run) -> Measures:
    """The measures of a finished run (a :class:`lem.drive.record.RunRecord`). A run that
    stopped keeps what its history before the stop measures (:func:`valid_rows`); a run
    without a load path measures nothing; sigma_Y is NaN where no element can break."""
    hist = run.history
    strain = np.asarray(hist.strain)
    nan = math.nan
    elastic = np.where(valid_rows(run), np.asarray(hist.elastic_stress), nan)
    if run.reason is Outcome.NO_LOAD_PATH or np.count_nonzero(np.isfinite(elastic)) < 2:
        return Measures(nan, nan, nan, nan)
    # the first strain step's secant (after a confining pressure's row at zero strain)
    k = int(np.flatnonzero(strain != 0)[0]) if np.any(strain != 0) else 1
    young = (elastic[k] - elastic[k - 1]) / (strain[k] - strain[k - 1])
    carrying = run.elastic_carrying
    poisson = bulk = nan
    pressure = run.scene.loading.confinement
    if run.length_dofs and pressure > 0:
        if hist.n_broken[k] == 0 and hist.converged[k]:
            rows = slice(k - 1, k + 1)  # the pressure's row and the first strain step
            poisson, bulk = confined_moduli(pressure, strain[rows], elastic[rows],
                                            hist.lateral_strain[rows])
    elif run.length_dofs and carrying.sum() >= 3 and np.isfinite(young):  # not fuses
        eps = fitted_strain(run.network.positions[carrying], run.u_elastic[carrying][:, :2])
        a = run.grips.load_axis
        poisson = -eps[1 - a, 1 - a] / eps[a, a] if eps[a, a] != 0 else nan
    if not np.isfinite(run.threshold).any():  # nothing can break: no failure stress
        return Measures(float(young), float(poisson), nan, nan, float(bulk))
    peak = int(np.nanargmax(np.abs(elastic)))
    return Measures(float(young), float(poisson), float(elastic[peak]), float(strain[peak]),
                    float(bulk))


def valid_rows(run) -> np.ndarray:
    """Rows whose elastic stress (a row's first equilibrium, before its breaks) is an
    equilibrium: every row up to the first that did not converge, and that row too when its
    first equilibrium converged (its elastic stress is then finite)."""
    ok = np.asarray(run.history.converged, dtype=bool)
    stop = int(np.argmin(ok)) if not ok.all() else ok.size
    rows = np.arange(ok.size) <= stop
    return rows & np.isfinite(np.asarray(run.history.elastic_stress))


def confined_moduli(pressure: float, strain, stress, lateral) -> tuple[float, float]:
    """Poisson ratio and 2D bulk modulus of a confined run from its pressure row (strain 0:
    the sides loaded, the grips held) and its first strain step (two elastic states).
    The pressure's own lateral strain is in the first state: nu is the increment of the free
    sides' strain over the step (superposition: the unconfined response). Superposed, the two
    states reach the hydrostatic one where the axial stress is -p too, at the strain
    e* = (-p - sigma_0) / E; there the volumetric strain is e* + lateral(e*), K = -p / it."""
    d_strain = strain[1] - strain[0]
    young = (stress[1] - stress[0]) / d_strain
    slope = (lateral[1] - lateral[0]) / d_strain  # -nu
    axial = strain[0] + (-pressure - stress[0]) / young
    volumetric = axial + lateral[0] + slope * (axial - strain[0])
    return float(-slope), float(-pressure / volumetric)
