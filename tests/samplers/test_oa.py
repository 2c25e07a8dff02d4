"""Orthogonal array sampling: Bose's arrays, the OA property in every pair of
dimensions, the Latin property of the multi-jittered variant, the field arithmetic,
and the sizes the sampler refuses."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import samplers
from raytrace import load_scene, render
from samplers.families.galois import field_tables, prime_power

# s: primes, powers of two and an odd prime power (9 = 3^2, 27 = 3^3, 25 = 5^2)
LEVELS = [2, 3, 4, 5, 7, 8, 9, 11, 16, 25, 27]


@pytest.mark.parametrize("q", LEVELS)
def test_field_tables_satisfy_the_field_axioms(q):
    add, mul = field_tables(q)
    e = np.arange(q)
    assert np.array_equal(add[0], e) and np.array_equal(mul[1], e) and not mul[0].any()
    assert np.array_equal(add, add.T) and np.array_equal(mul, mul.T)
    # every row of + a permutation (inverses), every nonzero row of x a permutation
    assert all(np.array_equal(np.sort(add[a]), e) for a in e)
    assert all(np.array_equal(np.sort(mul[a, 1:]), e[1:]) for a in e[1:])
    a, b, c = np.meshgrid(e, e, e, indexing="ij")
    assert np.array_equal(add[add[a, b], c], add[a, add[b, c]])
    assert np.array_equal(mul[mul[a, b], c], mul[a, mul[b, c]])
    assert np.array_equal(mul[a, add[b, c]], add[mul[a, b], mul[a, c]])


def test_prime_power_factors():
    assert [q for q in range(1, 30) if prime_power(q)] == [
        2, 3, 4, 5, 7, 8, 9, 11, 13, 16, 17, 19, 23, 25, 27, 29]
    assert prime_power(27) == (3, 3) and prime_power(12) is None


@pytest.mark.parametrize("s", LEVELS)
def test_bose_array_has_strength_two_in_every_pair_of_columns(s):
    array = samplers.bose_array(s, s + 1)
    assert array.shape == (s * s, s + 1)
    for j, k in itertools.combinations(range(s + 1), 2):
        pairs = np.unique(array[:, j] * s + array[:, k])
        assert len(pairs) == s * s, (j, k)


def _check_oa_points(points, s, latin):
    """Counted directly from the coordinates: one point per s x s cell of every pair
    of dimensions, and (latin) one per 1/n interval of every dimension."""
    n, dim = points.shape
    cells = np.floor(points * s).astype(int)
    for j, k in itertools.combinations(range(dim), 2):
        counts = np.bincount(cells[:, j] * s + cells[:, k], minlength=s * s)
        assert np.all(counts == 1), (j, k)
    if latin:
        fine = np.floor(points * n).astype(int)
        for j in range(dim):
            assert np.array_equal(np.sort(fine[:, j]), np.arange(n)), j


@settings(max_examples=60, deadline=None)
@given(s=st.sampled_from(LEVELS[:9]), dim=st.integers(1, 12), seed=st.integers(0, 2**32),
       variant=st.sampled_from(["multi-jittered", "jittered"]))
def test_every_pair_of_dimensions_is_jittered_and_mj_is_latin(s, dim, seed, variant):
    dim = min(dim, s + 1)
    batch = samplers.oa(s * s, dim, rng=seed, batch=3, variant=variant)
    assert batch.shape == (3, s * s, dim) and batch.min() >= 0.0 and batch.max() < 1.0
    for points in batch:
        _check_oa_points(points, s, latin=variant == "multi-jittered")
    assert not np.array_equal(batch[0], batch[1])


def test_levels_are_randomised_so_each_point_is_uniform():
    """The first run's position over many seeds covers the square evenly (a fixed
    array with only jitter would keep it in one cell)."""
    from scipy.stats import chisquare

    first = samplers.oa(25, 3, rng=4, batch=5000)[:, 0, :2]
    cells = np.floor(first * 5).astype(int)
    counts = np.bincount(cells[:, 0] * 5 + cells[:, 1], minlength=25)
    assert chisquare(counts).pvalue > 1e-3


@pytest.mark.parametrize("n", [2, 3, 12, 36, 100, 144])
def test_other_sizes_are_refused_with_the_valid_ones(n):
    with pytest.raises(ValueError, match=rf"square of a prime power for sampler 'oa' \(4, 9, 16, 25.*got {n}"):
        samplers.oa(n)
    assert not samplers.info("oa").accepts(n)


def test_too_many_dimensions_and_a_bad_variant_are_refused():
    with pytest.raises(ValueError, match=r"dim must be <= s \+ 1 = 3 for sampler 'oa' with n = 4"):
        samplers.oa(4, 4)
    with pytest.raises(ValueError, match="variant must be one of"):
        samplers.oa(9, variant="cmj")
    assert samplers.oa(1, 7, rng=0).shape == (1, 7)


@pytest.mark.parametrize("strategy", ["shuffled", "joint"])
@pytest.mark.parametrize("sampler", ["oa", "oa-jittered"])
def test_oa_renders_the_same_on_both_engines(sampler, strategy):
    scene = load_scene("rect-defocus")
    import dataclasses
    scene = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(24, 16)))
    a = render(scene, sampler, 25, strategy=strategy, rng=3, engine="numpy")
    b = render(scene, sampler, 25, strategy=strategy, rng=3, engine="numba")
    assert np.max(np.abs(a - b)) <= 1e-12


def test_joint_oa_beats_padded_jittered_on_a_defocused_edge():
    """Stratifying the 4D pixel-lens pattern in every 2D projection (pixel-lens pairs
    included, which padding leaves random) lowers the error of a defocused scene
    against its exact reference (rect-defocus, 25 spp: 0.0046 against 0.0082)."""
    import dataclasses

    from raytrace import reference
    scene = load_scene("rect-defocus")
    scene = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(32, 24)))
    ref = reference(scene).image

    def rmse(sampler, strategy):
        return np.mean([np.sqrt(np.mean((render(scene, sampler, 25, strategy=strategy, rng=r) - ref) ** 2))
                        for r in range(4)])
    assert rmse("oa", "joint") < 0.8 * rmse("jittered", "shuffled")
