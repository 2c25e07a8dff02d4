"""The O(n log n) centred, wrap-around and mixture discrepancies against scipy's pairwise
sums and an exactly summed pairwise reference; their compiled kernels and the kinetic
star sweep against numpy and O(n^2) twins; the d > 2 size limit; the torus Delaunay
neighbours from a margin of copies against the whole 3 x 3 tiling."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial import Delaunay
from scipy.stats import qmc

import samplers
from analysis._discrepancy_kernels import (abs_difference_pair_sums, abs_product_pair_sum,
                                           star_kinetic, star_sweep)
from analysis.discrepancy import (QUADRATIC_LIMIT, _star_inputs, centred_family_discrepancy,
                                  discrepancies, l2_discrepancy, left_out_note,
                                  quadratic_left_out)
from analysis.spatial import _torus_delaunay_neighbours

METHODS = ("CD", "WD", "MD")


@st.composite
def point_sets(draw, dim=2, max_n=200):
    """n = 1 .. max_n points: uniform, or on a grid of a few steps (ties in x and y, 0
    and 1 included), with repeated points, with a block of coordinates at 0."""
    n = draw(st.integers(1, max_n))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    points = rng.random((n, dim))
    levels = draw(st.sampled_from([0, 1, 2, 5, 64]))
    if levels:
        points = np.round(points * levels) / levels
    if draw(st.booleans()):
        points = points[rng.integers(0, n, n)]
    zeroed = draw(st.sampled_from([(), (0,), (dim - 1,), tuple(range(dim))]))
    points[: draw(st.integers(0, n)), list(zeroed)] = 0.0
    return points


# hypothesis's own floats: 0, 1, 0.5, subnormals and their neighbours
float_point_sets = st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=1,
                            max_size=40).map(lambda pts: np.asarray(pts, dtype=np.float64))


def like_scipy(points, method):
    """scipy's value to 1e-10 relative, or to scipy's own drift where D is small:
    its running sum of n^2 terms of order 1 is off by up to a few n 2^-52 (2.7 n 2^-52
    the largest measured against `exactly_summed`, random and low-discrepancy sets,
    n <= 200, d = 1 and 2; 1D sets of 200 random points reach 2.6e-10 relative)."""
    return pytest.approx(qmc.discrepancy(points, method=method), rel=1e-10,
                         abs=8 * len(points) * 2.0**-52)


@given(points=point_sets())
@pytest.mark.parametrize("method", METHODS)
def test_equals_scipys_pairwise_sum(method, points):
    assert centred_family_discrepancy(points, method) == like_scipy(points, method)


@given(points=float_point_sets)
@pytest.mark.parametrize("method", METHODS)
def test_equals_scipy_on_edge_floats(method, points):
    assert centred_family_discrepancy(points, method) == like_scipy(points, method)


@given(points=point_sets(dim=1))
@pytest.mark.parametrize("method", METHODS)
def test_one_dimension_equals_scipy(method, points):
    assert centred_family_discrepancy(points, method) == like_scipy(points, method)


def exactly_summed(points, method):
    """scipy's closed form with every one of its n^2 + n products summed by math.fsum:
    the reference without the drift of a running sum of n^2 terms."""
    n, d = points.shape
    a = np.abs(points - 0.5)
    rows = []
    for i in range(n):
        dx = np.abs(points[i] - points)
        if method == "CD":
            factors = 1 + 0.5 * a[i] + 0.5 * a - 0.5 * dx
        elif method == "WD":
            factors = 1.5 - dx + dx**2
        else:
            factors = 15 / 8 - 0.25 * a[i] - 0.25 * a - 0.75 * dx + 0.5 * dx**2
        rows.append(math.fsum(np.prod(factors, axis=1)))
    single = {"CD": 1 + 0.5 * a - 0.5 * a**2, "MD": 5 / 3 - 0.25 * a - 0.25 * a**2}
    leading = {"CD": (13 / 12) ** d, "WD": -((4 / 3) ** d), "MD": (19 / 12) ** d}[method]
    terms = [leading, math.fsum(rows) / n**2]
    if method in single:
        terms.append(-2.0 / n * math.fsum(np.prod(single[method], axis=1)))
    return math.fsum(terms)


# The closed forms add O(1) terms (up to about 4) that cancel down to D: a result good
# to a few roundings of them is good to about 1e-15 absolutely, whatever D.
ROUNDINGS_OF_THE_TERMS = 1e-14


@given(points=point_sets())
@pytest.mark.parametrize("method", METHODS)
def test_equals_the_exactly_summed_closed_form(method, points):
    assert centred_family_discrepancy(points, method) == pytest.approx(
        exactly_summed(points, method), rel=0, abs=ROUNDINGS_OF_THE_TERMS)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name, n", [("sobol", 256), ("sobol-owen", 500), ("jittered", 400),
                                     ("uniform", 300)])
def test_low_discrepancy_sets_keep_the_absolute_accuracy(method, name, n):
    """Where D is small (CD 6e-6 for 500 sobol-owen points) the absolute error stays that
    of the terms; scipy's running sum drifts by more (see docs/analysis.md)."""
    points = samplers.get(name)(n, rng=3)
    assert centred_family_discrepancy(points, method) == pytest.approx(
        exactly_summed(points, method), rel=0, abs=ROUNDINGS_OF_THE_TERMS)


def test_l2_discrepancy_takes_the_fast_forms_up_to_two_dimensions():
    points = samplers.sobol(64, rng=0)
    line = points[:, :1]
    for name, method in (("centered", "CD"), ("wrap-around", "WD"), ("mixture", "MD")):
        assert l2_discrepancy(points, name) == centred_family_discrepancy(points, method)
        assert l2_discrepancy(line, name) == centred_family_discrepancy(line, method)
    with pytest.raises(ValueError, match="d <= 2"):
        centred_family_discrepancy(np.full((3, 3), 0.5), "CD")
    with pytest.raises(ValueError, match="method must be one of"):
        centred_family_discrepancy(points, "centered")


