"""`raytrace.render_samples`: the camera samples a render traces, checked by tracing them
again and comparing the pixel means with the render's, on both engines."""

import doctest
import importlib

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import raytrace
import samplers
from raytrace import render, render_samples
from samplers.kernels import available
from raytrace.camera import ThinLensCamera
from raytrace.worlds import MeshWorld, rectangles_mesh, world_in_camera

_render = importlib.import_module("raytrace.renderer")     # the module of raytrace.render
# a pinhole scene (pixel samples only), a lens (pixel and lens) and motion (pixel and time)
SCENES = {"pinhole": "checker-pinhole", "lens": "rect-defocus", "time": "motion"}
COLUMNS, ROWS = 6, 4
ENGINES = ["numpy"] + (["numba"] if available() else [])


def tiny(kind, columns=COLUMNS, rows=ROWS):
    return raytrace.scene.variant(SCENES[kind], resolution=[columns, rows])


def retraced(scene, samples, flat, sampler, spp, strategy, world=None):
    """Pixel means of ``samples`` (P, spp, d) traced by the numpy tracer in pixels ``flat``."""
    camera = ThinLensCamera(scene.camera)
    world = world_in_camera(scene.world if world is None else world, camera)
    return _render.trace_pixels(scene, camera, world, flat, sampler, spp, strategy, None,
                                samples=samples).mean(axis=1)


def spp_for(name):
    """A small sample count ``name`` takes (4 x 4 where it can, the sizes OA and grid4d need
    otherwise)."""
    for spp in (16, 9, 25, 8, 4):
        try:
            samplers.resolve(name).check_spp(spp)
            return spp
        except ValueError:
            continue
    raise AssertionError(f"no small spp for {name}")


def check_case(scene, sampler, spp, strategy, rng, pairs=None, engines=ENGINES):
    """render_samples of ``pairs`` (None: every pixel) re-traced equal the renders' pixels,
    exactly on numpy, to 1e-12 on numba; or both refuse the case with the same message.
    True when the case ran."""
    try:
        image = render(scene, sampler, spp, strategy=strategy, rng=rng, engine="numpy")
    except ValueError as exc:
        with pytest.raises(ValueError) as refused:
            render_samples(scene, sampler, spp, strategy=strategy, rng=rng, pixels=pairs)
        assert str(refused.value) == str(exc)
        return False
    samples = render_samples(scene, sampler, spp, strategy=strategy, rng=rng, pixels=pairs)
    columns, rows = scene.camera.resolution
    flat = (np.arange(columns * rows) if pairs is None else
            np.array([r * columns + c for c, r in pairs], dtype=np.intp))
    dim = sum(raytrace.sample_groups(scene))
    assert samples.shape == (len(flat), spp, dim) and samples.dtype == np.float64
    assert samples.min() >= 0.0 and samples.max() < 1.0
    means = retraced(scene, samples, flat, sampler, spp, strategy)
    assert np.array_equal(means, image.ravel()[flat]), (sampler, strategy, spp)
    for engine in engines:
        if engine == "numba":
            compiled = render(scene, sampler, spp, strategy=strategy, rng=rng, engine="numba")
            assert np.max(np.abs(means - compiled.ravel()[flat]), initial=0.0) <= 1e-12
    return True


@pytest.mark.parametrize("kind", list(SCENES))
@pytest.mark.parametrize("name", samplers.names())
def test_every_sampler_and_strategy_retraces_to_the_render(kind, name):
    """Every registered sampler, every strategy, a pinhole, a lens and a moving scene: the
    stream plans, the tile generators and the screen samplers' seed all taken as the
    render takes them."""
    scene, spp = tiny(kind), spp_for(name)
    if samplers.info(name).serial:            # poisson: slow, one strategy and 4 spp do
        spp, strategies = 4, ("shuffled",)
    else:
        strategies = raytrace.STRATEGIES
    ran = [check_case(scene, name, spp, strategy, rng=11) for strategy in strategies]
    assert any(ran), f"{name} ran no strategy on {kind}"


