"""Statistics of contact forces (sec. 6, Fig. 11; Radjai et al. 1998).

Compressive and tensile normal forces are taken apart and each normalised by its own mean:
``x = |f_n| / <|f_n|>``. The weak network is the contacts below the mean (x < 1; the paper finds
about 60 % of them); the strong network (x > 1) decays exponentially, ``p(x) ~ exp(-b x)``.
The decay rate is the maximum-likelihood one of an exponential truncated at 1,
``b = 1 / <x - 1>`` over the strong contacts (a histogram fit would depend on the bins).
Forces below 1e-9 of the largest (sections with every element broken, rattlers) are left out.
"""

from __future__ import annotations

import numpy as np

SIGNS = {"compression": -1.0, "tension": 1.0}  # normal forces are tension positive
PDF_EDGES = np.linspace(0.0, 6.0, 25)  # bins of x = |f_n| / <|f_n|> for the densities
MIN_STRONG = 5  # strong contacts needed for a decay rate


def normalised(normal_force: np.ndarray, sign: str) -> np.ndarray:
    """``|f_n| / <|f_n|>`` of the contacts of one sign."""
    f = np.asarray(normal_force, dtype=float)
    floor = 1e-9 * np.abs(f).max() if f.size else 0.0
    chosen = SIGNS[sign] * f
    chosen = chosen[chosen > floor]
    return chosen / chosen.mean() if chosen.size else chosen


def force_statistics(normal_force: np.ndarray) -> dict:
    """Per sign: contact count, weak fraction and strong-network decay rate."""
    out = {}
    for sign in SIGNS:
        x = normalised(normal_force, sign)
        strong = x[x > 1.0]
        out[sign] = {"contacts": int(x.size),
                     "weak_fraction": float((x < 1.0).mean()) if x.size else np.nan,
                     "strong_decay": float(1.0 / (strong - 1.0).mean())
                     if strong.size >= MIN_STRONG else np.nan}
    return out


def force_density(normal_force: np.ndarray, sign: str) -> np.ndarray:
    """Probability density of x over PDF_EDGES (the mass beyond the last edge is left out)."""
    x = normalised(normal_force, sign)
    if not x.size:
        return np.full(PDF_EDGES.size - 1, np.nan)
    counts, _ = np.histogram(x, bins=PDF_EDGES)
    return counts / (x.size * np.diff(PDF_EDGES))