@given(points=point_sets(max_n=80))
def test_pair_sum_kernels_equal_numpy_over_every_pair(points):
    c, w = points[:, 0] - 0.5, points[:, 1] - 0.5
    q = 1.0 + 0.25 * np.abs(w)
    order = np.argsort(c, kind="stable")
    c, w, q = c[order], w[order], q[order]
    below = np.tril(np.ones((len(c), len(c)), dtype=bool), -1)           # pairs j < i
    dc = (c[:, None] - c[None, :])[below]
    first, second = abs_difference_pair_sums(c, q, w)
    close = dict(rel=1e-12, abs=1e-12)
    assert first == pytest.approx(np.sum(dc * (q[:, None] + q[None, :])[below]), **close)
    assert second == pytest.approx(np.sum(dc * np.outer(w, w)[below]), **close)
    rank = np.searchsorted(np.sort(w), w, side="left")
    assert abs_product_pair_sum(c, w, rank) == pytest.approx(
        np.sum(np.abs(dc) * np.abs(w[:, None] - w[None, :])[below]), **close)


@pytest.mark.slow
@given(points=point_sets())
def test_kinetic_star_sweep_equals_the_quadratic_sweep(points):
    """The kinetic tournament picks the same box, so the same floating-point value."""
    inputs = _star_inputs(points)
    assert star_kinetic(*inputs) == pytest.approx(star_sweep(*inputs), rel=1e-13)


def test_kinetic_star_sweep_on_ordered_sets_and_one_row():
    """Points on the diagonal, the antidiagonal, one row and one column, and all at 1:
    each winner changes as often as it can, or the tournament is one leaf."""
    x = np.linspace(0.0, 1.0, 301)
    for points in (np.stack([x, x], 1), np.stack([x, 1 - x], 1), np.stack([x, 0 * x + 0.3], 1),
                   np.stack([0 * x + 0.3, x], 1), np.ones((5, 2)), np.zeros((5, 2))):
        inputs = _star_inputs(points)
        assert star_kinetic(*inputs) == pytest.approx(star_sweep(*inputs), rel=1e-13)


def test_above_the_limit_d_over_2_is_left_out():
    """scipy's O(n^2 d) sums run up to n^2 d = QUADRATIC_LIMIT and are NaN above it;
    2D never is (its forms are O(n log n))."""
    points = samplers.uniform(20, 3, rng=1)                 # n^2 d = 1200
    computed = discrepancies(points, quadratic_limit=1200)
    assert computed["centered"] == qmc.discrepancy(points, method="CD")
    assert computed["l2-star"] == pytest.approx(qmc.discrepancy(points, method="L2-star"),
                                                abs=1e-12)
    left = discrepancies(points, quadratic_limit=1199)
    assert set(left) == {"l2-star", "centered", "wrap-around", "mixture"}
    assert all(math.isnan(v) for v in left.values())
    assert quadratic_left_out(20, 3, 1199) == tuple(left) and quadratic_left_out(20, 3, 1200) == ()
    assert quadratic_left_out(10**6, 2) == () and quadratic_left_out(4096, 4) == ()
    assert 4097**2 * 4 > QUADRATIC_LIMIT >= 4096**2 * 4
    default = discrepancies(np.full((4097, 4), 0.5))        # left out: nothing is computed
    assert all(math.isnan(v) for v in default.values())
    note = left_out_note(4097, 4)
    assert "\n" not in note and "4097 points in 4D" in note and "QUADRATIC_LIMIT" in note
    assert left_out_note(4096, 4) is None and left_out_note(65536, 2) is None


def tiled_neighbours(points):
    """Delaunay neighbours on the whole 3 x 3 tiling (the form the margin replaced)."""
    n = len(points)
    shifts = np.array([(dx, dy) for dx in (0, -1, 1) for dy in (0, -1, 1)], dtype=np.float64)
    tiled = (points[None, :, :] + shifts[:, None, :]).reshape(-1, 2)
    indptr, indices = Delaunay(tiled).vertex_neighbor_vertices
    counts = indptr[1:n + 1] - indptr[:n]
    return np.repeat(np.arange(n), counts), tiled[indices[indptr[0]:indptr[n]]], counts


def bonds(owner, neighbours, counts):
    order = np.lexsort((neighbours[:, 1], neighbours[:, 0], owner))
    return owner[order], neighbours[order], counts


@pytest.mark.parametrize("points", [
    samplers.uniform(3, rng=1), samplers.uniform(40, rng=2), samplers.uniform(3000, rng=3),
    samplers.sobol_owen(2048, rng=4), samplers.get("poisson")(1024, rng=5),
    np.mod(0.3 + 0.05 * np.random.default_rng(6).standard_normal((2000, 2)), 1.0),   # a cluster
    np.stack([np.linspace(0.001, 0.999, 500), 0.2 * np.random.default_rng(7).random(500)], 1),
], ids=["3", "40", "3000", "sobol-owen", "poisson", "cluster", "strip"])
def test_torus_neighbours_from_a_margin_equal_the_whole_tiling(points):
    """Sparse or clustered sets need a wider margin (up to the whole tiling); the
    proof that the stars are the tiling's decides, so the bonds are the same."""
    ours, tiled = bonds(*_torus_delaunay_neighbours(points)), bonds(*tiled_neighbours(points))
    for a, b in zip(ours, tiled):
        np.testing.assert_array_equal(a, b)
