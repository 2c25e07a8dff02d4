"""Permutations from one integer code (up to 20 elements): a bijection from [0, k!),
hence uniform; the compiled decoder equals numpy's."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from samplers import kernels
from samplers._permutations import (CODED_MAX, permutation_draws, permutations_from_draws,
                                    random_permutations)


@pytest.mark.slow
@pytest.mark.parametrize("k", range(1, 10))
def test_codes_are_a_bijection_onto_all_permutations(k):
    """Exhaustively, through the table (k <= 8) and the division loop (k = 9)."""
    perms = permutations_from_draws(np.arange(math.factorial(k), dtype=np.uint64), k)
    assert len({tuple(p) for p in perms.tolist()}) == math.factorial(k)
    assert np.array_equal(np.sort(perms, axis=1), np.tile(np.arange(k), (len(perms), 1)))


def test_the_table_is_the_compiled_loop_for_every_code():
    """The table (numpy's division loop, used up to 8 elements) against the separately
    written compiled decoder, on every code: the table was built from the former, so
    only the latter can catch it."""
    from samplers._permutations import _table

    for k in range(1, 9):
        codes = np.arange(math.factorial(k), dtype=np.uint64)
        assert np.array_equal(_table(k), kernels.coded_permutations(codes, k))


def test_drawn_permutations_are_uniform():
    """Chi-square of 48,000 permutations of 4 over the 24 possible ones, and the
    position of each element over 20,000 permutations of 16 (stays uniform where a
    biased decoder would favour early positions)."""
    from scipy.stats import chisquare

    gen = np.random.default_rng(3)
    four = random_permutations(gen, (48_000,), 4)
    index = {p: i for i, p in enumerate(itertools.permutations(range(4)))}
    counts = np.bincount([index[tuple(p)] for p in four.tolist()], minlength=24)
    assert chisquare(counts).pvalue > 1e-3
    sixteen = random_permutations(gen, (20_000,), 16)
    for element in (0, 7, 15):
        position = np.argmax(sixteen == element, axis=1)
        assert chisquare(np.bincount(position, minlength=16)).pvalue > 1e-4


@given(k=st.integers(1, CODED_MAX), seed=st.integers(0, 2**32), rows=st.integers(1, 40))
def test_compiled_decoder_equals_numpy(k, seed, rows):
    codes = permutation_draws(np.random.default_rng(seed), (rows,), k)
    expected = permutations_from_draws(codes, k)
    assert np.array_equal(kernels.coded_permutations(codes, k), expected)
    assert np.array_equal(np.sort(expected, axis=1), np.tile(np.arange(k), (rows, 1)))


def test_longer_permutations_come_from_numpy():
    gen = np.random.default_rng(1)
    perms = random_permutations(gen, (3, 2), 25)
    assert perms.shape == (3, 2, 25)
    assert np.array_equal(np.sort(perms, axis=-1), np.broadcast_to(np.arange(25), (3, 2, 25)))


@given(n=st.integers(1, 40), count=st.integers(1, 20), seed=st.integers(0, 2**32))
def test_random_orders_compiled_or_not_are_the_same_permutations(n, count, seed):
    import samplers

    a = samplers.random_orders(np.random.default_rng(seed), count, n)
    b = samplers.random_orders(np.random.default_rng(seed), count, n, compiled=True)
    assert np.array_equal(a, b) and a.shape == (count, n)
