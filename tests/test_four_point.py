"""Four-point bending (``loading.mode: four-point``, lem.loading.four_point): the constant
moment between the load points, the elastic stiffness against Timoshenko's four-point formula
with the lattice's own E and G, the flexural strength, and the refusals.

Closed form (docs/running.md, "Four-point bending"): a simply supported beam of span S, depth
h, unit thickness, loaded by F = P/2 at a = (S - s)/2 from each support deflects at the load
points by delta = F a^2 (3 S - 4 a) / (6 E I) + F a / (kappa G h), I = h^3/12, kappa = 5/6
(superposed point loads: F a^2 b^2 / (3 E I S) from its own and F a^2 (S^2 - 2 a^2) / (6 E I S)
from the other; shear: F over the outer spans only); the regular spring lattice's E = 2k/sqrt3,
G = sqrt3 k / 4, and h = sqrt3/2 N_y a (tests/test_bending.py)."""

import numpy as np
import pytest

from lem import SceneError, load_scene, run_scene

YOUNG, SHEAR = 2 / np.sqrt(3), np.sqrt(3) / 4


def four_point(ny: int, *extra: str, load_span: float = 1 / 3):
    """A beam of S/h = 8 (span 0.8 of the length), elastic, one small-displacement step."""
    nx = int(round(8 * (ny - 1) * np.sqrt(3) / 2 / 0.8)) + 1
    ds = run_scene(load_scene(None, [f"lattice.nx={nx}", f"lattice.ny={ny}",
                                     "loading.mode=four-point",
                                     f"loading.load_span={load_span}",
                                     "element.threshold=.inf", "loading.max_strain=0.001",
                                     "loading.steps=1", "solver.method=linear", *extra]))
    return ds, nx


def supports_and_loads(ds, nx: int, load_span: float = 1 / 3) -> tuple:
    """x of the support nodes and of the load nodes (the nodes nearest their nominal places,
    as lem.loading.bending.beam_grips picks them: one node each)."""
    x, y = ds.x.values, ds.y.values
    low, high = x[np.isclose(y, y.min())], x[np.isclose(y, y.max())]
    middle, span = 0.5 * (nx - 1), 0.8 * (nx - 1)
    near = lambda nodes, place: nodes[np.argmin(np.abs(nodes - place))]  # noqa: E731
    supports = [near(low, middle + side * span / 2) for side in (-1, 1)]
    loads = [near(high, middle + side * load_span * span / 2) for side in (-1, 1)]
    return supports, loads


def timoshenko_ratio(ny: int) -> float:
    """The lattice's P / delta over Timoshenko's four-point formula, with the span and the
    load points' distance a from the supports of the nodes that hold them."""
    ds, nx = four_point(ny)
    (s0, s1), (l0, l1) = supports_and_loads(ds, nx)
    depth, span, a = ny * np.sqrt(3) / 2, s1 - s0, l0 - s0
    assert l1 - s1 == pytest.approx(-a)  # symmetric
    inertia = depth ** 3 / 12
    compliance = (0.5 * a ** 2 * (3 * span - 4 * a) / (6 * YOUNG * inertia)
                  + 0.5 * a / (5 / 6 * SHEAR * depth))  # delta per unit total load P
    imposed = 0.8 * (nx - 1)  # the deflection ratio's span (grips.length)
    return float(ds.bending_stiffness) / imposed * compliance


def section_moment(ds, x0: float) -> float:
    """The moment the elements crossing the vertical section x = x0 carry, about the section's
    mid-depth: -sum (y_cross - y_c) F_x of their forces on the left part."""
    x, y = ds.x.values, ds.y.values
    i, j = ds.node_i.values, ds.node_j.values
    cross = (x[i] - x0) * (x[j] - x0) < 0
    left = np.where(x[i] < x0, i, j)[cross]
    right = np.where(x[i] < x0, j, i)[cross]
    dx, dy = x[right] - x[left], y[right] - y[left]
    force_x = ds.force.values[cross] * dx / np.hypot(dx, dy)  # tension pulls the left node right
    y_cross = y[left] + dy * (x0 - x[left]) / dx
    return float(-np.sum((y_cross - 0.5 * (y.min() + y.max())) * force_x))


def test_the_moment_is_constant_between_the_load_points():
    """Statics of the regular (symmetric) beam: every section between the two load points
    carries M = (P/2) a, a the distance from a support node to its load node, to round-off;
    the outer spans carry (P/2) times the distance to the support, less than that."""
    ds, nx = four_point(17)
    load = abs(float(ds.bending_load[-1]))
    (support, _), (point, other) = supports_and_loads(ds, nx)
    expected = 0.5 * load * (point - support)
    # sections a quarter spacing off the nodes (x on multiples of a/2): no element ends on one
    inner = [section_moment(ds, x0) for x0 in np.arange(point + 0.25, other, 1.0)]
    assert len(inner) > 10 and np.allclose(inner, expected, rtol=1e-8), (inner, expected)
    x0 = support + 0.25 + np.floor(0.5 * (point - support))
    assert section_moment(ds, x0) == pytest.approx(0.5 * load * (x0 - support), rel=1e-8)


