"""Shape, range, seeding and validation, shared by every registered sampler."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import samplers

FAST = [name for name in samplers.names() if name != "poisson"]


def valid_n(name, n):
    return samplers.info(name).accepts(n)


@pytest.mark.parametrize("name", samplers.names())
def test_shape_dtype_range_and_batch(name):
    info = samplers.info(name)
    fn, dim = info.function, info.default_dim
    one = fn(16, dim, rng=1)
    many = fn(16, dim, rng=1, batch=3)
    assert one.shape == (16, dim) and many.shape == (3, 16, dim)
    for points in (one, many):
        assert points.dtype == np.float64
        assert points.min() >= 0.0 and points.max() < 1.0


@pytest.mark.parametrize("name", FAST)
@given(n=st.integers(1, 200), seed=st.integers(0, 2**63))
def test_same_seed_same_bytes_other_seed_other_points(name, n, seed):
    if not valid_n(name, n) or (name == "nqueens" and n > 40):
        return
    fn, dim = samplers.get(name), samplers.info(name).default_dim
    a = fn(n, dim, rng=seed, batch=2)
    assert a.tobytes() == fn(n, dim, rng=np.random.SeedSequence(seed), batch=2).tobytes()
    assert a.tobytes() == fn(n, dim, rng=np.random.default_rng(seed), batch=2).tobytes()
    assert not np.array_equal(a, fn(n, dim, rng=seed + 1, batch=2))
    assert a.min() >= 0.0 and a.max() < 1.0
    # Patterns inside one batch are independent draws, not copies.
    assert not np.array_equal(a[0], a[1])


@pytest.mark.parametrize("name", samplers.names())
@pytest.mark.parametrize("bad", [0, -3])
def test_bad_n_raises_value_error_naming_n(name, bad):
    with pytest.raises(ValueError, match=r"n must be an integer >= 1, got -?\d"):
        samplers.get(name)(bad)


@pytest.mark.parametrize("name", samplers.names())
@pytest.mark.parametrize("bad", [2.5, "16", True, None])
def test_non_integer_n_raises_type_error(name, bad):
    with pytest.raises(TypeError, match="n must be an integer"):
        samplers.get(name)(bad)


@pytest.mark.parametrize("name", samplers.names())
def test_bad_dim_and_batch(name):
    fn = samplers.get(name)
    with pytest.raises(ValueError, match="dim must be"):
        fn(4, 0)
    with pytest.raises(ValueError, match="batch must be"):
        fn(4, samplers.info(name).default_dim, batch=0)


@pytest.mark.parametrize("name", ["nqueens", "multijitter", "cmj"])
def test_two_dimensional_only_samplers_name_the_valid_dim(name):
    with pytest.raises(ValueError, match=rf"dim must be one of 2 for sampler '{name}', got 3"):
        samplers.get(name)(16, 3)


def test_nqueens_two_and_three_have_no_solution():
    for n in (2, 3):
        with pytest.raises(ValueError, match="n must be 1 or >= 4 for sampler 'nqueens'"):
            samplers.nqueens(n)


def test_bad_rng_is_a_type_error_naming_rng():
    with pytest.raises(TypeError, match="rng must be None"):
        samplers.uniform(4, rng="seed")


def test_registry_lists_cli_names_and_rejects_unknown():
    assert samplers.names()[:3] == ["uniform", "jittered", "nrooks"]
    assert set(samplers.names()) >= {"nqueens", "multijitter", "cmj", "grid4d", "sobol",
                                     "halton", "poisson"}
    with pytest.raises(ValueError, match="unknown sampler 'bogus'; valid names: uniform"):
        samplers.get("bogus")


def test_register_a_plugin_and_refuse_duplicates():
    def centre(n, dim=2, *, rng=None, batch=None):
        return np.full((n, dim) if batch is None else (batch, n, dim), 0.5)

    samplers.register("test-centre", centre, summary="centre")
    try:
        assert samplers.get("test-centre")(3).shape == (3, 2)
        with pytest.raises(ValueError, match="already registered"):
            samplers.register("test-centre", centre)
    finally:
        samplers.unregister("test-centre")
    assert "test-centre" not in samplers.names()


@pytest.mark.parametrize("name", [n for n in FAST if samplers.info(n).unbiased])
def test_pooled_points_are_uniform_so_estimates_are_unbiased(name):
    """Chi-square of all points of 4000 patterns over an 8 x 8 grid (seeded)."""
    from scipy.stats import chisquare

    info = samplers.info(name)
    # not a power of two, so no sampler's strata align with the test grid
    n = next(m for m in (12, 9, 8) if info.accepts(m))
    points = info.function(n, info.default_dim, rng=7, batch=4000)
    cells = np.floor(points[..., :2] * 8).astype(int).reshape(-1, 2)
    counts = np.bincount(cells[:, 0] * 8 + cells[:, 1], minlength=64)
    assert chisquare(counts).pvalue > 1e-3
