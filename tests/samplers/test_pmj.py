"""pmj02: the net property of every prefix, uniform points, padding, and the rate."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import stats

import samplers
from analysis.convergence import convergence
from samplers.families.pmj import _sibling_xors, _sobol_first_two
from samplers.families.qmc import _sobol_direction_numbers

from test_samplers_strata import elementary_intervals_ok


def test_closed_form_direction_numbers_are_scipys():
    assert np.array_equal(_sobol_first_two(20), _sobol_direction_numbers(2, 20).astype(np.int64))


def test_sibling_offsets_pair_strata_of_the_unscrambled_sequence():
    """Brute force: in unscrambled Sobol, point 2**k + i shares the first k digits of
    dimension d with point i ^ xors[d, k] and differs in digit k + 1."""
    direction = _sobol_first_two(12)
    index = np.arange(2**12)
    bits = (index[:, None] >> np.arange(12)) & 1
    x = np.bitwise_xor.reduce(np.where(bits[:, None, :] == 1, direction[None], 0), axis=2)
    xors = _sibling_xors()
    for k in range(12):
        i = np.arange(2**k)
        for d in range(2):
            a, b = x[2**k + i, d] >> (31 - k), x[i ^ xors[d, k], d] >> (31 - k)
            assert np.array_equal(a ^ b, np.ones_like(a))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_power_of_two_prefix_is_a_net_for_every_interval_shape(seed):
    for pattern in samplers.pmj02(2**12, rng=seed, batch=4):
        for k in range(13):
            assert elementary_intervals_ok(pattern[: 2**k], k), k


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 3000), seed=st.integers(0, 2**32 - 1))
def test_any_count_is_a_prefix_whose_power_of_two_parts_are_nets(n, seed):
    p = samplers.pmj02(n, rng=seed)
    assert p.shape == (n, 2) and p.min() >= 0 and p.max() < 1
    for k in range(n.bit_length()):
        assert elementary_intervals_ok(p[: 2**k], k)


def test_shorter_sequences_are_prefixes_of_longer_ones():
    assert np.array_equal(samplers.pmj02(1000, rng=7)[:512], samplers.pmj02(1024, rng=7)[:512])


def test_every_point_is_uniformly_distributed():
    """Unbiased estimates need each point uniform on the square, not just the set."""
    p = samplers.pmj02(16, rng=3, batch=4000)
    for i in (0, 1, 5, 15):
        for d in range(2):
            assert stats.kstest(p[:, i, d], "uniform").pvalue > 1e-3, (i, d)


def test_smooth_integrand_rate_matches_owen_scrambled_sobol():
    """The construction is an Owen scramble of a (0, 2)-sequence: RMSE slope near -1.5
    on the Gaussian, like sobol-owen and far below jittered's -1."""
    result = convergence("gaussian", ["pmj02", "jittered"], [2**k for k in range(4, 13)],
                         200, rng=2)
    pmj = result["samplers"]["pmj02"]
    assert -1.7 < pmj["slope"] < -1.25
    assert pmj["slope_ci"][1] < result["samplers"]["jittered"]["slope_ci"][0]


def test_padding_with_pmj02_groups_keeps_each_group_stratified_and_independent():
    n = 256
    p = samplers.stratified_groups(n, (2, 2, 2, 1), sampler=["pmj02", "pmj02", "sobol-owen", "jittered"],
                                   rng=4, batch=64)
    assert p.shape == (64, n, 7)
    for pattern in p:
        for g in (0, 2, 4):
            assert elementary_intervals_ok(pattern[:, g:g + 2], 8)
        assert np.array_equal(np.sort((pattern[:, 6] * n).astype(int)), np.arange(n))
    # the random pairing leaves no correlation between the groups' first coordinates
    r = np.corrcoef(p[..., 0].ravel(), p[..., 2].ravel())[0, 1]
    assert abs(r) < 4 / np.sqrt(p[..., 0].size)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="dim must be one of 2 for sampler 'pmj02', got 3"):
        samplers.pmj02(4, 3)
    with pytest.raises(ValueError, match="n must be <= 2\\*\\*32"):
        samplers.pmj02(2**32 + 1)
    with pytest.raises(TypeError, match="n must be an integer"):
        samplers.pmj02(4.0)
