"""zsobol: one Owen-scrambled Sobol sequence over the screen in Morton order."""

import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import samplers
from analysis.audit import net_t
from raytrace import load_scene, render
from samplers.families.zsobol import permute_digits

from test_owen import integrands, z_scores


def _grid(side):
    return np.stack(np.meshgrid(np.arange(side), np.arange(side), indexing="xy"), -1).reshape(-1, 2)


@settings(max_examples=25, deadline=None)
@given(log2n=st.integers(0, 6), seed=st.integers(0, 2**32))
def test_every_pixel_and_every_aligned_block_of_pixels_is_a_net(log2n, seed):
    n, side = 2**log2n, 8
    points = samplers.zsobol(n, 4, rng=seed, batch=side * side, pixels=_grid(side), resolution=(side, side))
    image = points.reshape(side, side, n, 4)
    for block in (1, 2, 4):                       # a pixel, 2 x 2 and 4 x 4 pixels
        m = log2n + 2 * (block.bit_length() - 1)
        for by in range(0, side, block):
            for bx in range(0, side, block):
                pts = image[by:by + block, bx:bx + block].reshape(-1, 4)
                for pair in ((0, 1), (2, 3)):
                    digits = np.floor(pts[:, pair] * 2**m).astype(np.int64)
                    assert net_t(digits[:, 0], digits[:, 1], m) == 0, (block, by, bx, pair)


def test_digit_permutation_is_a_bijection_on_aligned_blocks():
    index = np.arange(2**10, dtype=np.uint64)
    for bits, seed in ((10, 3), (9, 7)):
        out = permute_digits(index[: 2**bits], bits, seed)
        assert np.array_equal(np.sort(out), index[: 2**bits])
        # each aligned block of 4^k (2 x 4^k for an odd number of bits) maps onto one
        for size in ((4, 16) if bits % 2 == 0 else (2, 8, 32)):
            blocks = out.reshape(-1, size) // size
            assert np.all(blocks == blocks[:, :1])


@settings(max_examples=25, deadline=None)
@given(log2n=st.integers(0, 5), dim=st.integers(2, 5), seed=st.integers(0, 2**32))
def test_joint_blocks_have_the_t_values_of_sobols_first_block(log2n, dim, seed):
    """zsobol-joint: every pixel and every aligned block of pixels is an aligned block
    of one dim-dimensional Sobol sequence (scrambled), so each pair of dimensions has
    the t-value of the first 2^m Sobol points in that pair, dimensions (0, 1) t = 0."""
    from samplers.families.owen import sobol_base

    n, side = 2**log2n, 8
    points = samplers.zsobol_joint(n, dim, rng=seed, batch=side * side, pixels=_grid(side),
                                   resolution=(side, side))
    image = points.reshape(side, side, n, dim)
    pairs = [(a, b) for a in range(dim) for b in range(a + 1, dim)]
    for block in (1, 2, 4):
        m = log2n + 2 * (block.bit_length() - 1)
        first = sobol_base(2**m, dim)[0].astype(np.int64) >> (32 - m) if m else np.zeros((1, dim), np.int64)
        expected = {pair: net_t(first[:, pair[0]], first[:, pair[1]], m) for pair in pairs}
        assert expected[(0, 1)] == 0
        for by in range(0, side, block):
            for bx in range(0, side, block):
                pts = image[by:by + block, bx:bx + block].reshape(-1, dim)
                digits = np.floor(pts * 2**m).astype(np.int64)
                for pair in pairs:
                    assert net_t(digits[:, pair[0]], digits[:, pair[1]], m) == expected[pair], (block, pair)


@pytest.mark.parametrize("name", ["zsobol", "zsobol-joint", "zsobol-plain"])
def test_renders_are_the_same_on_both_engines_and_for_any_chunking(name):
    scene = load_scene("rect-defocus")
    a = render(scene, name, 4, strategy="joint", rng=1, engine="numpy")
    assert np.array_equal(a, render(scene, name, 4, strategy="joint", rng=1, engine="numba"))
    assert np.array_equal(a, render(scene, name, 4, strategy="joint", rng=1, workers=1, chunk_rays=999))
    assert not np.array_equal(a, render(scene, name, 4, strategy="joint", rng=2))


