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


def _pair_frequencies(perms, n):
    """(perm(0), perm(1)) counts over the n (n - 1) ordered pairs, relative to uniform."""
    counts = np.bincount(perms[:, 0] * n + perms[:, 1], minlength=n * n).reshape(n, n)
    off = counts[~np.eye(n, dtype=bool)]
    return off / (len(perms) / (n * (n - 1)))


def test_kenslers_hashed_permutation_is_not_uniform_and_the_streams_are():
    """What docs/samplers.md says of cmj's permutation, measured: uniform one-point
    marginals, far from uniform pairs (at n = 4 only 8 of 24 permutations occur), while
    the render's Fisher-Yates over Philox words is uniform in pairs too."""
    from samplers._cmj import permute

    count = 200_000
    patterns = np.arange(1, count + 1, dtype=np.uint32)[None, :] * np.uint32(0x9E3779B1)
    for n, (low, high) in {4: (0.0, 3.0), 16: (0.10, 2.75)}.items():
        perms = np.stack([permute(np.full((1, count), i, dtype=np.uint32), n, patterns)[0]
                          for i in range(n)], axis=1).astype(np.intp)
        marginals = np.stack([np.bincount(perms[:, i], minlength=n) for i in range(n)])
        assert np.allclose(marginals / count * n, 1.0, atol=0.02)
        pairs = _pair_frequencies(perms, n)
        assert pairs.min() <= low + 0.02 and pairs.max() >= high - 0.05, (n, pairs.min(), pairs.max())
        if n == 4:
            assert len({tuple(p) for p in perms}) == 8
        ours = _pair_frequencies(stream_orders(99, np.arange(count), n, 1), n)
        assert stats.chisquare(ours * (count / (n * (n - 1)))).pvalue > 1e-4
        assert 0.8 < ours.min() and ours.max() < 1.2          # 833 a pair at n = 16: SE 3.5 %


def test_a_cmj_stream_pattern_is_kenslers_for_its_pattern_index():
    """cmj from the streams: each pixel's pattern is `samplers.cmj`'s construction for
    the pattern index of its Philox word (1 + bounded(w, 2^32 - 1)), jittered on the
    m x q grid and Latin, and the compiled kernel's points are those numbers."""
    from raytrace.streams import cmj_stream

    k0, k1 = samplers.key_words(31)
    for spp in (1, 2, 6, 7, 12, 16, 30):
        m, q = samplers.balanced_factors(spp, 2)
        patterns = cmj_stream(31, np.arange(20), spp, 3)
        word = samplers.philox4x32(0, np.arange(20, dtype=np.uint64), 3, 0, k0, k1)[0]
        index = 1 + (word.astype(np.uint64) * np.uint64(2**32 - 1) >> np.uint64(32))
        assert np.array_equal(patterns, samplers.cmj_patterns(index, spp))
        for pattern in patterns:
            for axis in (0, 1):
                assert sorted((pattern[:, axis] * spp).astype(int)) == list(range(spp))
            assert len({(int(x * m), int(y * q)) for x, y in pattern}) == spp
    # the kernel's scalar construction (samplers.kernels.cmj_point) against the numpy one
    import numba
    from samplers.kernels import cmj_point

    @numba.njit
    def points(indices, n, m, q):
        out = np.empty((indices.shape[0], n, 2))
        for a in range(indices.shape[0]):
            for j in range(n):
                out[a, j, 0], out[a, j, 1] = cmj_point(j, n, m, q, indices[a])
        return out

    indices = np.random.default_rng(0).integers(1, 2**32, 40, dtype=np.uint64)
    for n in (1, 3, 4, 17, 64, 100, 1024):
        m, q = samplers.balanced_factors(n, 2)
        assert np.array_equal(points(indices, n, m, q), samplers.cmj_patterns(indices, n))


