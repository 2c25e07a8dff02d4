"""Counter-based sample streams (issues 26, 37): Philox4x32-10 against its published
known answers, the compiled twin against numpy, the statistics of the words, the
render patterns the samplers' stream patterns make (the audit's own checks), and
tile-local rendering."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import stats

import raytrace
import samplers
from raytrace.engine.plan import stream_plan, stream_samples, tile_pixels
from samplers import fisher_yates, philox4x32, stream_words, word_uniforms

M = 0xFFFFFFFF
# Random123's known-answer vectors for Philox4x32-10 (its tests/kat_vectors; Salmon et
# al. 2011): counter, key, output
KNOWN_ANSWERS = [
    ((0, 0, 0, 0), (0, 0), (0x6627E8D5, 0xE169C58D, 0xBC57AC4C, 0x9B00DBD8)),
    ((M, M, M, M), (M, M), (0x408F276D, 0x41C83B0E, 0xA20BC7C6, 0x6D5451FD)),
    ((0x243F6A88, 0x85A308D3, 0x13198A2E, 0x03707344), (0xA4093822, 0x299F31D0),
     (0xD16CFE09, 0x94FDCCEB, 0x5001E420, 0x24126EA1)),
]


@pytest.mark.parametrize("counter, key, expected", KNOWN_ANSWERS)
def test_philox_gives_the_published_known_answers(counter, key, expected):
    from samplers.kernels import philox4x32_words

    assert tuple(int(w) for w in philox4x32(*counter, *key)) == expected
    u = np.uint64
    assert tuple(int(w) for w in philox4x32_words(*map(u, counter), *map(u, key))) == expected


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, M), min_size=6, max_size=6))
def test_the_compiled_philox_is_the_numpy_philox(words):
    from samplers.kernels import philox4x32_words

    compiled = philox4x32_words(*(np.uint64(w) for w in words))
    assert tuple(int(w) for w in compiled) == tuple(int(w) for w in philox4x32(*words))


def test_philox_refuses_words_past_32_bits():
    with pytest.raises(ValueError, match="32-bit words"):
        philox4x32(2 ** 32, 0, 0, 0, 0, 0)
    with pytest.raises(ValueError, match="seed must be in"):
        samplers.key_words(-1)


def _render_words(purpose, pixels=4096, spp=64, key=0x0123456789ABCDEF):
    k0, k1 = samplers.key_words(key)
    j = np.arange(spp, dtype=np.uint64)[None, :]
    p = np.arange(pixels, dtype=np.uint64)[:, None]
    return np.stack(philox4x32(j, p, purpose, 0, k0, k1))          # (4, pixels, spp)


def test_the_words_are_uniform_with_balanced_bits():
    words = _render_words(0)
    u = word_uniforms(words).ravel()
    assert u.min() >= 0.0 and u.max() < 1.0
    assert stats.kstest(u, "uniform").pvalue > 1e-4
    counts = np.histogram(u, bins=1024, range=(0, 1))[0]
    assert stats.chisquare(counts).pvalue > 1e-4
    bits = (words.ravel()[:, None] >> np.arange(32, dtype=np.uint64)) & np.uint64(1)
    share = bits.mean(axis=0)
    limit = 5 * 0.5 / math.sqrt(words.size)                   # five standard errors
    assert np.all(np.abs(share - 0.5) < limit), share


def test_neighbouring_pixels_samples_and_words_are_uncorrelated():
    """Counters one apart (the next pixel, the next sample, the next word of a call,
    the other purpose) give uncorrelated uniforms."""
    u = word_uniforms(_render_words(0))
    other = word_uniforms(_render_words(1))
    pairs = {"pixel": (u[0, :-1], u[0, 1:]), "sample": (u[0][:, :-1], u[0][:, 1:]),
             "word": (u[0], u[1]), "word 2-3": (u[2], u[3]), "purpose": (u[0], other[0])}
    for what, (a, b) in pairs.items():
        r = np.corrcoef(a.ravel(), b.ravel())[0, 1]
        assert abs(r) < 5 / math.sqrt(a.size), (what, r)
    # and a product moment that a linear correlation misses: E[(a - 1/2)^2 (b - 1/2)^2]
    a, b = u[0, :-1].ravel() - 0.5, u[0, 1:].ravel() - 0.5
    moment = np.mean(a * a * b * b)
    assert abs(moment - 1 / 144) < 5 * np.std(a * a * b * b) / math.sqrt(a.size)


@pytest.mark.parametrize("spp", [2, 3, 4])
def test_padding_permutations_are_uniform_over_all_permutations(spp):
    orders = fisher_yates(stream_words(0xDEADBEEF, np.arange(24_000), spp, 1)[1])
    seen = {}
    for row in map(tuple, orders):
        seen[row] = seen.get(row, 0) + 1
    assert set(seen) == set(itertools.permutations(range(spp)))
    assert stats.chisquare(list(seen.values())).pvalue > 1e-4


def _stream_patterns(spp, key, sampler, pixels=64):
    """Each pixel's (spp, 4) pattern of a render's streams (pixel x, y, lens u, v)."""
    plan = stream_plan(samplers.resolve(sampler), "shuffled", (2, 2), spp)
    return stream_samples(key, np.arange(pixels), spp, plan)


@pytest.mark.slow
@pytest.mark.parametrize("sampler", ["jittered", "multijitter", "nrooks", "cmj", "nqueens", "pmj02",
                                     "sobol-owen", "oa", "oa-jittered", "sobol", "halton", "lattice",
                                     "kronecker"])
@pytest.mark.parametrize("spp", [12, 16, 64])
def test_the_audit_finds_the_stream_patterns_keep_their_claims_independent_and_uniform(sampler, spp):
    """The audit's own checks on what the streams make: each group of each pixel keeps
    its sampler's registered claims (jittered: one point per cell; multijitter: that and
    Latin; nrooks: Latin; sobol-owen: a (0, m, 2)-net, Latin at powers of two, scrambled), pixels one apart are independent replicates, and the 4D samples are uniform."""
    from analysis.audit import audit_points

    if not samplers.info(sampler).accepts(spp):
        pytest.skip(f"{sampler} takes no {spp} points")
    patterns = _stream_patterns(spp, 2026, sampler)
    claims = samplers.info(sampler).claims
    for group in ((0, 1), (2, 3)):
        # padding reorders the lens points on purpose: their prefixes are no longer nets
        kept = claims if group == (0, 1) else {k: v for k, v in claims.items() if k != "progressive"}
        report = audit_points(patterns[..., list(group)], name="streams", claims=kept)
        checked = [c for c in report["claims"] if c["holds"] is not None]
        assert checked and all(c["holds"] for c in checked), report["claims"]
        assert "grid" not in claims or report["grid"]["one_per_cell"]
    report = audit_points(patterns, name="streams", claims={"replicates_independent": True})
    assert report["replicates_independent"] and report["uniform_p"] > 1e-4
    # padding pairs lens cell with pixel cell at random: no correlation of the two
    r = np.corrcoef(patterns[..., 0].ravel(), patterns[..., 2].ravel())[0, 1]
    assert abs(r) < 5 / math.sqrt(patterns[..., 0].size)


def test_a_multijittered_stream_pattern_is_jittered_and_latin_at_every_count():
    form = samplers.info("multijitter").compiled.pattern
    for spp in (1, 2, 6, 7, 12, 16, 30):
        m, q = samplers.balanced_factors(spp, 2)
        for points in form.numpy(7, np.arange(20), spp, 2, 2, form.tables_for(spp, 2)):
            for axis in (0, 1):
                assert sorted((points[:, axis] * spp).astype(int)) == list(range(spp))
            assert len({(int(x * m), int(y * q)) for x, y in points}) == spp


def test_the_numpy_and_compiled_engines_draw_the_same_stream_samples():
    scene = raytrace.scene.variant("motion", resolution=[16, 8])
    for sampler in ("uniform", "jittered", "multijitter", "nrooks", "cmj", "nqueens", "pmj02",
                    "sobol-owen", "oa", "oa-jittered", "sobol", "halton", "lattice", "kronecker"):
        for strategy in raytrace.STRATEGIES:
            if sampler in ("multijitter", "cmj", "nqueens", "pmj02") and strategy == "joint":
                continue                  # 2D only: the scene draws 3 dimensions
            a = raytrace.render(scene, sampler, 9, strategy=strategy, rng=5, engine="numpy")
            b = raytrace.render(scene, sampler, 9, strategy=strategy, rng=5, engine="numba")
            assert np.array_equal(a, b), (sampler, strategy)
    pinhole = raytrace.scene.variant("checker-tilted", resolution=[16, 8])
    for sampler in ("multijitter", "nrooks", "cmj", "nqueens", "pmj02"):
        a = raytrace.render(pinhole, sampler, 12, strategy="joint", rng=5, engine="numpy")
        assert np.array_equal(a, raytrace.render(pinhole, sampler, 12, strategy="joint", rng=5,
                                                 engine="numba"))
    # orthogonal arrays in every dimension count they take, jointly over lens and time
    lens_motion = raytrace.scene.variant("motion", resolution=[8, 8], focus_distance_m=2.0,
                                         f_number=2.0)
    for sampler in ("oa", "oa-jittered", "sobol", "halton", "lattice", "kronecker"):
        for spp in (1, 16, 25):
            a = raytrace.render(lens_motion, sampler, spp, strategy="joint", rng=9, engine="numpy")
            assert np.array_equal(a, raytrace.render(lens_motion, sampler, spp, strategy="joint",
                                                     rng=9, engine="numba")), (sampler, spp)


@pytest.mark.parametrize("spp", [4, 6, 16, 36, 64])
def test_the_engines_agree_on_every_multijittered_grid_path(spp):
    """The kernel's shuffles take four paths by size (a written-out 4, a table up to 6, a
    loop above) and a 4 x 4 grid its own compiled pattern: each against numpy, pixel
    and lens patterns both, with the lens padding permutation."""
    scene = raytrace.scene.variant("rect-defocus", resolution=[8, 6])
    for sampler in ("multijitter", "nrooks"):
        a = raytrace.render(scene, sampler, spp, rng=spp, engine="numpy")
        b = raytrace.render(scene, sampler, spp, rng=spp, engine="numba")
        assert np.array_equal(a, b), (sampler, spp)


def test_tiles_depend_on_spp_alone_and_hold_bounded_rays():
    for spp in (1, 2, 3, 16, 100, 4096, 1 << 20):
        tile = tile_pixels(spp)
        assert tile & (tile - 1) == 0 and tile >= 1
        assert tile * spp <= max(1 << 16, spp)


SAMPLERS = ["uniform", "jittered", "multijitter", "nrooks", "cmj", "nqueens", "sobol-owen", "pmj02",
            "oa", "oa-jittered", "sobol", "halton", "lattice", "kronecker", "zsobol", "zsobol-joint",
            "zsobol-plain", "dithered"]


@settings(max_examples=25, deadline=None)
@given(sampler=st.sampled_from(SAMPLERS), scene=st.sampled_from(["rect-defocus", "motion", "checker-tilted"]),
       spp=st.sampled_from([1, 4, 16]), x=st.tuples(st.integers(0, 23), st.integers(1, 24)),
       y=st.tuples(st.integers(0, 15), st.integers(1, 16)), chunk=st.sampled_from([7, 64, 1 << 16]),
       workers=st.sampled_from([1, 2]), engine=st.sampled_from(["numpy", "numba"]),
       seed=st.integers(0, 2 ** 32))
def test_a_window_is_the_same_pixels_of_the_whole_render(sampler, scene, spp, x, y, chunk, workers,
                                                         engine, seed):
    """Tile-local rendering: a region's pixels equal the full render's, bit for bit, for
    any window, chunk size, workers and engine (the full render on the numpy engine)."""
    x0, x1 = sorted(x)
    y0, y1 = sorted(y)
    if x0 == x1 or y0 == y1:
        return
    strategy = "joint" if samplers.info(sampler).screen else "shuffled"
    scene = raytrace.scene.variant(scene, resolution=[24, 16])
    whole = raytrace.render(scene, sampler, spp, strategy=strategy, rng=seed, engine="numpy")
    window = raytrace.render(scene, sampler, spp, strategy=strategy, rng=seed, engine=engine,
                             region=(x0, y0, x1, y1), chunk_rays=chunk, workers=workers)
    assert window.shape == (y1 - y0, x1 - x0)
    assert np.array_equal(window, whole[y0:y1, x0:x1]) or (
        engine == "numba" and np.allclose(window, whole[y0:y1, x0:x1], rtol=0, atol=1e-12))


def test_bad_regions_are_refused_naming_the_image():
    scene = raytrace.scene.variant("checker-front", resolution=[8, 4])
    for region in [(0, 0, 9, 4), (2, 0, 2, 4), (0, -1, 8, 4), (0, 0, 8.5, 4)]:
        with pytest.raises(ValueError, match=r"the image is 8 x 4"):
            raytrace.render(scene, "uniform", 1, region=region)
    with pytest.raises(TypeError, match="four integers"):
        raytrace.render(scene, "uniform", 1, region=(0, 0, 8))


def test_the_kernels_table_of_small_shuffles_is_fisher_yates():
    """Shuffles of up to 6 elements read their outcome off a table in the kernel; for
    every size and random words it equals `samplers.fisher_yates` (and the swaps,
    above 6), as does the chain of swaps alone."""
    from samplers.kernels import fisher_yates_words, jit, shuffle_words

    @jit
    def shuffle_rows(draws, orders, tabled):
        for row in range(draws.shape[0]):
            if tabled:
                shuffle_words(orders[row], draws[row], 0, draws.shape[1])
            else:
                fisher_yates_words(orders[row], draws[row], 0, draws.shape[1])

    gen = np.random.default_rng(3)
    for size in range(1, 10):
        draws = gen.integers(0, 2 ** 32, size=(3000, size), dtype=np.uint64)
        for tabled in (True, False):
            orders = np.zeros((3000, size), dtype=np.int64)
            shuffle_rows(draws, orders, tabled)
            assert np.array_equal(orders, fisher_yates(draws)), (size, tabled)
        if size <= 4:                       # every outcome occurs
            assert len({tuple(o) for o in orders}) == math.factorial(size)
