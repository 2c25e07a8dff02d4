"""The samplers' per-pixel stream patterns and the engine that composes them (issue 37):
every pattern's numpy and compiled halves agree, a pixel's points depend on the pixel
alone, the plan gives each group its purpose and padding, and a plugin's pattern is
at parity with the built-ins (streams, windows, both engines) and checked."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import raytrace
import samplers
from raytrace.engine.plan import stream_plan
from samplers.kernels import pattern, pixel_words, word_uniform

PATTERNED = [name for name in samplers.names()
             if samplers.info(name).compiled is not None
             and samplers.info(name).compiled.pattern is not None]


def test_every_stream_capable_built_in_sampler_has_a_pattern():
    # the samplers the renderer drew from its streams before the patterns, at least
    assert {"uniform", "jittered", "grid4d", "nrooks", "multijitter"} <= set(PATTERNED)


@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(PATTERNED), spp=st.sampled_from([1, 2, 3, 4, 7, 9, 16, 25, 64]),
       dim=st.integers(1, 5), key=st.integers(0, 2 ** 64 - 1))
def test_each_patterns_halves_agree_for_blocks_and_single_pixels(name, spp, dim, key):
    """`samplers.check_pattern`: numpy and compiled bit for bit, each pixel alone as in a
    block, in [0, 1), pixel by pixel different (nothing where the tables refuse)."""
    entry = samplers.info(name)
    if not entry.accepts(spp) or not entry.takes_dim(dim):
        return
    samplers.check_pattern(name, spp, dim, seeds=(key,))


def test_a_pattern_keeps_its_samplers_construction_in_every_pixel():
    """jittered: one point per cell of its grid; nrooks: one per 1/n in every
    dimension; multijitter: both, whatever the purpose."""
    pixels = np.arange(50)
    for name, spp, dim in (("jittered", 12, 2), ("grid4d", 16, 4), ("nrooks", 7, 3),
                           ("multijitter", 12, 2)):
        form = samplers.info(name).compiled.pattern
        for purpose in (2, 3, 4):
            points = form.numpy(11, pixels, spp, dim, purpose, form.tables_for(spp, dim))
            grid = samplers.balanced_factors(spp, dim)
            for pattern_points in points:
                if name != "nrooks":
                    cells = {tuple((pattern_points[i] * grid).astype(int)) for i in range(spp)}
                    assert len(cells) == spp, (name, purpose)
                if name in ("nrooks", "multijitter"):
                    for d in range(dim):
                        assert sorted((pattern_points[:, d] * spp).astype(int)) == list(range(spp))


def test_the_plan_gives_each_group_its_purpose_rows_and_padding():
    jittered = stream_plan(samplers.info("jittered"), "shuffled", (2, 2, 1), 16)
    assert [(g.dim, g.purpose, g.rows, g.order) for g in jittered.groups] == [
        (2, 2, (0, 1), 0), (2, 3, (2, 3), 1), (1, 4, (4,), 2)]
    # the identity pairing keeps every group in index order (the lecture's correlation)
    identity = stream_plan(samplers.info("jittered"), "identity", (2, 2, 1), 16)
    assert [g.order for g in identity.groups] == [0, 0, 0]
    # independent uniform points: one group over all dimensions, the same distribution
    uniform = stream_plan(samplers.info("uniform"), "shuffled", (2, 2, 1), 16)
    assert [(g.dim, g.rows, g.order) for g in uniform.groups] == [(5, (0, 1, 2, 3, 4), 0)]
    # a 2D-only sampler's time group is jittered's pattern in 1D
    multijitter = stream_plan(samplers.info("multijitter"), "shuffled", (2, 2, 1), 16)
    assert multijitter.groups[2].pattern is samplers.info("jittered").compiled.pattern
    # joint: one pattern of every dimension, rows where the scene's samples go
    joint = stream_plan(samplers.info("nrooks"), "joint", (2, 1), 8)
    assert [(g.dim, g.purpose, g.rows) for g in joint.groups] == [(3, 2, (0, 1, 4))]
    assert joint.columns == (0, 1, 4)
    # a pattern that cannot serve (multijitter in 4D) leaves the sampler to a generator
    assert stream_plan(samplers.info("multijitter"), "joint", (2, 2), 16) is None


def _shifted_grid_form(write=None):
    """The tutorial's kind of plugin: k x k centres shifted mod 1 by words 0 and 1 of
    the counter (0, pixel, purpose, 0); ``write`` replaces what the compiled half
    writes at point 0 (a bug to catch)."""
    def grid_points(shifts, k):
        centres = (np.indices((k, k)).reshape(2, -1).T + 0.5) / k
        points = centres[None] + shifts[:, None, :]
        return np.minimum(points - np.floor(points), samplers.ONE_MINUS)

    def numpy_pattern(key, pixels, spp, dim, purpose, tables):
        words = samplers.stream_words(key, pixels, 1, purpose)[:2, :, 0]
        return grid_points(samplers.word_uniforms(words).T, math.isqrt(spp))

    bad = -1.0 if write is None else write

    @pattern
    def compiled(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
        words = np.empty((4, 1), dtype=np.uint64)
        k = int(math.sqrt(spp) + 0.5)
        for q in range(count):
            pixel_words(np.uint64(pixels[first + q]), purpose, 0, 1, key0, key1, words)
            for d in range(2):
                shift = word_uniform(words[d, 0])
                for j in range(spp):
                    cell = j // k if d == 0 else j % k
                    x = (cell + 0.5) / k + shift
                    out[d, q * spp + j] = min(x - math.floor(x), samplers.ONE_MINUS)
            if bad >= 0.0 and pixels[first + q] == 5:
                out[0, q * spp] = bad

    def function(n, dim=2, *, rng=None, batch=None):
        points = grid_points(samplers.as_generator(rng).random((batch or 1, 2)), math.isqrt(n))
        return points[0] if batch is None else points

    form = samplers.CompiledForm(lambda gen, count, n, dim: gen.random((count, 2)),
                                 lambda shifts, n, dim: grid_points(shifts, math.isqrt(n)),
                                 pattern=samplers.StreamPattern(compiled, numpy_pattern))
    return function, form


@pytest.fixture
def shifted_grid():
    function, form = _shifted_grid_form()
    samplers.register("shifted-grid-test", function, dims=(2,), compiled=form,
                      sizes=lambda n: math.isqrt(n) ** 2 == n)
    yield "shifted-grid-test"


def test_a_plugins_pattern_renders_from_the_streams_on_both_engines_and_in_windows(shifted_grid):
    samplers.check_form(shifted_grid, counts=(1, 4, 16))
    assert stream_plan(samplers.info(shifted_grid), "shuffled", (2, 2), 16) is not None
    scene = raytrace.scene.variant("rect-defocus", resolution=[20, 12])
    for strategy in ("shuffled", "identity"):
        whole = raytrace.render(scene, shifted_grid, 16, strategy=strategy, rng=4, engine="numpy")
        assert np.array_equal(whole, raytrace.render(scene, shifted_grid, 16, strategy=strategy,
                                                     rng=4, engine="numba"))
        window = raytrace.render(scene, shifted_grid, 16, strategy=strategy, rng=4,
                                 engine="numba", region=(3, 2, 17, 9), workers=2, chunk_rays=64)
        assert np.array_equal(window, whole[2:9, 3:17])
    # the render's samples are the pattern's: the pixel group is pixel 0's shifted grid
    samples = raytrace.render_samples(scene, shifted_grid, 16, rng=4, pixels=[(0, 0)])[0]
    offsets = (samples[:, :2] * 4) % 1.0
    assert np.allclose(offsets, offsets[0], atol=1e-12)


def test_a_plugins_pattern_that_writes_outside_the_unit_square_is_refused_by_name():
    function, form = _shifted_grid_form(write=1.5)
    samplers.register("bad-grid-test", function, dims=(2,), compiled=form)
    scene = raytrace.scene.variant("checker-tilted", resolution=[8, 8])
    with pytest.raises(ValueError, match=r"compiled pattern of sampler 'bad-grid-test' .* wrote 1\.5 "
                                         r"at pixel 5, sample 0, coordinate 0"):
        raytrace.render(scene, "bad-grid-test", 4, rng=0, engine="numba")
    with pytest.raises(ValueError, match="other points than its numpy pattern"):
        samplers.check_pattern("bad-grid-test", 4, 2, pixels=(0, 5))


def test_only_plugin_patterns_are_checked_in_the_kernel(shifted_grid):
    # the check costs ~5 % of a uniform render; samplab's own patterns are tested here
    from raytrace.engine.kernel import kernel_groups

    for name in PATTERNED:
        plan = stream_plan(samplers.info(name), "shuffled", (2, 2), 16)
        if plan is not None:
            assert not kernel_groups(plan)[0][:, 3].any(), name
    plan = stream_plan(samplers.info(shifted_grid), "shuffled", (2, 2), 16)
    assert kernel_groups(plan)[0][:, 3].all()


def test_a_pattern_not_compiled_for_the_signature_is_refused():
    def not_compiled(*args):
        return None

    with pytest.raises(TypeError, match="kernel must be a compiled pattern"):
        samplers.StreamPattern(not_compiled, lambda *a: None)
    with pytest.raises(TypeError, match="numpy must be callable"):
        samplers.StreamPattern("samplers.families.stratified_kernel:uniform_pattern", 3)
    from samplers.kernels import jit

    other = jit(lambda pixels, first: None)
    other(np.zeros(1, dtype=np.int64), 0)
    function, form = _shifted_grid_form()
    wrong = samplers.CompiledForm(form.draw, form.build,
                                  pattern=samplers.StreamPattern(other, form.pattern.numpy))
    samplers.register("wrong-signature-test", function, dims=(2,), compiled=wrong)
    with pytest.raises(TypeError, match="decorate it with samplers.kernels.pattern"):
        raytrace.render(raytrace.scene.variant("checker-tilted", resolution=[4, 4]),
                        "wrong-signature-test", 4, rng=0, engine="numba")


def test_a_file_plugin_takes_its_form_and_pattern_from_the_functions_compiled_attribute(tmp_path):
    source = '''
import math, numpy as np, samplers
from samplers.kernels import pattern, pixel_words, word_uniform

def numpy_pattern(key, pixels, spp, dim, purpose, tables):
    words = samplers.stream_words(key, pixels, spp, purpose)
    return np.minimum(samplers.word_uniforms(words[:dim]).transpose(1, 2, 0), samplers.ONE_MINUS)

@pattern
def compiled_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    words = np.empty((4, spp), dtype=np.uint64)
    for q in range(count):
        pixel_words(np.uint64(pixels[first + q]), purpose, 0, spp, key0, key1, words)
        for d in range(dim):
            for j in range(spp):
                out[d, q * spp + j] = min(word_uniform(words[d, j]), samplers.ONE_MINUS)

def plain(n, dim=2, *, rng=None, batch=None):
    """uniform points, streamed"""
    points = samplers.as_generator(rng).random((batch or 1, n, dim))
    return points[0] if batch is None else points

plain.compiled = samplers.CompiledForm(
    lambda gen, count, n, dim: gen.random((count, n, dim)), lambda u, n, dim: u,
    pattern=samplers.StreamPattern(compiled_pattern, numpy_pattern,
                                   lambda n, dim: samplers.NO_TABLES if dim <= 4 else None))
'''
    path = tmp_path / "plain_plugin.py"
    path.write_text(source)
    name = f"{path}:plain"
    entry = samplers.info(name)
    assert entry.compiled is not None and entry.compiled.pattern is not None
    samplers.check_form(name, counts=(1, 5), dims=(1, 2, 4))
    scene = raytrace.scene.variant("rect-defocus", resolution=[10, 6])
    a = raytrace.render(scene, name, 9, rng=2, engine="numpy")
    assert np.array_equal(a, raytrace.render(scene, name, 9, rng=2, engine="numba"))
    # a compiled attribute that is no CompiledForm is named
    path.write_text("def other(n, dim=2, *, rng=None, batch=None):\n    return None\nother.compiled = 3\n")
    with pytest.raises(TypeError, match="compiled must be a samplers.CompiledForm"):
        samplers.info(f"{path}:other")
