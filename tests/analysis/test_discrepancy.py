"""The exact 2D star discrepancy against brute force, closed forms and published values;
the L2-star discrepancy against scipy's pairwise sum."""

import itertools
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.stats import qmc

import samplers
from analysis.discrepancy import (discrepancies, l2_discrepancy, l2_star_discrepancy,
                                  star_discrepancy_2d)


def brute_star(points):
    """Every anchored box with corners at coordinates, 1, and just past them."""
    n = len(points)
    eps = 1e-9
    xs = sorted({*points[:, 0], *(points[:, 0] + eps), 1.0})
    ys = sorted({*points[:, 1], *(points[:, 1] + eps), 1.0})
    best = 0.0
    for a, b in itertools.product(xs, ys):
        a, b = min(a, 1.0), min(b, 1.0)
        inside = np.sum((points[:, 0] < a) & (points[:, 1] < b))
        best = max(best, abs(inside / n - a * b))
    return best


@given(n=st.integers(1, 9), seed=st.integers(0, 2**32))
def test_star_discrepancy_against_brute_force(n, seed):
    pts = samplers.uniform(n, rng=seed)
    assert star_discrepancy_2d(pts) == pytest.approx(brute_star(pts), abs=1e-8)


# coordinates on a coarse grid, 0 and 1 included: ties in x, in y and whole repeats
grid_points = st.integers(1, 12).flatmap(lambda n: st.lists(
    st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=n, max_size=n)).map(
    lambda pts: np.asarray(pts, dtype=np.float64) / 4.0)


@given(pts=grid_points)
def test_star_discrepancy_with_ties_and_edges_against_brute_force(pts):
    assert star_discrepancy_2d(pts) == pytest.approx(brute_star(pts), abs=1e-8)


def _unscrambled(engine, stop):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # scipy warns of unbalanced Sobol sizes
        return np.round(engine(2, scramble=False).random(stop)[1:stop], 6)


@pytest.mark.parametrize("engine, stop, expected", [
    (qmc.Sobol, 101, 0.0398437), (qmc.Sobol, 201, 0.0218133),
    (qmc.Halton, 101, 0.0502399), (qmc.Halton, 201, 0.0241287)])
def test_star_discrepancy_matches_wahlstroms_dem_test_data(engine, stop, expected):
    """Points 2..stop of the unscrambled sequences, rounded to 6 decimals, as in
    Wahlstr\u00f6m's test data for the Dobkin-Eppstein-Mitchell algorithm."""
    assert round(star_discrepancy_2d(_unscrambled(engine, stop)), 7) == expected


def test_star_discrepancy_memory_is_linear():
    """16,384 points raise a fresh process's peak resident memory by under 50 MB over
    64 points (which import and compile everything); the rank-grid form took 10.6 GB."""
    script = ("import resource, numpy as np\n"
              "from analysis.discrepancy import star_discrepancy_2d\n"
              "peak = lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
              "star_discrepancy_2d(np.random.default_rng(1).random((64, 2)))\n"
              "before = peak()\n"
              "star_discrepancy_2d(np.random.default_rng(1).random((16384, 2)))\n"
              "print(peak() - before)\n")
    grown_kb = int(subprocess.run([sys.executable, "-c", script], check=True,
                                  capture_output=True, text=True).stdout)
    assert grown_kb < 50_000


@given(n=st.integers(1, 60), d=st.integers(1, 3), seed=st.integers(0, 2**32),
       levels=st.sampled_from([0, 3, 8]))
def test_l2_star_equals_scipys_pairwise_sum(n, d, seed, levels):
    """The sorted and Fenwick forms against scipy's O(n^2) sum, ties included
    (``levels`` > 0 puts the coordinates on a grid of that many steps, 0 and 1 in)."""
    pts = np.random.default_rng(seed).random((n, d))
    if levels:
        pts = np.round(pts * levels) / levels
    assert l2_star_discrepancy(pts) == pytest.approx(
        qmc.discrepancy(pts, method="L2-star"), abs=1e-12)


def hammersley(m):
    n = 2**m
    i = np.arange(n)
    y = np.zeros(n)
    for bit in range(m):
        y += ((i >> bit) & 1) / 2.0 ** (bit + 1)
    return np.stack([i / n, y], axis=1)


def test_hammersley_star_discrepancy_has_de_clercks_closed_form():
    """N D* = m/3 + 13/9 - (-1)^m 4 / (9 2^m) for m >= 2 (De Clerck 1986, as quoted
    by Kritzer 2006); m = 0 and 1 worked by hand: 1 and 3/4."""
    assert star_discrepancy_2d(hammersley(0)) == 1.0
    assert star_discrepancy_2d(hammersley(1)) == 0.75
    for m in range(2, 11):
        n = 2**m
        expected = (m / 3 + 13 / 9 - (-1) ** m * 4 / (9 * n)) / n
        assert star_discrepancy_2d(hammersley(m)) == pytest.approx(expected, rel=1e-12)


def test_l2_family_wraps_scipy_and_rejects_bad_input():
    pts = samplers.sobol(64, rng=0)
    # the O(n log n) sum (exact to ~1e-20 here) against scipy's O(n^2) one (its rounding drift)
    assert l2_discrepancy(pts, "centered") == pytest.approx(qmc.discrepancy(pts, method="CD"), rel=1e-10)
    assert l2_discrepancy(pts, "l2-star") == pytest.approx(
        qmc.discrepancy(pts, method="L2-star"), abs=1e-12)
    assert set(discrepancies(pts)) == {"l2-star", "centered", "wrap-around", "mixture", "star"}
    with pytest.raises(ValueError, match="method must be one of"):
        l2_discrepancy(pts, "CD")
    with pytest.raises(ValueError, match="unit cube"):
        star_discrepancy_2d([[1.5, 0.2]])


def test_stratified_patterns_have_lower_star_discrepancy_than_uniform():
    def mean_star(name):
        return np.mean([star_discrepancy_2d(p) for p in samplers.get(name)(64, rng=1, batch=40)])
    uniform = mean_star("uniform")
    assert mean_star("jittered") < 0.8 * uniform and mean_star("sobol") < 0.5 * uniform
