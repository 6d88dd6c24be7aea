"""Softening laws of a facet's tension (OOFEM's LatticeDamage; Rots' sequentially linear
analysis): a law in the crack opening w, regularised by the element's length, discretised into
a saw-tooth of secant stiffnesses and strengths.

Each law is a stress-opening curve sigma(w), piecewise linear, from the tensile strength f_t at
w = 0 to 0 at the opening w_c, its area the fracture energy G_F: ``linear`` (w_c = 2 G_F /
f_t) and ``bilinear`` (Petersson's: f_t / 3 at w_1 = 0.8 G_F / f_t, 0 at w_c = 3.6 G_F /
f_t). An element of length l and modulus E carries ``sigma = (1 - omega) E eps`` with the
opening ``w = l (eps - sigma / E)`` (the strain beyond the elastic one, times the length: G_F
per unit facet area whatever l), so its stress-strain curve ends at eps_c = w_c / l.

Saw-tooth (``teeth`` N): tooth k has the secant stiffness E_k through the curve's point at the
strain eps_k = eps_0 q^k, geometric from the elastic limit eps_0 = f_t / E towards eps_c
(q = (eps_c / eps_0)^(1/N)): the strains an element of l << l_ch = E G_F / f_t^2 passes
through are orders of magnitude apart, and the steps resolve each of them. Tooth k breaks
where its secant meets its strength; the element then drops to tooth k + 1 at that strain, and
after tooth N - 1 breaks. A drop dissipates 1/2 (E_k - E_{k+1}) eps_k^2 per unit volume (the
energy released at fixed ends); with the teeth's peaks on the curve their sum is below G_F,
so the strains of teeth k >= 1 are raised by one factor s that makes it G_F exactly (Rots'
ripple band, energy-equivalent: f_t and G_F kept, the curve followed to O(1/N); fit
``ripple``), or the law's openings are stretched by the factor c that does (fit ``stretch``:
the teeth on the stretched law, none stronger than f_t, the peaks converged in fewer teeth). The curve
must not snap back in an element (its strain fall as its stress falls): l < E |dw/dsigma|
on its steepest branch, 2 l_ch for the linear law, 1.2 l_ch for the bilinear one.
"""

from __future__ import annotations

import numpy as np

LAWS = ("brittle", "linear", "bilinear")


# (w, sigma / f_t) corners of each law's curve, w in units of G_F / f_t
CORNERS = {"linear": ((0.0, 1.0), (2.0, 0.0)),
           "bilinear": ((0.0, 1.0), (0.8, 1.0 / 3.0), (3.6, 0.0))}  # Petersson 1981


def stress_at_strain(law: str, strain: np.ndarray, young: np.ndarray, f_t: np.ndarray,
                     g_f: np.ndarray, length: np.ndarray) -> np.ndarray:
    """sigma(eps) of an element's softening branch (eps >= f_t / E): on each linear piece of
    the curve, w = w_a + (sigma_a - sigma) / slope, and eps = sigma / E + w / l solved for
    sigma; the piece is the one whose stresses bracket it."""
    corners = CORNERS[law]
    out = np.zeros_like(strain)
    for (w_a, s_a), (w_b, s_b) in zip(corners[:-1], corners[1:]):
        wa, wb = w_a * g_f / f_t, w_b * g_f / f_t
        sa, sb = s_a * f_t, s_b * f_t
        drop = (sa - sb) / (wb - wa)  # stress lost per unit opening on this piece
        # eps = sigma / E + (wa + (sa - sigma) / drop) / l
        sigma = (strain - (wa + sa / drop) / length) / (1.0 / young - 1.0 / (drop * length))
        on = (sigma <= sa) & (sigma >= sb)
        out = np.where(on & (out == 0), sigma, out)
    return np.clip(out, 0.0, f_t)


def snap_back_length(law: str, young, f_t, g_f):
    """The element length above which the law snaps back: E |dw / dsigma| on its steepest
    piece (the fastest fall of stress with opening: the smallest |dw / dsigma|), where
    d eps / d sigma = 1 / E - |dw / dsigma| / l turns positive."""
    corners = np.array(CORNERS[law])
    steepest = np.min(np.diff(corners[:, 0]) / -np.diff(corners[:, 1]))
    return steepest * young * g_f / f_t ** 2


def saw_tooth(law: str, teeth: int, young: np.ndarray, f_t: np.ndarray, g_f: np.ndarray,
              length: np.ndarray, fit: str = "ripple") -> tuple[np.ndarray, np.ndarray]:
    """(M, N) secant weights E_k / E and strength factors sigma_k / f_t of each element's
    teeth (column k = 0 the elastic element: 1, 1). ``brittle``: one tooth (the element breaks
    at f_t). Energy-equivalent either way (``fit``, :data:`FITS`): each element dissipates G_F
    per unit facet area (NaN where it cannot: a snap-back, l > :func:`snap_back_length`)."""
    return _teeth(law, teeth, young, f_t, g_f, length, fit)[:2]


