"""samplers.poisson: samplab's compiled Bridson sampler, with scipy's PoissonDisk as the
independent oracle of what a saturated Poisson-disk set is (no timing here: see
benchmarks/samplers.py)."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial import cKDTree
from scipy.spatial.distance import pdist
from scipy.stats import qmc

import samplers
from samplers.families.poisson import (poisson_build, poisson_draws, saturated, start_radius,
                               thin_reference)
from samplers.families.poisson_kernel import thin

sizes = st.integers(1, 400)
dims = st.integers(1, 3)
seeds = st.integers(0, 2**63)


def min_distance(points):
    return pdist(points).min() if len(points) > 1 else np.inf


def rows(points):
    """The points as a set: rows in lexicographic order, for byte comparisons."""
    return points[np.lexsort(points.T[::-1])]


@given(n=sizes, dim=dims, seed=seeds)
def test_exactly_n_points_in_the_unit_cube_same_seed_same_bytes(n, dim, seed):
    points = samplers.poisson(n, dim, rng=seed)
    assert points.shape == (n, dim) and points.dtype == np.float64
    assert points.min() >= 0.0 and points.max() < 1.0
    assert points.tobytes() == samplers.poisson(n, dim, rng=np.random.SeedSequence(seed)).tobytes()
    assert points.tobytes() == samplers.poisson(n, dim, rng=np.random.default_rng(seed)).tobytes()
    if n > 1:
        assert not np.array_equal(points, samplers.poisson(n, dim, rng=seed + 1))


@given(n=sizes, dim=dims, seed=seeds)
def test_the_points_are_the_reference_thinning_of_a_set_saturated_at_the_radius(n, dim, seed):
    """Every pair of the saturated set, and so of the n points, is at least the radius
    actually used apart; the n points are what the numpy/cKDTree thinning keeps."""
    full, radius = saturated(n, dim, rng=seed)
    assert len(full) >= n and radius <= start_radius(n, dim)
    assert min_distance(full) >= radius
    points = samplers.poisson(n, dim, rng=seed)
    assert min_distance(points) >= radius
    kept = thin_reference(full, n)
    for gridded in (True, False):
        assert thin(full, n, radius, gridded).tobytes() == kept.tobytes()
    assert rows(points).tobytes() == rows(kept).tobytes()


@given(n=st.integers(1, 120), dim=st.integers(1, 4), seed=seeds)
def test_grid_and_comparisons_with_every_point_give_the_same_bytes(n, dim, seed):
    draws = poisson_draws(np.random.default_rng(seed), 2, n, dim)
    every = poisson_build(draws, n, dim, mode=0)
    assert poisson_build(draws, n, dim, mode=1).tobytes() == every.tobytes()
    assert poisson_build(draws, n, dim).tobytes() == every.tobytes()


@given(n=sizes, dim=dims, seed=seeds)
def test_a_batch_is_independent_patterns_one_seed_each(n, dim, seed):
    gen = np.random.default_rng(seed)
    batch = samplers.poisson(n, dim, rng=gen, batch=3)
    assert batch.shape == (3, n, dim)
    # the generator gave exactly one 64-bit seed per pattern, and each pattern is made
    # from its own seed alone
    draws = poisson_draws(np.random.default_rng(seed), 3, n, dim)
    after = np.random.default_rng(seed)
    after.integers(0, 2**64, size=3, dtype=np.uint64)
    assert gen.bit_generator.state == after.bit_generator.state
    for i in range(3):
        assert batch[i].tobytes() == poisson_build(draws[i:i + 1], n, dim)[0].tobytes()
    assert batch[0].tobytes() == samplers.poisson(n, dim, rng=seed).tobytes()
    if n > 1:
        assert not np.array_equal(batch[0], batch[1]) and not np.array_equal(batch[1], batch[2])


def uncovered(points, radius, probes):
    """The fraction of ``probes`` farther than ``radius`` from every point."""
    return float(np.mean(cKDTree(points).query(probes)[0] > radius))


def probe_grid(dim, side):
    centres = (np.arange(side) + 0.5) / side
    return np.stack(np.meshgrid(*[centres] * dim, indexing="ij"), -1).reshape(-1, dim)


ORACLE_SEEDS = range(6)


@pytest.mark.parametrize("dim,n,side", [(1, 64, 4096), (2, 64, 160), (3, 48, 32)])
def test_saturation_matches_scipys_fill_space_at_the_same_radius(dim, n, side):
    """scipy.stats.qmc.PoissonDisk.fill_space at the same radius is the oracle: both sets
    keep every pair at least r apart, both leave almost none of the cube farther than r
    from every point (ours no more than scipy's), and ours holds as many points.

    Bridson retires an active point after k = 30 failures in a row; scipy visits each
    point once with k candidates from the whole ball of radius 2r (1 / 2**d of them
    inside r, wasted), so ours saturates a little further: 3 % more points in 2D, 5 %
    in 3D at large n, as scipy with 60 candidates. Its mean count must lie between the
    smallest of scipy's with 30 candidates and the largest with 60."""
    radius = start_radius(n, dim)
    probes = probe_grid(dim, side)
    ours = [saturated(n, dim, rng=seed, radius=radius)[0] for seed in ORACLE_SEEDS]
    scipys = [qmc.PoissonDisk(dim, radius=radius, rng=seed).fill_space() for seed in ORACLE_SEEDS]
    denser = [qmc.PoissonDisk(dim, radius=radius, ncandidates=60, rng=seed).fill_space()
              for seed in ORACLE_SEEDS]
    for points in ours:
        assert min_distance(points) >= radius and points.min() >= 0.0 and points.max() < 1.0
    for points in scipys:
        assert min_distance(points) >= radius * (1 - 1e-6)       # scipy's grid is float32
    holes = np.mean([uncovered(p, radius, probes) for p in ours])
    scipy_holes = np.mean([uncovered(p, radius, probes) for p in scipys])
    assert holes < 0.03 and scipy_holes < 0.03
    assert holes <= scipy_holes + 0.002
    counts = np.mean([len(p) for p in ours])
    assert min(len(p) for p in scipys) <= counts <= max(len(p) for p in denser)


@pytest.mark.parametrize("dim", [4, 5, 6])
def test_higher_dimensions_keep_the_radius_and_fill_the_cube(dim):
    """From 4D on the neighbours are found by comparisons with every point, and from 5D
    the candidates by a Box-Muller direction; scipy's holes at 4D bound ours."""
    n = 32
    radius = start_radius(n, dim)
    probes = np.random.default_rng(0).random((20000, dim))
    ours = [saturated(n, dim, rng=seed, radius=radius)[0] for seed in range(4)]
    for points in ours:
        assert min_distance(points) >= radius and points.min() >= 0.0 and points.max() < 1.0
    holes = np.mean([uncovered(p, radius, probes) for p in ours])
    assert holes < 0.15
    if dim == 4:
        scipys = [qmc.PoissonDisk(dim, radius=radius, rng=seed).fill_space() for seed in range(4)]
        assert holes <= np.mean([uncovered(p, radius, probes) for p in scipys]) + 0.005
    for seed in range(3):
        points = samplers.poisson(n, dim, rng=seed)
        assert points.shape == (n, dim) and min_distance(points) >= saturated(n, dim, rng=seed)[1]


def test_validation_and_registry_entry():
    with pytest.raises(ValueError, match="n must be an integer >= 1"):
        samplers.poisson(0)
    with pytest.raises(ValueError, match="dim must be an integer >= 1"):
        samplers.poisson(4, 0)
    with pytest.raises(ValueError, match="batch must be"):
        samplers.poisson(4, batch=0)
    with pytest.raises(TypeError, match="rng must be None"):
        samplers.poisson(4, rng="seed")
    info = samplers.info("poisson")
    assert info.function is samplers.poisson and not info.unbiased