@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from([n for n in samplers.names() if not samplers.info(n).serial]),
       strategy=st.sampled_from(raytrace.STRATEGIES), kind=st.sampled_from(list(SCENES)),
       spp=st.sampled_from([1, 4, 7, 16]), seed=st.integers(0, 2**63),
       pairs=st.lists(st.tuples(st.integers(0, COLUMNS - 1), st.integers(0, ROWS - 1)),
                      min_size=1, max_size=12))
def test_random_pixels_and_seeds_retrace_to_the_render(name, strategy, kind, spp, seed, pairs):
    """Any pixels, in any order and repeated, and any seed."""
    if samplers.info(name).screen:
        strategy = "joint"
    check_case(tiny(kind), name, spp, strategy, seed, pairs)


@pytest.mark.parametrize("name,strategy", [("zsobol", "joint"), ("nrooks", "joint"),
                                           ("dithered", "joint"), ("jittered", "shuffled")])
def test_pixels_of_several_tiles(name, strategy):
    """At 4096 spp a tile is 16 pixels, so a 6 x 4 image has two: each pixel's rows come
    from its own tile's draw of the whole tile."""
    assert _render.tile_pixels(4096) == 16
    assert check_case(tiny("lens"), name, 4096, strategy, rng=3,
                      pairs=[(5, 3), (0, 0), (3, 2), (4, 2), (3, 2)], engines=["numpy"])


def test_tiles_of_four_pixels(monkeypatch):
    """Tiles of 4 pixels at 16 spp (six tiles in the image), for the numpy-drawn samplers."""
    monkeypatch.setattr(_render, "tile_pixels", lambda spp: 4)
    for name, strategy in [("poisson", "shuffled"), ("multijitter", "joint"), ("zsobol-plain", "joint")]:
        kind = "pinhole" if name == "multijitter" else "lens"
        assert check_case(tiny(kind), name, 16 if name != "poisson" else 4, strategy, rng=5,
                          pairs=[(c, r) for r in range(ROWS) for c in range(COLUMNS)][::-1])


def test_streamed_samples_are_drawn_in_chunks_of_pixels(monkeypatch):
    """The streams' words are drawn a chunk of pixels at a time: same samples."""
    scene = tiny("time")
    whole = render_samples(scene, "pmj02", 16, rng=2)
    monkeypatch.setattr(_render, "CHUNK_RAYS", 48)          # 3 pixels a chunk, 8 chunks
    assert np.array_equal(render_samples(scene, "pmj02", 16, rng=2), whole)
    assert check_case(scene, "pmj02", 16, "shuffled", rng=2)


def test_a_mesh_world_traces_the_same_samples():
    """The render's ``world`` changes what is hit, not the samples."""
    scene = tiny("lens")
    mesh, values = rectangles_mesh(scene.world)
    world = MeshWorld(mesh, values, scene.world.background)
    image = render(scene, "multijitter", 16, rng=9, world=world)
    samples = render_samples(scene, "multijitter", 16, rng=9)
    flat = np.arange(COLUMNS * ROWS)
    assert np.array_equal(retraced(scene, samples, flat, "multijitter", 16, "shuffled", world),
                          image.ravel())


def test_pixels_are_column_row_pairs_and_default_to_every_pixel_row_by_row():
    scene = tiny("lens")
    every = render_samples(scene, "cmj", 16, rng=4)
    assert every.shape == (COLUMNS * ROWS, 16, 4)
    some = render_samples(scene, "cmj", 16, rng=4, pixels=[(5, 0), (0, 1), (5, 0)])
    assert np.array_equal(some, every[[5, COLUMNS, 5]])
    assert render_samples(scene, "cmj", 16, rng=4, pixels=[]).shape == (0, 16, 4)
    assert render_samples(scene, "cmj", 16, rng=4, pixels=np.zeros((0, 2), int)).shape == (0, 16, 4)


def test_a_generator_in_the_renders_state_names_the_same_render():
    scene = tiny("time")
    a = render_samples(scene, "jittered", 4, rng=np.random.default_rng(8))
    assert np.array_equal(a, render_samples(scene, "jittered", 4, rng=8))
    assert not np.array_equal(a, render_samples(scene, "jittered", 4, rng=9))