def test_bad_input():
    with pytest.raises(ValueError, match="use strategy='joint'"):
        render("rect-defocus", "zsobol", 4)
    with pytest.raises(ValueError, match="power of two for sampler 'zsobol'"):
        samplers.zsobol(12)
    with pytest.raises(ValueError, match="power of two for sampler 'zsobol-joint'"):
        samplers.zsobol_joint(12)
    with pytest.raises(ValueError, match="use strategy='joint'"):
        render("rect-defocus", "zsobol-joint", 4)
    with pytest.raises(ValueError, match="at most 2\\^32 samples"):
        samplers.zsobol(256, batch=1, pixels=[[0, 0]], resolution=(8192, 8192))
    with pytest.raises(ValueError, match="inside resolution"):
        samplers.zsobol(4, batch=1, pixels=[[9, 0]], resolution=(8, 8))


def test_void_and_cluster_mask_is_a_permutation_of_ranks_and_blue():
    from samplers import void_and_cluster

    mask = void_and_cluster(64, 0)
    assert np.array_equal(np.sort(mask.ravel()), (np.arange(4096) + 0.5) / 4096)
    power = np.abs(np.fft.fft2(mask - mask.mean())) ** 2
    radius = np.hypot(np.fft.fftfreq(64)[:, None], np.fft.fftfreq(64)[None, :])
    low = power[(radius > 0) & (radius < 0.125)].mean() / power[radius > 0].mean()
    assert low < 0.01                        # white noise: 1
    assert not np.array_equal(mask, void_and_cluster(64, 1))


def test_dithered_shifts_one_pattern_per_pixel_and_renders_alike_everywhere():
    pixels = np.array([[0, 0], [1, 0], [5, 9]])
    p = samplers.dithered(8, 2, rng=4, batch=3, pixels=pixels)
    differences = (p[1] - p[0]) % 1.0              # the same shift for every point
    assert np.allclose(differences, differences[0], atol=1e-12)
    scene = load_scene("rect-defocus")
    a = render(scene, "dithered", 4, strategy="joint", rng=1, engine="numpy")
    assert np.array_equal(a, render(scene, "dithered", 4, strategy="joint", rng=1, engine="numba",
                                    chunk_rays=777))


# pbrt-v4's own ZSobol points (tests/data/README.md) as the oracle for what the
# construction does to errors: the per-pixel error variance and the variance of sums
# over aligned 2 x 2 and 4 x 4 blocks of pixels (what moves error off the low
# frequencies). These do not depend on which digit permutations a hash picks, which
# pbrt fixes per dimension and samplab draws per image, so any seed is comparable.
PBRT_POINTS = Path(__file__).parents[1] / "data" / "pbrt_zsobol.npz"


