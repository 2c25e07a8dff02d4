"""Disk maps, padding with random pairing, and fair integers."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.stats import chisquare, pearsonr

import samplers


def concentric_inverse(d):
    """Independent oracle: Shirley and Chiu's inverse map, disk to square."""
    x, y = d[:, 0], d[:, 1]
    r = np.hypot(x, y)
    phi = np.arctan2(y, x)
    phi = np.where(phi < -np.pi / 4, phi + 2 * np.pi, phi)
    a = np.empty_like(r)
    b = np.empty_like(r)
    s1 = phi < np.pi / 4
    s2 = (phi >= np.pi / 4) & (phi < 3 * np.pi / 4)
    s3 = (phi >= 3 * np.pi / 4) & (phi < 5 * np.pi / 4)
    s4 = phi >= 5 * np.pi / 4
    a[s1], b[s1] = r[s1], phi[s1] * r[s1] / (np.pi / 4)
    a[s2], b[s2] = -(phi[s2] - np.pi / 2) * r[s2] / (np.pi / 4), r[s2]
    a[s3], b[s3] = -r[s3], -(phi[s3] - np.pi) * r[s3] / (np.pi / 4)
    a[s4], b[s4] = (phi[s4] - 3 * np.pi / 2) * r[s4] / (np.pi / 4), -r[s4]
    return np.stack([(a + 1) / 2, (b + 1) / 2], axis=1)


@pytest.mark.parametrize("method", ["polar", "concentric"])
def test_area_preserving_maps_make_r_squared_uniform(method):
    d = samplers.disk_map(samplers.uniform(200_000, rng=1), method)
    r2 = (d**2).sum(axis=1)
    assert r2.max() <= 1.0 + 1e-12
    counts = np.histogram(r2, bins=20, range=(0, 1))[0]
    assert chisquare(counts).pvalue > 1e-3
    angle = np.arctan2(d[:, 1], d[:, 0])
    assert chisquare(np.histogram(angle, bins=16, range=(-np.pi, np.pi))[0]).pvalue > 1e-3


def test_naive_map_is_not_area_preserving():
    d = samplers.naive_map(samplers.uniform(200_000, rng=1))
    counts = np.histogram((d**2).sum(axis=1), bins=20, range=(0, 1))[0]
    assert chisquare(counts).pvalue < 1e-12


@given(seed=st.integers(0, 2**32))
def test_concentric_map_inverts_on_the_interior(seed):
    u = 1e-6 + (1 - 2e-6) * samplers.uniform(500, rng=seed)
    d = samplers.concentric_map(u)
    assert np.all(np.hypot(d[:, 0], d[:, 1]) < 1.0)
    assert np.allclose(concentric_inverse(d), u, atol=1e-10)


@given(seed=st.integers(0, 2**32))
def test_polar_map_inverts_on_the_interior(seed):
    u = 1e-6 + (1 - 2e-6) * samplers.uniform(500, rng=seed)
    d = samplers.polar_map(u)
    back = np.stack([(d**2).sum(1), (np.arctan2(d[:, 1], d[:, 0]) / (2 * np.pi)) % 1.0], 1)
    assert np.allclose(back, u, atol=1e-10)


def test_concentric_known_points_and_bad_input():
    assert np.allclose(samplers.concentric_map([[1.0, 0.5], [0.5, 1.0], [0.5, 0.5]]),
                       [[1, 0], [0, 1], [0, 0]])
    with pytest.raises(ValueError, match="method must be one of"):
        samplers.disk_map([[0.5, 0.5]], "square")
    with pytest.raises(ValueError, match=r"points must have shape \(\.\.\., 2\)"):
        samplers.polar_map([0.1, 0.2, 0.3])


@given(n=st.sampled_from([4, 9, 16, 25, 12]), seed=st.integers(0, 2**32))
def test_groups_stay_stratified_after_shuffling(n, seed):
    p = samplers.stratified_groups(n, (2, 2, 1), rng=seed, batch=3)
    counts2 = samplers.balanced_factors(n, 2)
    for pattern in p:
        for group in (pattern[:, 0:2], pattern[:, 2:4]):
            cells = np.floor(group * counts2).astype(int)
            assert len({tuple(c) for c in cells}) == n
        assert np.array_equal(np.sort(np.floor(pattern[:, 4] * n)), np.arange(n))


def test_shuffled_pairing_is_uniform_and_identity_pairing_is_correlated():
    n = 4                                       # 2 x 2 jittered pixel and lens patterns
    shuffled = samplers.stratified_groups(n, (2, 2), rng=2, batch=20000)
    identity = samplers.stratified_groups(n, (2, 2), rng=2, batch=20000, pairing="identity")
    def cell(p): return (np.floor(p[..., 0] * 2) * 2 + np.floor(p[..., 1] * 2)).astype(int)
    joint = cell(shuffled[..., :2]) * 4 + cell(shuffled[..., 2:])
    counts = np.bincount(joint.ravel(), minlength=16)
    assert chisquare(counts).pvalue > 1e-3      # every (pixel cell, lens cell) pair alike
    pooled = shuffled.reshape(-1, 4)
    for i, j in [(0, 2), (0, 3), (1, 2), (1, 3)]:
        assert abs(pearsonr(pooled[:, i], pooled[:, j])[0]) < 4 / math.sqrt(len(pooled))
    same = identity.reshape(-1, 4)
    assert pearsonr(same[:, 0], same[:, 2])[0] > 0.5


def test_groups_accept_one_sampler_per_group_and_validate():
    p = samplers.stratified_groups(16, (2, 2, 1), sampler=["multijitter", "sobol", "jittered"],
                                   rng=0)
    assert p.shape == (16, 5)
    with pytest.raises(ValueError, match=r"one per group \(3\), got 2"):
        samplers.stratified_groups(16, (2, 2, 1), sampler=["jittered", "sobol"])
    with pytest.raises(ValueError, match="pairing must be one of"):
        samplers.stratified_groups(16, (2, 2), pairing="random")
    with pytest.raises(ValueError, match="dim must be one of 2 for sampler 'nqueens'"):
        samplers.stratified_groups(16, (2, 1), sampler="nqueens")


def test_modulo_reduction_of_few_bits_is_biased_and_fair_integers_are_not():
    counts = samplers.modulo_counts(192, 8)       # 256 words onto 192 residues
    assert counts[:64].tolist() == [2] * 64 and counts[64:].tolist() == [1] * 128
    raw = np.random.default_rng(0).integers(0, 256, size=192_000)
    assert chisquare(np.bincount(raw % 192, minlength=192)).pvalue < 1e-12
    fair = samplers.fair_integers(192, 192_000, rng=0)
    assert fair.min() >= 0 and fair.max() < 192
    assert chisquare(np.bincount(fair, minlength=192)).pvalue > 1e-3
    with pytest.raises(ValueError, match="m must be an integer >= 1, got 0"):
        samplers.fair_integers(0)
