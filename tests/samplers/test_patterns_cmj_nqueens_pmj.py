"""The per-pixel stream patterns of cmj, nqueens and pmj02 (issue 37): the compiled
pattern is the numpy pattern bit for bit, each pattern is its family's own construction
of the words it documents (with the construction's guarantees), and renders drawn
through them agree across engines and windows."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import stats

import raytrace
import samplers
import samplers.families.pmj
import samplers.families.nqueens
import samplers.families.cmj
from raytrace.engine.plan import PURPOSE_PADDING, Plan, stream_plan
from raytrace.samples import sample_groups
from samplers import bounded, fisher_yates, stream_words, word_uniforms

#: counts each sampler takes (nqueens refuses 2 and 3; its others beyond 32 are the
#: stored or closed-form bases, so no example waits on the base search)
COUNTS = {
    "cmj": [1, 2, 3, 5, 6, 7, 12, 16, 17, 30, 64, 100, 256],
    "nqueens": [1, 4, 5, 6, 7, 8, 9, 12, 16, 25, 32, 35, 64, 100, 256],
    "pmj02": [1, 2, 3, 5, 8, 16, 17, 31, 64, 100, 256, 1000],
}
KERNELS = {"cmj": "samplers.families.cmj_kernel:cmj_pattern",
           "nqueens": "samplers.families.nqueens_kernel:nqueens_pattern",
           "pmj02": "samplers.families.pmj_kernel:pmj02_pattern"}


def _pattern(name):
    return samplers.info(name).compiled.pattern


def _compiled_points(name, key, pixels, spp, purpose, first=0, count=None):
    """(count, spp, 2) points the compiled pattern writes for pixels[first:first + count],
    called as the engine calls it (out (dim, count spp))."""
    pattern = _pattern(name)
    ints, floats = pattern.tables_for(spp, 2)
    pixels = np.ascontiguousarray(pixels, dtype=np.int64)
    count = len(pixels) - first if count is None else count
    out = np.full((2, count * spp), np.nan)
    pattern.compiled()(pixels, first, count, spp, 2, purpose, np.uint64(key & 0xFFFFFFFF),
                       np.uint64(key >> 32), ints, floats, out)
    return out.T.reshape(count, spp, 2)


def _numpy_points(name, key, pixels, spp, purpose):
    pattern = _pattern(name)
    return pattern.numpy(key, np.asarray(pixels), spp, 2, purpose, pattern.tables_for(spp, 2))


@st.composite
def _cases(draw):
    name = draw(st.sampled_from(sorted(COUNTS)))
    return (name, draw(st.sampled_from(COUNTS[name])), draw(st.integers(0, 2**64 - 1)),
            draw(st.lists(st.integers(0, 2**32 - 1), min_size=1, max_size=12)),
            draw(st.integers(2, 4)))


@settings(max_examples=120, deadline=None)
@given(_cases())
def test_the_compiled_pattern_is_the_numpy_pattern_bit_for_bit(case):
    name, spp, key, pixels, purpose = case
    expected = _numpy_points(name, key, pixels, spp, purpose)
    assert expected.shape == (len(pixels), spp, 2)
    assert expected.min() >= 0.0 and expected.max() < 1.0
    got = _compiled_points(name, key, pixels, spp, purpose)
    assert np.array_equal(got, expected), (name, spp)
    # a block that starts inside the pixel list writes those pixels' points alone
    if len(pixels) > 2:
        assert np.array_equal(_compiled_points(name, key, pixels, spp, purpose, 1, len(pixels) - 2),
                              expected[1:-1])


@pytest.mark.parametrize("name", sorted(COUNTS))
def test_the_forms_name_their_compiled_pattern_and_serve_2d_alone(name):
    pattern = _pattern(name)
    assert pattern.kernel == KERNELS[name]
    assert hasattr(pattern.compiled(), "py_func")
    for dim in (1, 3, 4, 5):
        assert pattern.tables_for(16, dim) is None
    ints, floats = pattern.tables_for(16, 2)
    assert ints.dtype == np.int64 and ints.flags.c_contiguous and ints.flags.writeable
    if name == "nqueens":
        from samplers.families.nqueens import TRANSFORM_EXTRA
        from samplers.families import nqueens_kernel as _nqueens

        assert np.array_equal(ints[0], samplers.families.nqueens.nqueens_base(16)[0])
        assert int(_nqueens.TRANSFORM_EXTRA) == TRANSFORM_EXTRA
        assert pattern.tables_for(2, 2) is None and pattern.tables_for(3, 2) is None
    if name == "pmj02":
        from samplers.families.pmj import sibling_xors

        assert np.array_equal(ints, sibling_xors())


def _pair_frequencies(perms, n):
    """(perm(0), perm(1)) counts over the n (n - 1) ordered pairs, relative to uniform."""
    counts = np.bincount(perms[:, 0] * n + perms[:, 1], minlength=n * n).reshape(n, n)
    off = counts[~np.eye(n, dtype=bool)]
    return off / (len(perms) / (n * (n - 1)))


def test_kenslers_hashed_permutation_is_not_uniform_and_the_engines_shuffles_are():
    """What docs/samplers.md says of cmj's permutation, measured: uniform one-point
    marginals, far from uniform pairs (at n = 4 only 8 of 24 permutations occur), and
    the cmj pattern keeps Kensler's (its sample order is the hashed permutation of its
    index), while the engine's padding permutation (Fisher-Yates over the words of
    purpose 1) is uniform in pairs too."""
    from samplers.families.cmj import permute

    count = 200_000
    patterns = np.arange(1, count + 1, dtype=np.uint32)[None, :] * np.uint32(0x9E3779B1)
    for n, (low, high) in {4: (0.0, 3.0), 16: (0.10, 2.75)}.items():
        perms = np.stack([permute(np.full((1, count), i, dtype=np.uint32), n, patterns)[0]
                          for i in range(n)], axis=1).astype(np.intp)
        marginals = np.stack([np.bincount(perms[:, i], minlength=n) for i in range(n)])
        assert np.allclose(marginals / count * n, 1.0, atol=0.02)
        pairs = _pair_frequencies(perms, n)
        assert pairs.min() <= low + 0.02 and pairs.max() >= high - 0.05, (n, pairs)
        if n == 4:
            assert len({tuple(p) for p in perms}) == 8
        padding = fisher_yates(stream_words(99, np.arange(count), n, PURPOSE_PADDING)[1])
        ours = _pair_frequencies(padding, n)
        assert stats.chisquare(ours * (count / (n * (n - 1)))).pvalue > 1e-4
        assert 0.8 < ours.min() and ours.max() < 1.2          # 833 a pair at n = 16: SE 3.5 %
    # a render's cmj patterns visit their 2 x 2 cells (s = row m + column) in Kensler's
    # order: the same 8 of the 24 orders
    points = _numpy_points("cmj", 99, np.arange(20_000), 4, 2)
    cells = (points[..., 1] * 2).astype(int) * 2 + (points[..., 0] * 2).astype(int)
    assert len({tuple(c) for c in cells.tolist()}) == 8


@pytest.mark.slow
def test_a_cmj_pattern_is_kenslers_for_the_pattern_index_of_its_word():
    """Each pixel's pattern is `samplers.cmj`'s construction (`cmj_patterns`) for the
    pattern index 1 + bounded(w, 2^32 - 1) of word 0 of its counter (0, pixel, purpose,
    0), jittered on the m x q grid and Latin; and `samplers.families.cmj_kernel.cmj_point`, the
    per-point routine, makes the same numbers."""
    k0, k1 = samplers.key_words(31)
    for spp in (1, 2, 6, 7, 12, 16, 30):
        for purpose in (2, 3):
            m, q = samplers.balanced_factors(spp, 2)
            patterns = _numpy_points("cmj", 31, np.arange(20), spp, purpose)
            word = samplers.philox4x32(0, np.arange(20, dtype=np.uint64), purpose, 0, k0, k1)[0]
            index = 1 + (word.astype(np.uint64) * np.uint64(2**32 - 1) >> np.uint64(32))
            assert np.array_equal(patterns, samplers.families.cmj.cmj_patterns(index, spp))
            for pattern in patterns:
                for axis in (0, 1):
                    assert sorted((pattern[:, axis] * spp).astype(int)) == list(range(spp))
                assert len({(int(x * m), int(y * q)) for x, y in pattern}) == spp
    import numba
    from samplers.families.cmj_kernel import cmj_point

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
        assert np.array_equal(points(indices, n, m, q), samplers.families.cmj.cmj_patterns(indices, n))


def test_an_nqueens_pattern_is_the_samplers_construction_from_its_words():
    """The sampler's own construction (`samplers.families.nqueens.nqueens_patterns`) from the shift and
    flips of the counter (0, pixel, purpose, 1) and the jitter of (j, pixel, purpose,
    0); every pattern Latin with at most the base's diagonal conflicts, each of the 8
    symmetries and every shift drawn."""
    from samplers.families.nqueens import plain_conflicts

    k0, k1 = samplers.key_words(11)
    pixels = np.arange(400, dtype=np.uint64)
    for spp in (1, 4, 5, 7, 12, 16):
        patterns = _numpy_points("nqueens", 11, pixels, spp, 2)
        base, conflicts = samplers.families.nqueens.nqueens_base(spp)
        w0, w1, w2, _ = samplers.philox4x32(0, pixels, 2, 1, k0, k1)
        shifts = np.stack([bounded(w0, spp), bounded(w1, spp)], axis=1)
        flips = np.stack([(w2.astype(np.uint64) >> np.uint64(29 + b)) & np.uint64(1)
                          for b in range(3)], axis=1)
        words = samplers.philox4x32(np.arange(spp, dtype=np.uint64)[None, :], pixels[:, None],
                                    2, 0, k0, k1)
        jitter = np.stack([word_uniforms(words[0]), word_uniforms(words[1])], -1)
        assert np.array_equal(patterns, samplers.families.nqueens.nqueens_patterns(shifts, flips, jitter))
        for pattern in patterns[:50]:
            cells = (pattern * spp).astype(int)
            for axis in (0, 1):
                assert sorted(cells[:, axis]) == list(range(spp))
            assert plain_conflicts(cells[:, 0], cells[:, 1]) <= conflicts
        if spp >= 4:
            assert len({tuple(f) for f in flips.tolist()}) == 8
            assert len(set(shifts[:, 0].tolist())) == spp
            assert len(set(shifts[:, 1].tolist())) == spp


def test_a_pmj02_pattern_is_the_construction_of_its_53_bit_words():
    """`samplers.families.pmj.pmj02_from_draws` of the draws w0 << 21 | w1 >> 11 and w2 << 21 | w3 >> 11
    of each sample's counter (j, pixel, purpose, 0); every power-of-two prefix a (0, k,
    2)-net."""
    from analysis.audit import net_t

    k0, k1 = samplers.key_words(5)
    for spp in (1, 2, 3, 8, 16, 64):
        patterns = _numpy_points("pmj02", 5, np.arange(30), spp, 3)
        w = samplers.philox4x32(np.arange(spp, dtype=np.uint64)[None, :],
                                np.arange(30, dtype=np.uint64)[:, None], 3, 0, k0, k1)
        w = [np.asarray(x, dtype=np.uint64) for x in w]
        draws = np.stack([(w[0] << np.uint64(21)) | (w[1] >> np.uint64(11)),
                          (w[2] << np.uint64(21)) | (w[3] >> np.uint64(11))], axis=-1)
        assert np.array_equal(patterns, samplers.families.pmj.pmj02_from_draws(draws))
        for pattern in patterns[:10]:
            for m in range(spp.bit_length()):
                digits = (pattern[:2 ** m] * 2 ** m).astype(np.int64)
                assert net_t(digits[:, 0], digits[:, 1], m) == 0


@pytest.mark.parametrize("name", sorted(COUNTS))
@pytest.mark.parametrize("scene_name", ["rect-defocus", "checker-pinhole"])
def test_renders_through_the_patterns_agree_across_engines_and_windows(name, scene_name):
    """A render draws every group through these patterns (the new engine's plan), the
    numpy and compiled engines agree to 1e-12, and a window is, bit for bit, the same
    pixels of the whole render on either engine."""
    scene = raytrace.scene.variant(scene_name, resolution=[20, 12])
    for spp in (1, 4, 16, 12 if name != "pmj02" else 32):
        plan = stream_plan(samplers.resolve(name), "shuffled", sample_groups(scene), spp)
        assert isinstance(plan, Plan)
        assert all(group.pattern is _pattern(name) for group in plan.groups)
        whole = {engine: raytrace.render(scene, name, spp, rng=spp + 7, engine=engine)
                 for engine in ("numpy", "numba")}
        assert np.allclose(whole["numpy"], whole["numba"], rtol=0, atol=1e-12), (name, spp)
        for engine, image in whole.items():
            for x0, y0, x1, y1 in ((3, 2, 11, 9), (0, 0, 1, 1), (19, 5, 20, 12)):
                window = raytrace.render(scene, name, spp, rng=spp + 7, engine=engine,
                                         region=(x0, y0, x1, y1))
                assert np.array_equal(window, image[y0:y1, x0:x1]), (name, spp, engine)