def test_camera_samples_is_another_draw():
    """What the docstrings say: the low-level draw is not the render's."""
    scene = tiny("lens")
    ours = render_samples(scene, "jittered", 16, rng=0, pixels=[(0, 0)])
    other = raytrace.camera_samples(scene, "jittered", 16, "shuffled", np.random.default_rng(0), 1)
    assert ours.shape == other.shape and not np.array_equal(ours, other)


def test_bad_arguments_are_refused_naming_the_value():
    scene = tiny("lens")
    with pytest.raises(ValueError, match=r"0 <= column < 6 and 0 <= row < 4 \(the image is 6 x 4\), got \(6, 0\)"):
        render_samples(scene, pixels=[(0, 0), (6, 0)])
    with pytest.raises(ValueError, match=r"got \(0, -1\)"):
        render_samples(scene, pixels=[(0, -1)])
    with pytest.raises(ValueError, match=r"shape \(P, 2\).*got shape \(2,\); one pixel is \[\(column, row\)\]"):
        render_samples(scene, pixels=(1, 2))
    with pytest.raises(ValueError, match=r"got shape \(1, 3\)"):
        render_samples(scene, pixels=[(1, 2, 0)])
    with pytest.raises(TypeError, match=r"integer \(column, row\) pairs, got dtype float64 \(first values \[0.5, 1.0\]\)"):
        render_samples(scene, pixels=[(0.5, 1.0)])
    with pytest.raises(ValueError, match="strategy must be one of"):
        render_samples(scene, "jittered", 16, strategy="random")
    with pytest.raises(ValueError, match="spp must be an integer >= 1, got 0"):
        render_samples(scene, "jittered", 0)
    with pytest.raises(ValueError, match="use strategy='joint'"):
        render_samples(scene, "zsobol", 16)
    with pytest.raises(TypeError, match="rng must be"):
        render_samples(scene, rng="seed")


def test_the_docstring_example_runs():
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for test in doctest.DocTestFinder().find(render_samples, "render_samples", globs={}):
        runner.run(test)
    assert runner.failures == 0 and runner.tries > 0


def test_the_tables_pixel_lens_correlation_is_of_its_first_trials_samples():
    """pixel_lens_corr comes from the samples the row's first trial traced: re-traced,
    they give that render's pixels (all 24 of a 6 x 4 image, fewer than 256)."""
    from analysis.metrics import pixel_lens_correlation
    from analysis.table import plan_table, run_plan, table_rows

    scene = tiny("lens")
    plan = plan_table(scene, ["jittered"], [16], 2, seed=3, strategies=("identity",), workers=1)
    results = run_plan(plan)
    (row,) = table_rows(plan, results, raytrace.reference(scene))
    first_seed = plan.jobs[0][4]
    samples = render_samples(scene, "jittered", 16, strategy="identity", rng=first_seed)
    means = retraced(scene, samples, np.arange(COLUMNS * ROWS), "jittered", 16, "identity")
    # the table's renders may take either engine (run_plan prefers the compiled one)
    assert np.max(np.abs(means - results[0][0].ravel())) <= 1e-12
    assert row["pixel_lens_corr"] == pixel_lens_correlation(samples) > 0.5


def test_the_explorers_pattern_is_the_centre_pixel_of_the_render_shown():
    from analysis.explore import compute_side, scene_at
    from analysis.table import case_seed

    scene = scene_at("rect-defocus", 32)
    side = compute_side(scene, "multijitter", 16, "shuffled", 4, 2)
    columns, rows = scene.camera.resolution
    centre = (columns // 2, rows // 2)
    first_seed = case_seed(4, "multijitter", 16, "shuffled", 0)      # the row's first trial
    samples = render_samples(scene, "multijitter", 16, rng=first_seed, pixels=[centre])
    assert np.array_equal(side.pattern, samples[0, :, :2])
    mean = retraced(scene, samples, np.array([centre[1] * columns + centre[0]]), "multijitter",
                    16, "shuffled")
    assert abs(mean[0] - side.render[centre[1], centre[0]]) <= 1e-12
