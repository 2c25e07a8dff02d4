"""The array samplers' per-pixel patterns (issue 37): oa and oa-jittered, sobol and
halton, lattice and kronecker, sobol-owen. Each family's numpy pattern against its
compiled pattern, bit for bit, for random keys, pixels, counts, dimensions and
purposes; what each construction keeps (an orthogonal array's strength and Latin
columns, Sobol's nets, Halton's strata, a lattice moved by one vector, Owen's scramble
of the fixed digits); and renders through the engine that calls them: both engines
agree, and a window is the same pixels of the whole image."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.stats import chisquare, kstest

import raytrace
import samplers
import samplers.families.oa
from raytrace.engine.plan import Plan, stream_plan
from raytrace.samples import sample_groups
from samplers import nested_uniform_scramble, philox4x32

ARRAYS = ["oa", "oa-jittered", "sobol", "halton", "lattice", "kronecker", "sobol-owen", "faure"]
# counts every sampler takes, and the squares of prime powers an orthogonal array takes
ANY_COUNT = [1, 2, 3, 7, 13, 16, 25, 64, 89, 100, 256]
OA_COUNTS = [1, 4, 9, 16, 25, 49, 64]


def pattern_of(name):
    return samplers.info(name).compiled.pattern


def numpy_points(name, key, pixels, spp, dim, purpose):
    pattern = pattern_of(name)
    return pattern.numpy(key, np.asarray(pixels), spp, dim, purpose, pattern.tables_for(spp, dim))


def compiled_points(name, key, pixels, spp, dim, purpose, split):
    """The compiled pattern's points (P, spp, dim), written in two calls (pixels before
    and from ``split``), as the engine calls it a block of pixels at a time."""
    pattern = pattern_of(name)
    ints, floats = pattern.tables_for(spp, dim)
    compiled = pattern.compiled()
    pixels = np.asarray(pixels, dtype=np.int64)
    parts = []
    for first, count in ((0, split), (split, len(pixels) - split)):
        out = np.full((dim, count * spp), np.nan)
        compiled(pixels, first, count, spp, dim, purpose, np.uint64(key & 0xFFFFFFFF),
                 np.uint64(key >> 32), ints, floats, out)
        parts.append(out)
    return np.concatenate(parts, axis=1).T.reshape(len(pixels), spp, dim)


@st.composite
def cases(draw, name):
    """(key, pixels, spp, dim, purpose, split) the sampler ``name`` takes."""
    if name.startswith("oa"):
        spp = draw(st.sampled_from(OA_COUNTS))
        widest = 5 if spp == 1 else min(5, math.isqrt(spp) + 1)
    else:
        spp, widest = draw(st.sampled_from(ANY_COUNT)), 5
    pixels = draw(st.lists(st.integers(0, 2 ** 32 - 1), min_size=1, max_size=6))
    return (draw(st.integers(0, 2 ** 64 - 1)), pixels, spp, draw(st.integers(1, widest)),
            draw(st.integers(2, 4)), draw(st.integers(0, len(pixels))))


@pytest.mark.parametrize("name", ARRAYS)
@settings(max_examples=60)
@given(data=st.data())
def test_the_compiled_pattern_is_the_numpy_pattern_bit_for_bit(name, data):
    key, pixels, spp, dim, purpose, split = data.draw(cases(name))
    expected = numpy_points(name, key, pixels, spp, dim, purpose)
    assert expected.shape == (len(pixels), spp, dim)
    assert expected.min() >= 0 and expected.max() < 1
    got = compiled_points(name, key, pixels, spp, dim, purpose, split)
    assert np.array_equal(got.view(np.uint64), expected.view(np.uint64))


def test_a_pattern_depends_on_its_pixel_key_and_purpose_alone():
    """A pixel's points are the same among any other pixels, and another pixel, key or
    purpose gives others."""
    for name in ARRAYS:
        spp = 16
        alone = numpy_points(name, 11, [77], spp, 3, 2)[0]
        among = numpy_points(name, 11, [5, 77, 900], spp, 3, 2)[1]
        assert np.array_equal(alone, among), name
        for key, pixel, purpose in ((12, 77, 2), (11, 78, 2), (11, 77, 3)):
            assert not np.array_equal(alone, numpy_points(name, key, [pixel], spp, 3, purpose)[0])


def test_the_tables_refuse_what_the_samplers_refuse():
    """None (a generator then draws the sampler, and it refuses): an orthogonal array
    of a count no square of a prime power or wider than s + 1 columns, a lattice past
    its generating vector; the others serve any count and dimension up to theirs."""
    oa = pattern_of("oa")
    assert oa.tables_for(36, 2) is None and oa.tables_for(12, 2) is None
    assert oa.tables_for(16, 6) is None and oa.tables_for(16, 5) is not None
    assert oa.tables_for(1, 7) is not None
    lattice = pattern_of("lattice")
    assert lattice.tables_for(16, 33) is None and lattice.tables_for((1 << 20) + 1, 3) is None
    assert lattice.tables_for(89, 2) is not None
    for name in ("sobol", "sobol-owen"):
        assert pattern_of(name).tables_for(16, 21202) is None
    scene = raytrace.scene.variant("rect-defocus", resolution=[4, 4])
    assert stream_plan(samplers.resolve("oa"), "joint", sample_groups(scene), 4) is None
    with pytest.raises(ValueError, match="s \\+ 1"):
        raytrace.render(scene, "oa", 4, strategy="joint", rng=1)


def test_an_oa_pattern_is_an_orthogonal_array_with_uniform_level_permutations():
    """In every dimension count Bose's array takes, every pair of columns holds each of
    the s x s cells once (strength 2), every column is Latin for the multi-jittered
    variant and s points a coarse stratum for the jittered one, and a column's level
    permutation is uniform over the s! permutations (chi-square)."""
    for n, dim in ((4, 3), (9, 4), (16, 5), (25, 2), (49, 3)):
        s = math.isqrt(n)
        for name in ("oa", "oa-jittered"):
            multi = name == "oa"
            patterns = numpy_points(name, 13, np.arange(40), n, dim, 2)
            assert patterns.shape == (40, n, dim) and patterns.min() >= 0 and patterns.max() < 1
            for pattern in patterns:
                for a in range(dim):
                    fine = sorted((pattern[:, a] * (n if multi else s)).astype(int))
                    assert fine == (list(range(n)) if multi else sorted(list(range(s)) * s))
                    for b in range(a + 1, dim):
                        assert len({(int(x * s), int(y * s)) for x, y in pattern[:, [a, b]]}) == n
    # which level run 0 (coarse level 0 in every column) lands on, over 6000 pixels: the
    # permutation's image of 0 is uniform; and the pair (image of 0, image of 1)
    patterns = numpy_points("oa", 77, np.arange(6000), 9, 2, 3)
    first = (patterns[:, 0, 0] * 3).astype(int)
    assert chisquare(np.bincount(first, minlength=3)).pvalue > 1e-3
    runs, _ = samplers.families.oa.oa_runs(3, 2)
    second = (patterns[:, int(np.flatnonzero(runs[:, 0] == 1)[0]), 0] * 3).astype(int)
    pairs = np.bincount(first * 3 + second, minlength=9)
    assert np.all(pairs[[0, 4, 8]] == 0)
    assert chisquare(pairs[[1, 2, 3, 5, 6, 7]]).pvalue > 1e-3


def test_sobol_and_halton_patterns_keep_their_nets_and_strata_in_every_dimension():
    """sobol: every dimension's 2^k prefixes one point per 1/2^k, and dimensions (0, 1)
    of every 2^k prefix a (0, k, 2)-net; the matrices are scrambles (the first
    coordinate differs between pixels); halton: n = 2^a 3^b points fill the 2^a x 3^b
    grid of dimensions (0, 1), and every dimension's b^k prefixes one point per 1/b^k
    (b its prime)."""
    patterns = numpy_points("sobol", 21, np.arange(50), 64, 5, 2)
    for pattern in patterns:
        for k in range(7):
            prefix = pattern[:2 ** k]
            for d in range(5):
                assert sorted((prefix[:, d] * 2 ** k).astype(int)) == list(range(2 ** k))
            for a in range(k + 1):
                cells = {(int(x * 2 ** a), int(y * 2 ** (k - a))) for x, y in prefix[:, :2]}
                assert len(cells) == 2 ** k
    assert len(np.unique(patterns[:, 0, 0])) == 50
    patterns = numpy_points("halton", 21, np.arange(50), 72, 3, 3)
    for pattern in patterns:
        assert len({(int(x * 8), int(y * 9)) for x, y in pattern[:, :2]}) == 72
        for d, base in enumerate((2, 3, 5)):
            size = base ** int(math.log(72, base))
            assert sorted((pattern[:size, d] * size).astype(int)) == list(range(size))
    assert len(np.unique(patterns[:, 0, 0])) == 50


def test_halton_points_do_not_depend_on_how_many_patterns_a_batch_holds():
    """The batch sampler and the render's pattern share one construction: the batch's
    points are the same whichever number of patterns is asked for (a matrix product
    summed in BLAS's order, which changes with the shape)."""
    many = samplers.halton(27, 3, rng=4, batch=40)
    draws = samplers.info("halton").compiled.draw(np.random.default_rng(4), 40, 27, 3)
    alone = samplers.info("halton").compiled.build([(p[5:6], t[5:6]) for p, t in draws], 27, 3)
    assert np.array_equal(many[5:6], alone)


def test_a_shifted_pattern_is_its_table_moved_by_one_vector():
    """lattice and kronecker: every pixel's pattern is the sampler's unshifted points
    moved by one vector mod 1, exactly, and the shifts are uniform."""
    for name, table in (("lattice", samplers.lattice_table(64, 3)),
                        ("lattice", samplers.lattice_table(89, 2)),
                        ("kronecker", samplers.kronecker_table(50, 4))):
        n, dim = table.shape
        patterns = numpy_points(name, 17, np.arange(500), n, dim, 2)
        fixed = (patterns * 2.0 ** 53).astype(np.uint64)        # exact: 53-bit multiples
        assert np.array_equal(fixed * 2.0 ** -53, patterns)
        mask = np.uint64((1 << 53) - 1)
        moved = (fixed - fixed[:, :1] + table[0]) & mask
        for pattern in moved[:50]:
            assert np.array_equal(np.sort(pattern, axis=0), np.sort(table, axis=0))
        shifts = ((fixed[:, 0, 0] - table[0, 0]) & mask) * 2.0 ** -53
        assert kstest(shifts, "uniform").pvalue > 1e-3


def test_a_sobol_owen_pattern_is_the_owen_scramble_of_the_fixed_digits():
    """Every pixel's points are scipy's unscrambled Sobol digits under Owen's scramble, the
    seed of dimension d word d % 4 of the counter (0, pixel, purpose, d // 4); so every
    2^k prefix is one point per 1/2^k in each dimension and a (0, k, 2)-net in the
    first two."""
    n, dim, key, purpose = 64, 6, 2 ** 40 + 9, 3
    pixels = np.arange(30, 60)
    patterns = numpy_points("sobol-owen", key, pixels, n, dim, purpose)
    from scipy.stats import qmc

    digits = (qmc.Sobol(dim, scramble=False).random_base2(6) * 2.0 ** 32).astype(np.uint32)
    k0, k1 = samplers.key_words(key)
    for extra in range(2):
        words = philox4x32(0, pixels.astype(np.uint64), purpose, extra, k0, k1)
        for w in range(min(4, dim - 4 * extra)):
            d = 4 * extra + w
            seeds = words[w].astype(np.uint32)[:, None]
            scrambled = nested_uniform_scramble(digits[None, :, d], seeds) * 2.0 ** -32
            assert np.array_equal(patterns[..., d], np.minimum(scrambled, samplers.ONE_MINUS))
    for pattern in patterns:
        for k in range(7):
            prefix = pattern[:2 ** k]
            for d in range(dim):
                assert sorted((prefix[:, d] * 2 ** k).astype(int)) == list(range(2 ** k))
            for a in range(k + 1):
                cells = {(int(x * 2 ** a), int(y * 2 ** (k - a))) for x, y in prefix[:, :2]}
                assert len(cells) == 2 ** k
    assert len(np.unique(patterns[:, 0, 0])) == len(pixels)


# renders: the counts each sampler takes (oa's 25 has s + 1 = 6 columns, for 5 jointly)
SPP = {"oa": 25, "oa-jittered": 16, "sobol": 16, "halton": 12, "lattice": 13, "kronecker": 10,
       "sobol-owen": 16, "faure": 16}


def scene_of(name):
    if name == "lens-motion":           # lens and time: 5 dimensions jointly
        return raytrace.scene.variant("motion", resolution=[12, 8], focus_distance_m=2.0,
                                      f_number=2.0)
    return raytrace.scene.variant(name, resolution=[12, 8])


@pytest.mark.slow
@pytest.mark.parametrize("scene_name", ["rect-defocus", "checker-pinhole", "motion", "lens-motion"])
@pytest.mark.parametrize("strategy", ["shuffled", "joint"])
@pytest.mark.parametrize("name", ARRAYS)
def test_the_engines_agree_and_a_window_is_the_same_pixels_of_the_whole_render(name, strategy,
                                                                              scene_name):
    scene = scene_of(scene_name)
    spp = SPP[name]
    assert isinstance(stream_plan(samplers.resolve(name), strategy, sample_groups(scene), spp),
                      Plan)
    whole = {engine: raytrace.render(scene, name, spp, strategy=strategy, rng=8, engine=engine)
             for engine in ("numpy", "numba")}
    assert np.allclose(whole["numpy"], whole["numba"], rtol=0, atol=1e-12)
    region = (3, 2, 10, 7)
    for engine, image in whole.items():
        window = raytrace.render(scene, name, spp, strategy=strategy, rng=8, engine=engine,
                                 region=region, chunk_rays=5 * spp)
        assert np.array_equal(window, image[2:7, 3:10]), engine