def test_an_nqueens_stream_pattern_is_the_samplers_construction_from_its_words():
    """nqueens from the streams: the sampler's own construction (`samplers.nqueens_patterns`)
    from the shift and flips of purpose + 3 and the jitter of purpose; every pattern
    Latin with at most the base's diagonal conflicts, each of the 8 symmetries and every
    shift drawn."""
    from raytrace.streams import nqueens_stream
    from samplers._nqueens import plain_conflicts

    k0, k1 = samplers.key_words(11)
    for spp in (1, 4, 5, 7, 12, 16):
        patterns = nqueens_stream(11, np.arange(400), spp, 2)
        base, conflicts = samplers.nqueens_base(spp)
        w0, w1, w2, _ = samplers.philox4x32(0, np.arange(400, dtype=np.uint64), 5, 0, k0, k1)
        shifts = np.stack([samplers.bounded(w0, spp), samplers.bounded(w1, spp)], axis=1)
        flips = np.stack([(w2.astype(np.uint64) >> np.uint64(29 + b)) & np.uint64(1)
                          for b in range(3)], axis=1)
        words = samplers.philox4x32(np.arange(spp, dtype=np.uint64)[None, :],
                                    np.arange(400, dtype=np.uint64)[:, None], 2, 0, k0, k1)
        jitter = np.stack([samplers.word_uniforms(words[0]), samplers.word_uniforms(words[1])], -1)
        assert np.array_equal(patterns, samplers.nqueens_patterns(shifts, flips, jitter))
        for pattern in patterns[:50]:
            cells = (pattern * spp).astype(int)
            for axis in (0, 1):
                assert sorted(cells[:, axis]) == list(range(spp))
            assert plain_conflicts(cells[:, 0], cells[:, 1]) <= conflicts
        if spp >= 4:
            assert len({tuple(f) for f in flips.tolist()}) == 8
            assert len(set(shifts[:, 0].tolist())) == spp


def test_a_pmj02_stream_pattern_is_the_construction_of_its_53_bit_words():
    """pmj02 from the streams: `samplers.pmj02_from_draws` of the draws w0 << 21 | w1 >> 11
    and w2 << 21 | w3 >> 11 of each sample; every power-of-two prefix a (0, k, 2)-net."""
    from analysis.audit import net_t
    from raytrace.streams import pmj02_stream

    k0, k1 = samplers.key_words(5)
    for spp in (1, 2, 3, 8, 16, 64):
        patterns = pmj02_stream(5, np.arange(30), spp, 3)
        w = samplers.philox4x32(np.arange(spp, dtype=np.uint64)[None, :],
                                np.arange(30, dtype=np.uint64)[:, None], 3, 0, k0, k1)
        w = [np.asarray(x, dtype=np.uint64) for x in w]
        draws = np.stack([(w[0] << np.uint64(21)) | (w[1] >> np.uint64(11)),
                          (w[2] << np.uint64(21)) | (w[3] >> np.uint64(11))], axis=-1)
        assert np.array_equal(patterns, samplers.pmj02_from_draws(draws))
        for pattern in patterns[:10]:
            for m in range(spp.bit_length()):
                digits = (pattern[:2 ** m] * 2 ** m).astype(np.int64)
                assert net_t(digits[:, 0], digits[:, 1], m) == 0


