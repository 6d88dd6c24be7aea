"""Fracture statistics: bursts (avalanches) and their size distribution (Herrmann & Roux;
Hemmer & Hansen 1992 for the fibre bundle).

A run breaks elements one at a time (most-critical rule) and logs, for each break, the
macroscopic stress of the state it broke from. Under a controlled *load* the sample would carry
that stress sequence only up to its running maximum: a break that needs a stress above every
earlier one starts a new burst, and every break after it that needs no more than that record
belongs to the same burst (they follow at the same imposed load). So the bursts are the runs
between successive records of the break-stress sequence, the definition of Hemmer & Hansen,
whose distribution for the fibre bundle with equal load sharing is ``D(s) ~ s^(-5/2)`` exactly.
"""

from __future__ import annotations

import numpy as np


def burst_sizes(break_stress: np.ndarray) -> np.ndarray:
    """Sizes of the bursts of a sequence of break stresses (magnitudes), in order."""
    load = np.abs(np.asarray(break_stress, dtype=float))
    if load.size == 0:
        return np.zeros(0, dtype=np.int64)
    record = np.maximum.accumulate(load)
    starts = np.flatnonzero(np.r_[True, load[1:] > record[:-1]])
    return np.diff(np.r_[starts, load.size]).astype(np.int64)


def fit_exponent(sizes: np.ndarray, s_min: int = 1, s_max: int | None = None) -> tuple[float, float]:
    """Maximum-likelihood exponent ``tau`` of a discrete power law ``D(s) ~ s^-tau`` on
    ``s_min <= s <= s_max`` and its standard error (Clauset, Shalizi & Newman 2009, eq. 3.7
    for the discrete case, with the normalisation summed over the window)."""
    s = np.asarray(sizes, dtype=float)
    s_max = int(s.max()) if s_max is None else s_max
    s = s[(s >= s_min) & (s <= s_max)]
    if s.size < 2:
        return np.nan, np.nan
    support = np.arange(s_min, s_max + 1, dtype=float)
    mean_log = np.log(s).mean()
    taus = np.linspace(1.01, 5.0, 4000)

    def loglik(t):
        return -t * mean_log - np.log(np.sum(support ** -t))

    ll = np.array([loglik(t) for t in taus])
    k = int(np.argmax(ll))
    tau = taus[k]
    h = 1e-3
    curv = (loglik(tau + h) - 2 * loglik(tau) + loglik(tau - h)) / (h * h)
    return float(tau), float(1.0 / np.sqrt(-curv * s.size)) if curv < 0 else np.nan


def fibre_bundle_break_loads(thresholds: np.ndarray) -> np.ndarray:
    """Load per fibre at each break of a fibre bundle with equal load sharing, fibres taken in
    order of strength: the k-th weakest breaks at total load ``x_(k) (N - k + 1)`` (Hemmer &
    Hansen 1992). The independent check of :func:`burst_sizes`."""
    x = np.sort(np.asarray(thresholds, dtype=float))
    n = x.size
    return x * (n - np.arange(n))