def ripple(law: str, teeth: int, young: np.ndarray, f_t: np.ndarray, g_f: np.ndarray,
           length: np.ndarray, fit: str = "ripple") -> np.ndarray:
    """Per element, how far its teeth stand off the law. ``ripple``: the factor s its teeth
    k >= 1 ride above the curve (their strains and stresses s times the curve's point on their
    secant; ~ (w_c E / (f_t l))^(1/(2N))): the first softened teeth carry up to s f_t, so the
    peaks a run climbs to are biased up by a part of s - 1 (docs/materials.md, "The
    saw-tooth's own error"). ``stretch``: the factor c the law's openings are stretched by
    (its teeth on it, none above f_t). 1 for one tooth."""
    return _teeth(law, teeth, young, f_t, g_f, length, fit)[2]


# how the teeth are made to dissipate G_F (docs/materials.md, "The saw-tooth's own error")
FITS = ("ripple", "stretch")


def _points(law, teeth, young, f_t, g_f, length):
    """Tooth k's point on the law: the strain eps_0 q^k (geometric from f_t / E to the law's
    end), the law's stress there, and the energy per unit facet area the teeth with their
    peaks at those points would dissipate per unit volume (the drops 1/2 (E_k - E_k+1)
    eps_k^2)."""
    first = f_t / young
    last = CORNERS[law][-1][0] * g_f / f_t / length  # eps_c, where the curve ends
    k = np.arange(teeth)
    strain = first[:, None] * (last / first)[:, None] ** (k / teeth)
    stress = np.where(k == 0, f_t[:, None],
                      stress_at_strain(law, strain, young[:, None], f_t[:, None], g_f[:, None],
                                       length[:, None]))
    secant = stress / strain
    drops = 0.5 * (secant - np.hstack([secant[:, 1:], np.zeros((young.size, 1))]))
    return strain, stress, secant, drops * strain ** 2


def _teeth(law, teeth, young, f_t, g_f, length, fit):
    """:func:`saw_tooth`'s weights and strengths, and :func:`ripple`'s factor.

    ``ripple`` (Rots' energy-equivalent saw-tooth): the peaks on the law fall short of G_F, so
    the strains of teeth k >= 1 are raised by one factor s along their secants. ``stretch``:
    the peaks stay on a law whose openings are stretched by the factor c (G_F c in its
    corners) that makes them dissipate G_F, found by bisection (the energy grows with c): no
    tooth is stronger than f_t, the law is followed from below near f_t and a little above in
    its tail."""
    m = young.size
    if law == "brittle" or teeth == 1:
        return np.ones((m, 1)), np.ones((m, 1)), np.ones(m)
    if fit not in FITS:
        raise ValueError(f"fit {fit!r}; allowed: {', '.join(FITS)}")
    # an element that never breaks (f_t = inf: a Brazilian disk's bearing strips) stays on
    # its elastic tooth; one that would snap back has none (NaN)
    never = ~np.isfinite(f_t)
    snaps = ~never & (length >= snap_back_length(law, young, f_t, g_f))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if fit == "ripple":
            strain, stress, secant, energy = _points(law, teeth, young, f_t, g_f, length)
            factor = np.sqrt((g_f / length - energy[:, 0]) / np.sum(energy[:, 1:], axis=1))
            stress = np.hstack([stress[:, :1], stress[:, 1:] * factor[:, None]])
        else:
            low, high = np.ones(m), np.full(m, 2.0)
            for _ in range(60):  # bracket: double c until the teeth dissipate G_F
                short = np.sum(_points(law, teeth, young, f_t, g_f * high, length)[3],
                               axis=1) < g_f / length
                if not np.any(short & ~never & ~snaps):
                    break
                low, high = np.where(short, high, low), np.where(short, 2.0 * high, high)
            for _ in range(55):  # bisect to round-off
                factor = 0.5 * (low + high)
                short = np.sum(_points(law, teeth, young, f_t, g_f * factor, length)[3],
                               axis=1) < g_f / length
                low, high = np.where(short, factor, low), np.where(short, high, factor)
            factor = 0.5 * (low + high)
            strain, stress, secant, _ = _points(law, teeth, young, f_t, g_f * factor, length)
    factor = np.where(snaps, np.nan, factor)
    strength = np.hstack([np.ones((m, 1)), stress[:, 1:] / f_t[:, None]])
    strength[snaps] = np.nan
    weight = secant / young[:, None]
    weight[never], strength[never] = 1.0, 1.0
    return weight, strength, np.where(never, 1.0, factor)
