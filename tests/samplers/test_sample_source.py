"""The sample-source protocol: compiled forms equal their numpy samplers, and a newly
registered sampler with a form takes the renderer's compiled path with no edit there."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import samplers
from raytrace import load_scene, render

COMPILED = [name for name in samplers.names() if samplers.info(name).compiled is not None]


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(COMPILED), n=st.integers(1, 300), dim=st.integers(1, 6),
       count=st.integers(1, 4), seed=st.integers(0, 2**32 - 1),
       resolution=st.tuples(st.integers(1, 70), st.integers(1, 70)))
def test_every_form_builds_its_samplers_points_from_the_same_draws(name, n, dim, count, seed,
                                                                   resolution):
    entry = samplers.info(name)
    screen = {}
    if entry.screen:                     # pixels anywhere in an image of any size
        flat = np.random.default_rng(seed).integers(0, resolution[0] * resolution[1], count)
        screen = {"pixels": np.stack([flat % resolution[0], flat // resolution[0]], axis=1),
                  "resolution": resolution}
    if entry.dims is not None:
        dim = entry.dims[0]
    while not entry.accepts(n):          # the next size the sampler takes (oa: s^2)
        n += 1
    if name.startswith("oa"):
        dim = min(dim, int(round(n**0.5)) + 1)
    expected = entry.function(n, dim, rng=seed, batch=count, **screen)
    gen = np.random.default_rng(seed)
    got = entry.compiled.points(gen, count, n, dim, **screen)
    assert got.shape == (count, n, dim) and got.dtype == np.float64
    assert np.array_equal(got, expected)
    # and nothing is left in the generator that the numpy sampler would not have taken
    after = np.random.default_rng(seed)
    entry.function(n, dim, rng=after, batch=count, **screen)
    assert gen.random() == after.random()


def _fibonacci_lattice(n, dim):
    """A rank-1 lattice (Korobov, generator 1, 3, 9, ... mod n): one fixed point set."""
    generator = np.array([pow(3, k, max(n, 1)) for k in range(dim)], dtype=np.float64)
    return np.outer(np.arange(n), generator) / n % 1.0


def _lattice_draws(gen, count, n, dim):
    return gen.random((count, 1, dim))


def _lattice_build(draws, n, dim):
    CALLS["build"] += 1
    return np.minimum((_fibonacci_lattice(n, dim)[None] + draws) % 1.0, samplers.ONE_MINUS)


def shifted_lattice(n, dim=2, *, rng=None, batch=None):
    """A randomly shifted rank-1 lattice (Cranley and Patterson 1976)."""
    CALLS["numpy"] += 1
    n, batch = samplers.check_int(n, "n"), samplers.check_batch(batch)
    gen = samplers.as_generator(rng)
    points = _lattice_build(_lattice_draws(gen, batch or 1, n, dim), n, dim)
    CALLS["build"] -= 1
    return points if batch is not None else points[0]


CALLS = {"numpy": 0, "build": 0}


@pytest.fixture
def lattice():
    form = samplers.CompiledForm(_lattice_draws, _lattice_build)
    samplers.register("test-lattice", shifted_lattice, summary="shifted lattice", compiled=form)
    CALLS.update(numpy=0, build=0)
    yield "test-lattice"
    samplers.unregister("test-lattice")


@pytest.mark.parametrize("scene", ["rect-defocus", "motion", "checker-tilted"])
@pytest.mark.parametrize("strategy", ["shuffled", "identity", "joint"])
def test_a_new_sampler_with_a_form_takes_the_compiled_path(lattice, scene, strategy):
    compiled = render(scene, lattice, 8, strategy=strategy, rng=5, engine="numba")
    assert CALLS["build"] > 0 and CALLS["numpy"] == 0       # built by its form, not by numpy
    reference = render(scene, lattice, 8, strategy=strategy, rng=5, engine="numpy")
    assert CALLS["numpy"] > 0
    assert np.max(np.abs(compiled - reference)) <= 1e-12


def test_a_sampler_without_a_form_is_drawn_by_numpy_and_traced(lattice):
    samplers.register("test-lattice-plain", shifted_lattice)
    try:
        a = render("rect-defocus", "test-lattice-plain", 8, rng=5, engine="numba")
        assert CALLS["numpy"] > 0 and CALLS["build"] == 0
        b = render("rect-defocus", "test-lattice-plain", 8, rng=5, engine="numpy")
        assert np.max(np.abs(a - b)) <= 1e-12
    finally:
        samplers.unregister("test-lattice-plain")


@pytest.mark.parametrize("source", ["jittered", "sobol-owen", "oa"])
def test_a_new_sampler_with_a_built_in_pattern_renders_as_the_built_in(source):
    """The renderer asks for the pattern, not the name: a new sampler carrying a built-in's
    form draws the built-in's points from the same streams, on both engines."""
    form = samplers.info(source).compiled
    samplers.register(f"test-{source}", samplers.get(source), compiled=form)
    try:
        for scene in ("rect-defocus", "motion"):
            expected = render(scene, source, 16, rng=2, engine="numpy")
            for engine in ("numpy", "numba"):
                got = render(scene, f"test-{source}", 16, rng=2, engine=engine)
                assert np.max(np.abs(got - expected)) <= 1e-12
    finally:
        samplers.unregister(f"test-{source}")


