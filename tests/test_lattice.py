"""Sec. 2: eq. 1-3 and the index neighbours against geometry; disorder, removal, notch, seeds."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from lem.geometry.lattice import (all_slot_nodes, build_lattice, dimensions, node_count, node_index,
                         regular_positions, row_and_column)

SIZES = [(2, 2), (2, 3), (3, 2), (5, 4), (6, 7), (13, 9)]


@pytest.mark.parametrize("nx, ny", SIZES)
def test_node_count_eq1(nx, ny):
    pos = regular_positions(nx, ny, 1.0)
    rows = np.round(pos[:, 1] / (np.sqrt(3) / 2)).astype(int)
    assert pos.shape[0] == node_count(nx, ny)
    counts = np.bincount(rows)
    assert np.all(counts[0::2] == nx) and np.all(counts[1::2] == nx - 1)


@pytest.mark.parametrize("nx, ny", SIZES)
def test_node_index_eq3(nx, ny):
    """Eq. 3 with k counted in half spacings gives the row-major number of each node."""
    pos = regular_positions(nx, ny, 1.0)
    k = np.round(2 * pos[:, 0]).astype(int)
    l = np.round(pos[:, 1] / (np.sqrt(3) / 2)).astype(int)
    assert np.all((k + l) % 2 == 0)
    assert np.array_equal(node_index(k, l, nx), np.arange(pos.shape[0]))
    row, col = row_and_column(nx, ny)
    assert np.array_equal(row, l)


@pytest.mark.parametrize("nx, ny", SIZES)
def test_index_neighbours_match_geometric_search(nx, ny):
    pos = regular_positions(nx, ny, 1.3) + 7.0
    pairs = cKDTree(pos).query_pairs(1.3 * 1.01, output_type="ndarray")
    geometric = {tuple(p) for p in np.sort(pairs, axis=1)}
    _, i, j = all_slot_nodes(nx, ny)
    indexed = {tuple(p) for p in np.sort(np.column_stack([i, j]), axis=1)}
    assert len(indexed) == i.size  # no element twice
    assert indexed == geometric
    # the slot axis is the geometric direction: 0, 60, 120 degrees
    slots, i, j = all_slot_nodes(nx, ny)
    d = slots // pos.shape[0]
    angle = np.degrees(np.arctan2(*(pos[j] - pos[i])[:, ::-1].T))
    assert np.allclose(angle, np.array([0.0, 60.0, 120.0])[d])



def present(net):
    """Which lattice slots (flat ids d N + i) hold an element of the generated network."""
    out = np.zeros(net.n_keys, dtype=bool)
    out[net.key] = True
    return out

def test_dimensions_eq2_tile_the_sample():
    """One cell of area sqrt(3)/2 a^2 per node: L_x L_y -> N sqrt(3)/2 a^2."""
    for nx, ny in [(10, 10), (40, 40), (41, 40)]:
        lx, ly = dimensions(nx, ny, 2.0)
        assert lx == 20.0 * nx / 10 and np.isclose(ly, np.sqrt(3) * ny)
        assert np.isclose(node_count(nx, ny) * np.sqrt(3) / 2 * 4.0, lx * ly, rtol=0.5 / nx)


def test_disorder_bounds_connectivity_and_seed():
    a, alpha = 1.5, 0.4
    lat = build_lattice(20, 15, a, alpha, 0.0, (), seed=3)
    reg = regular_positions(20, 15, a)
    shift = lat.positions - reg
    assert np.abs(shift).max() <= alpha * a
    assert np.abs(shift).max() > 0.9 * alpha * a  # fills the square
    assert np.isclose(shift.std(), alpha * a / np.sqrt(3), rtol=0.05)  # uniform on [-aa, aa]
    base = build_lattice(20, 15, a, 0.0, 0.0, (), seed=3)
    assert np.array_equal(present(lat), present(base))
    again = build_lattice(20, 15, a, alpha, 0.0, (), seed=3)
    assert np.array_equal(lat.positions, again.positions)
    other = build_lattice(20, 15, a, alpha, 0.0, (), seed=4)
    assert not np.allclose(lat.positions, other.positions)


def test_removal_fraction_nested_and_independent_of_alpha():
    n_all = all_slot_nodes(30, 30)[0].size
    prev = None
    for beta in (0.0, 0.1, 0.25, 0.5):
        lat = build_lattice(30, 30, 1.0, 0.3, beta, (), seed=9)
        assert present(lat).sum() == n_all - round(beta * n_all)
        if prev is not None:
            assert np.all(present(lat) <= prev)  # removed sets nested
        prev = present(lat)
    a = present(build_lattice(30, 30, 1.0, 0.0, 0.2, (), seed=9))
    b = present(build_lattice(30, 30, 1.0, 0.5, 0.2, (), seed=9))
    assert np.array_equal(a, b)


def test_notch_removes_exactly_the_crossing_elements():
    nx, ny = 21, 11
    # horizontal segment halfway between rows 5 and 6, from the left edge to mid-width
    yf = (5.5) / (ny - 1)
    lat = build_lattice(nx, ny, 1.0, 0.0, 0.0, ((0.0, yf, 0.5, yf),), seed=1)
    _, i, j = all_slot_nodes(nx, ny)
    pos = lat.positions
    ymid = 5.5 * np.sqrt(3) / 2
    xend = 0.5 * (nx - 1)
    xm = 0.5 * (pos[i, 0] + pos[j, 0])
    crossing = ((pos[i, 1] - ymid) * (pos[j, 1] - ymid) < 0) & (xm < xend)
    kept = present(lat)[all_slot_nodes(nx, ny)[0]]
    assert np.array_equal(~kept, crossing)
    assert crossing.sum() > 0


def test_no_triangle_can_fold_below_the_derived_alpha():
    """docs/paper-notes.md: the signed area of a lattice triangle is bilinear in its six node
    shifts, so over the box |shift| <= alpha a its minimum is at a corner; it vanishes at
    alpha = (3 - sqrt 3)/4. Below, every corner keeps a positive area; above, one folds."""
    import itertools

    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3) / 2]])

    def smallest_area(alpha):
        areas = []
        for shift in itertools.product((-alpha, alpha), repeat=6):
            p = tri + np.reshape(shift, (3, 2))
            u, v = p[1] - p[0], p[2] - p[0]
            areas.append(u[0] * v[1] - u[1] * v[0])
        return min(areas)

    bound = (3 - np.sqrt(3)) / 4
    assert smallest_area(bound * (1 - 1e-6)) > 0 > smallest_area(bound * (1 + 1e-6))
    assert abs(smallest_area(bound)) < 1e-12


def test_no_triangle_folds_below_the_bound_and_the_bound_is_tight():
    """docs/derivations.md: a corner and the opposite side moving towards each other by the
    most alpha allows fold the triangle at alpha = (3 - sqrt(3)) / 4, not before; random
    disorder just below it folds nothing."""
    from lem.geometry.lattice import FOLD_FREE_ALPHA
    from lem.geometry.network import signed_areas

    a = 1.0
    corners = np.array([[0.0, 0.0], [a, 0.0], [a / 2, np.sqrt(3) / 2 * a]])  # counter-clockwise
    for alpha, sign in ((FOLD_FREE_ALPHA - 1e-6, 1), (FOLD_FREE_ALPHA + 1e-6, -1)):
        moved = corners + alpha * a * np.array([[1.0, 1.0], [-1.0, -1.0], [-1.0, -1.0]])
        assert np.sign(signed_areas(moved, np.array([[0, 1, 2]]))[0]) == sign
    for seed in range(1, 6):
        net = build_lattice(30, 30, 1.0, FOLD_FREE_ALPHA - 1e-3, 0.0, (), seed)
        assert signed_areas(net.positions, net.triangles).min() > 0
        assert net.attrs["inverted_triangles"] == 0
    folded = build_lattice(30, 30, 1.0, 0.5, 0.0, (), 1)
    assert folded.attrs["inverted_triangles"] == int(
        (signed_areas(folded.positions, folded.triangles) <= 0).sum()) > 0