def pure_bending_ratio(ny: int) -> float:
    """The curvature of the mid-depth row in the middle half of the constant-moment zone (a
    parabola fitted to its u_y), times E I over M = (P/2) a: 1 in beam theory, where the zone
    bends purely (no shear force) and the load points' own disturbance has decayed."""
    ds, nx = four_point(ny)
    (s0, _), (l0, l1) = supports_and_loads(ds, nx)
    x, y, uy = ds.x.values, ds.y.values, ds.uy.values
    rows = np.unique(np.round(y, 9))
    mid_row, middle = np.isclose(y, rows[rows.size // 2]), 0.5 * (nx - 1)
    sel = mid_row & (np.abs(x - middle) < (l1 - l0) / 4)
    curvature = 2 * np.polyfit((x[sel] - middle) ** 2, uy[sel], 1)[0]
    moment = 0.5 * abs(float(ds.bending_load[-1])) * (l0 - s0)
    return abs(curvature) * YOUNG * (ny * np.sqrt(3) / 2) ** 3 / 12 / moment


def test_the_constant_moment_zone_bends_as_a_beam():
    """Measured: 1.0121, 1.0031, 1.0006 at N_y = 9, 17, 33: pure bending converges to
    M / (E I) with the lattice's own E, the error falling about 4x per doubling of the
    depth."""
    ratios = [pure_bending_ratio(ny) for ny in (9, 17, 33)]
    assert np.allclose(ratios, [1.0121, 1.0031, 1.0006], atol=5e-5), ratios
    assert abs(ratios[2] - 1) < abs(ratios[1] - 1) < abs(ratios[0] - 1)


def test_unnotched_beam_is_timoshenkos_four_point_beam_but_for_the_point_loads():
    """The load points' deflection against Timoshenko's four-point formula: measured 0.9777,
    0.9858, 0.9855 at N_y = 9, 17, 33. The lattice is 1.4 % softer at depth, and does not
    converge: beam theory leaves out the indentation under the four point loads (two loads
    and two supports, each one node: a concentrated load's local displacement in 2D grows
    with the logarithm of the depth over the contact), which three-point bending has at
    three points and at a larger deflection (its ratio 0.994-0.996, tests/test_bending.py)."""
    ratios = [timoshenko_ratio(ny) for ny in (9, 17, 33)]
    assert np.allclose(ratios, [0.9777, 0.9858, 0.9855], atol=5e-5), ratios
    assert all(abs(r - 1) < 0.025 for r in ratios)


def test_flexural_strength_is_the_constant_moments_stress():
    """A notched beam breaks from the notch tip, inside the constant-moment zone; its
    flexural strength is 3 P_max (S - s) / (2 h^2) over the net section."""
    ds = run_scene(load_scene(None, ["lattice.nx=97", "lattice.ny=29", "lattice.alpha=0.3",
                                     "loading.mode=four-point",
                                     "lattice.notch=[0.5, 0, 0.5, 0.2]",
                                     "loading.max_strain=0.02", "solver.method=event",
                                     "failure.rule=most-critical"]))
    depth = 29 * np.sqrt(3) / 2 - 0.2 * (29 - 1) * np.sqrt(3) / 2
    span = 0.8 * 96
    assert float(ds.flexural_strength) == pytest.approx(
        3 * abs(float(ds.peak_bending_load)) * span * (2 / 3) / (2 * depth ** 2), rel=1e-12)
    broken = ds.broken_step.values >= 0
    first = np.argsort(ds.broken_step.values[broken])[:3]
    i = ds.node_i.values[broken][first]
    assert np.all(np.abs(ds.x.values[i] - 48) < 4)  # at the notch, mid-span


@pytest.mark.parametrize("keys, message", [
    (["loading.load_span=1.0"], "loading.load_span"),
    (["loading.load_span=0.01"], "one node"),
    (["element.type=fuse"], "a beam bends"),
    (["model.type=beam-particle", "element.type=beam", "packing.particles=5"],
     "bonded models"),
])
def test_bad_combinations_are_refused_by_name(keys, message):
    with pytest.raises(SceneError, match=message):
        run_scene(load_scene(None, ["loading.mode=four-point", "lattice.nx=40",
                                    "lattice.ny=10", "element.threshold=.inf",
                                    "loading.steps=1", *keys]))