def _block_statistics(images):
    """(seeds, k): per seed and test function, the mean squared pixel error and the mean
    squared error of sums over aligned 2 x 2 and 4 x 4 pixel blocks (over b^2)."""
    columns = []
    table = integrands()
    for f, exact in (table[name] for name in ("x edge", "slanted edge", "gaussian")):
        error = f(images).mean(axis=3) - exact                       # (seeds, 8, 8)
        columns.append((error**2).mean(axis=(1, 2)))
        for b in (2, 4):
            sums = error.reshape(-1, 8 // b, b, 8 // b, b).sum(axis=(2, 4))
            columns.append((sums**2).mean(axis=(1, 2)) / b**2)
    return np.stack(columns, axis=1)


def _samplab_images(name, spp, seeds):
    out = []
    for seed in range(seeds):
        if name == "zsobol":
            p = samplers.zsobol(spp, 2, rng=10_000 + seed, batch=64, pixels=_grid(8), resolution=(8, 8))
        else:
            p = samplers.get(name)(spp, 2, rng=10_000 + seed, batch=64)
        out.append(p.reshape(8, 8, spp, 2))
    return np.array(out)


@pytest.mark.parametrize("spp", [1, 2, 4])
def test_errors_match_pbrt_v4s_own_zsobol_points(spp):
    pbrt = (np.load(PBRT_POINTS)[f"spp{spp}"] + 0.5) / 65536.0
    reference = _block_statistics(pbrt)
    z = z_scores(_block_statistics(_samplab_images("zsobol", spp, 256)), reference)
    assert np.all(np.abs(z) < 4.5), np.round(z, 1)
    # the comparison has power: independent per-pixel patterns are told apart
    z_independent = z_scores(_block_statistics(_samplab_images("sobol-owen", spp, 256)), reference)
    assert np.max(np.abs(z_independent)) > 10, np.round(z_independent, 1)


@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(["zsobol", "zsobol-joint", "dithered"]), log2n=st.integers(0, 9),
       dim=st.integers(1, 6), columns=st.integers(1, 20000), rows=st.integers(1, 200),
       count=st.integers(1, 40), seed=st.integers(0, 2**63))
def test_the_compiled_screen_forms_build_the_numpy_patterns(name, log2n, dim, columns, rows, count,
                                                            seed):
    """The 'screen' forms (samplers.families.screen_kernel.zsobol_points, dithered_points) against the
    numpy samplers, bit for bit, for any pixels of any image size the sampler takes."""
    entry, n = samplers.info(name), 1 << log2n
    gen = np.random.default_rng(seed)
    flat = gen.integers(0, columns * rows, count)
    screen = {"pixels": np.stack([flat % columns, flat // columns], axis=1),
              "resolution": (columns, rows)}
    try:
        expected = entry.function(n, dim, rng=seed, batch=count, **screen)
    except ValueError as exc:          # more than 2^32 indices: the form says the same
        with pytest.raises(ValueError, match=re.escape(str(exc))):
            entry.compiled.points(np.random.default_rng(seed), count, n, dim, **screen)
        return
    got = entry.compiled.points(np.random.default_rng(seed), count, n, dim, **screen)
    assert np.array_equal(got, expected)


def _is_net(points, m):
    """(0, m, 2)-net by counting: every elementary box of area 2^-m, of every shape
    2^-i x 2^-(m - i), holds exactly one of the 2^m points."""
    for i in range(m + 1):
        cells = (np.floor(points[:, 0] * 2 ** i).astype(np.int64) * 2 ** (m - i)
                 + np.floor(points[:, 1] * 2 ** (m - i)).astype(np.int64))
        if len(np.unique(cells)) != len(points):
            return False
    return True


@settings(max_examples=20, deadline=None)
@given(log2n=st.integers(0, 5), seed=st.integers(0, 2**32))
def test_the_plain_z_order_makes_every_aligned_pixel_block_a_net_of_the_sequence(log2n, seed):
    """zsobol-plain: pixel m's points are block m of one scrambled Sobol sequence, so every
    aligned 2^k x 2^k block of pixels is a (0, m, 2)-net in dimensions (0, 1) (counted box
    by box here), and a pixel's points depend on its Morton index and the image's seed alone."""
    n, side = 2 ** log2n, 8
    points = samplers.zsobol_plain(n, 3, rng=seed, batch=side * side, pixels=_grid(side),
                                   resolution=(side, side))
    image = points.reshape(side, side, n, 3)
    for block in (1, 2, 4, 8):
        m = log2n + 2 * (block.bit_length() - 1)
        for by in range(0, side, block):
            for bx in range(0, side, block):
                assert _is_net(image[by:by + block, bx:bx + block].reshape(-1, 3)[:, :2], m)
    other = samplers.zsobol_plain(n, 3, rng=seed, batch=1, pixels=[[0, 0]], resolution=(side, side))
    assert np.array_equal(other[0], image[0, 0])