def test_an_oa_stream_pattern_is_an_orthogonal_array_with_uniform_level_permutations():
    """oa from the streams: in every dimension count Bose's array takes, every pair of
    columns holds each of the s x s cells once (strength 2), every column is Latin for
    the multi-jittered variant and s points a coarse stratum for the jittered one, and a
    column's level permutation is uniform over the s! permutations (chi-square)."""
    from scipy.stats import chisquare

    from raytrace.streams import oa_stream

    for n, dim in ((4, 3), (9, 4), (16, 5), (25, 2), (49, 3)):
        s = math.isqrt(n)
        for multi in (True, False):
            patterns = oa_stream(13, np.arange(40), n, dim, 2, multi)
            assert patterns.shape == (40, n, dim) and patterns.min() >= 0 and patterns.max() < 1
            for pattern in patterns:
                for a in range(dim):
                    fine = sorted((pattern[:, a] * (n if multi else s)).astype(int))
                    assert fine == (list(range(n)) if multi else sorted(list(range(s)) * s))
                    for b in range(a + 1, dim):
                        assert len({(int(x * s), int(y * s)) for x, y in pattern[:, [a, b]]}) == n
    # which level run 0 (coarse level 0 in every column) lands on, over 6000 pixels: the
    # permutation's image of 0 is uniform; and the pair (image of 0, image of 1)
    patterns = oa_stream(77, np.arange(6000), 9, 2, 3)
    first = (patterns[:, 0, 0] * 3).astype(int)
    assert chisquare(np.bincount(first, minlength=3)).pvalue > 1e-3
    runs, _ = samplers.oa_runs(3, 2)
    second = (patterns[:, int(np.flatnonzero(runs[:, 0] == 1)[0]), 0] * 3).astype(int)
    pairs = np.bincount(first * 3 + second, minlength=9)
    assert np.all(pairs[[0, 4, 8]] == 0)
    assert chisquare(pairs[[1, 2, 3, 5, 6, 7]]).pvalue > 1e-3


def test_sobol_and_halton_stream_patterns_keep_their_nets_and_strata_in_every_dimension():
    """sobol from the streams: every dimension's 2^k prefixes one point per 1/2^k, and
    dimensions (0, 1) of every 2^k prefix a (0, k, 2)-net; the matrices are scrambles
    (the first coordinate differs between pixels); halton: n = 2^a 3^b points fill the
    2^a x 3^b grid of dimensions (0, 1), and every dimension's b^k prefixes one point per
    1/b^k (b its prime)."""
    from raytrace.streams import halton_stream, sobol_stream

    patterns = sobol_stream(21, np.arange(50), 64, 5, 2)
    for pattern in patterns:
        for k in range(7):
            prefix = pattern[:2 ** k]
            for d in range(5):
                assert sorted((prefix[:, d] * 2 ** k).astype(int)) == list(range(2 ** k))
            for a in range(k + 1):
                cells = {(int(x * 2 ** a), int(y * 2 ** (k - a))) for x, y in prefix[:, :2]}
                assert len(cells) == 2 ** k
    assert len(np.unique(patterns[:, 0, 0])) == 50
    patterns = halton_stream(21, np.arange(50), 72, 3, 3)
    for pattern in patterns:
        assert len({(int(x * 8), int(y * 9)) for x, y in pattern[:, :2]}) == 72
        for d, base in enumerate((2, 3, 5)):
            k = int(math.log(72, base))
            assert sorted((pattern[:base ** k, d] * base ** k).astype(int)) == list(range(base ** k))
    assert len(np.unique(patterns[:, 0, 0])) == 50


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


def test_a_shifted_stream_pattern_is_its_table_moved_by_one_vector():
    """lattice and kronecker from the streams: every pixel's pattern is the sampler's
    unshifted points moved by one vector mod 1, exactly, and the shifts are uniform."""
    from scipy.stats import kstest

    from raytrace.streams import shifted_stream

    for table in (samplers.lattice_table(64, 3), samplers.lattice_table(89, 2),
                  samplers.kronecker_table(50, 4)):
        patterns = shifted_stream(17, np.arange(500), table, 2)
        fixed = (patterns * 2.0 ** 53).astype(np.uint64)        # exact: 53-bit multiples
        assert np.array_equal(fixed * 2.0 ** -53, patterns)
        mask = np.uint64((1 << 53) - 1)
        moved = (fixed - fixed[:, :1] + table[0]) & mask
        for pattern in moved[:50]:
            assert np.array_equal(np.sort(pattern, axis=0), np.sort(table, axis=0))
        shifts = ((fixed[:, 0, 0] - table[0, 0]) & mask) * 2.0 ** -53
        assert kstest(shifts, "uniform").pvalue > 1e-3