def test_joint_with_a_dimension_the_sampler_cannot_make_is_the_numpy_error():
    for engine in ("numpy", "numba"):
        with pytest.raises(ValueError, match="dim must be one of 2 for sampler 'pmj02'"):
            render(load_scene("rect-defocus"), "pmj02", 4, strategy="joint", rng=0, engine=engine)


def test_forms_are_checked_when_registered():
    with pytest.raises(ValueError, match="layout must be one of"):
        samplers.CompiledForm(_lattice_draws, _lattice_build, layout="fused")
    with pytest.raises(TypeError, match="compiled must be a samplers.CompiledForm"):
        samplers.register("test-bad", shifted_lattice, compiled=_lattice_build)
    assert "test-bad" not in samplers.names()


@pytest.mark.slow
@pytest.mark.parametrize("name", COMPILED)
def test_check_form_passes_every_built_in_form(name):
    samplers.check_form(name)


def test_check_form_names_a_form_that_draws_or_builds_otherwise():
    """samplers.check_form, the plugin authors' check, fails on each way a form can lie."""
    def sampler(n, dim=2, *, rng=None, batch=None):
        gen = samplers.as_generator(rng)
        points = gen.random((batch or 1, n, dim))
        return points if batch is not None else points[0]

    draw = lambda gen, count, n, dim: gen.random((count, n, dim))            # noqa: E731
    forms = {
        "takes other numbers": samplers.CompiledForm(
            lambda gen, count, n, dim: np.concatenate([draw(gen, count, n, dim), gen.random((1, n, dim))])[:count],
            lambda d, n, dim: d),
        "other points": samplers.CompiledForm(draw, lambda d, n, dim: np.minimum(d * 0.999, 1)),
        "builds float32": samplers.CompiledForm(draw, lambda d, n, dim: d.astype(np.float32)),
    }
    messages = {"takes other numbers": "takes other numbers from the generator",
                "other points": "builds other points", "builds float32": "builds float32"}
    for what, form in forms.items():
        samplers.register("test-lying-form", sampler, compiled=form, replace=True)
        try:
            with pytest.raises(ValueError, match=messages[what]):
                samplers.check_form("test-lying-form")
        finally:
            samplers.unregister("test-lying-form")
    samplers.register("test-no-form", sampler)
    try:
        with pytest.raises(ValueError, match="has no CompiledForm"):
            samplers.check_form("test-no-form")
    finally:
        samplers.unregister("test-no-form")
