"""The scrambled Faure sequence against truths written from its definition (Faure 1982):
the unscrambled points from binomial coefficients, base 2 in 2D as scipy's unscrambled
Sobol, the (0, m, s)-net property of every scrambled block counted box by box, and
each point uniform over patterns. The compiled pattern, the engines and windows are
held by tests/samplers/test_patterns_arrays.py with the other array samplers."""

from __future__ import annotations

import itertools
from math import comb

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.stats import kstest, qmc

import samplers
from samplers.families.faure import unscrambled

PRIMES = [2, 3, 5, 7, 11, 13]


def base_of(dim):
    return next(p for p in PRIMES + [17, 19, 23] if p >= max(dim, 2))


def faure_point(i, j, base, m):
    """Coordinate j of Faure's point i from the definition: digits y_r = sum_c
    binomial(c, r) j^(c - r) a_c mod b of i's digits a_c, then sum y_r b^-(r+1)."""
    a = [(i // base ** c) % base for c in range(m)]
    y = [sum(comb(c, r) * j ** (c - r) * a[c] for c in range(r, m)) % base for r in range(m)]
    return sum(y[r] * float(base) ** -(r + 1) for r in range(m))


@pytest.mark.parametrize("dim", [1, 2, 3, 4, 5, 6, 7])
def test_the_unscrambled_points_are_faures_from_binomial_coefficients(dim):
    base = base_of(dim)
    n = base ** 3 + 2                                 # past a net, into the next digit
    m = 4
    expected = np.array([[faure_point(i, j, base, m) for j in range(dim)] for i in range(n)])
    assert np.allclose(unscrambled(n, dim), expected, rtol=0, atol=1e-15)


def test_in_2d_the_unscrambled_points_are_scipys_unscrambled_sobol_block_by_block():
    # scipy walks the sequence in Gray-code order, which permutes the aligned blocks of
    # 2^k points among themselves: the same blocks, each the same set
    points = unscrambled(256, 2)
    sobol = qmc.Sobol(2, scramble=False).random(256)
    for size in (2, 8, 32, 256):
        def blocks(p):
            return {frozenset(map(tuple, p[s:s + size])) for s in range(0, 256, size)}
        assert blocks(points) == blocks(sobol)


def elementary_intervals_hold_one_point(points, base, m):
    """Every elementary interval of volume b^-m (each shape k_1 + ... + k_s = m) holds
    exactly one of the b^m points."""
    dim = points.shape[1]
    for shape in itertools.product(range(m + 1), repeat=dim):
        if sum(shape) != m:
            continue
        cells = np.zeros(len(points), dtype=np.int64)
        for j, k in enumerate(shape):
            cells = cells * base ** k + np.floor(points[:, j] * base ** k).astype(np.int64)
        if len(np.unique(cells)) != len(points):
            return False
    return True


@settings(max_examples=25, deadline=None)
@given(dim=st.integers(1, 5), seed=st.integers(0, 2 ** 32 - 1), data=st.data())
def test_every_scrambled_block_of_b_to_the_m_points_is_a_0_m_s_net(dim, seed, data):
    base = base_of(dim)
    m = data.draw(st.integers(1, 3 if base <= 3 else 2))
    blocks = data.draw(st.integers(1, 3))
    points = samplers.faure(blocks * base ** m, dim, rng=seed)
    for b in range(blocks):
        block = points[b * base ** m:(b + 1) * base ** m]
        assert elementary_intervals_hold_one_point(block, base, m)


def test_the_net_property_is_not_the_counting_test_passing_anything():
    points = samplers.uniform(27, 3, rng=0)
    assert not elementary_intervals_hold_one_point(points, 3, 3)


@pytest.mark.parametrize("dim", [2, 3, 5])
def test_each_point_is_uniform_over_patterns(dim):
    # a digital shift in base b, and Matousek's scramble under the index's digits,
    # make every point uniform in [0, 1)^dim: one KS test a coordinate of three points
    points = samplers.faure(10, dim, rng=1, batch=4000)
    pvalues = [kstest(points[:, i, j], "uniform").pvalue for i in (0, 3, 9) for j in range(dim)]
    assert min(pvalues) > 1e-4 / len(pvalues)
    # and distinct patterns are independent draws, not one pattern repeated
    assert not np.array_equal(points[0], points[1])


def test_the_deep_digits_are_scrambled_not_only_shifted():
    # below the index's digits a shift alone would give every point of a pattern the
    # same offset inside its elementary interval; the scramble's rows there differ
    points = samplers.faure(9, 2, rng=2)                     # base 2, 4 index digits
    offsets = (points * 16) % 1.0
    assert len(np.unique(offsets[:, 0])) > 1


def test_bad_dimensions_are_refused_by_name():
    with pytest.raises(ValueError, match="dim must be an integer from 1 to 50 for sampler 'faure'"):
        samplers.faure(4, 51)
    assert samplers.faure(3, 50, rng=0).shape == (3, 50)


@pytest.mark.slow
def test_seeded_patterns_repeat_and_the_form_checks():
    assert np.array_equal(samplers.faure(25, 5, rng=7, batch=3),
                          samplers.faure(25, 5, rng=7, batch=3))
    samplers.check_form("faure")
