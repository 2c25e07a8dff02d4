"""A render's random numbers as pure functions of (render key, pixel, sample, purpose).

Every random number of a render is a Philox4x32-10 word (`samplers.philox4x32`) of
the counter (sample index, flat pixel index, purpose, 0) under the render's 64-bit key,
which `render` draws once from its ``rng``. A pixel's samples therefore depend on
nothing but the key and the pixel: not on the chunk it falls in, the thread that
traces it, the engine, or which window of the image is rendered (`render(region=)`).

Samplers whose `samplers.CompiledForm` has the 'strata' layout (uniform, jittered) are
drawn this way in full, inside the compiled kernel as here in numpy:

- purpose 0, words 0-3: the uniforms of the pixel x, pixel y, lens u and lens v
  coordinates of sample j;
- purpose 1, word 0: the time uniform of sample j; words 1 and 2 at sample i: the
  Fisher-Yates draws at step i of the lens and of the time padding permutation.

A stratified group's coordinate of sample j is ``(u_j + cell) / count`` with its cell
in C order of the group's grid (`samplers.jittered` places point i in cell i); the lens
and time groups take the cell of sample ``order[j]`` of their padding permutation.
Pairing uniform j with a permuted cell gives the padded pattern in distribution (each
cell still holds one independent uniform point) with one Philox call a sample.
Permutations are Fisher-Yates over ``bounded`` words: uniform over all permutations to
within a relative 2^-32 x spp per step (Lemire's multiply-shift, no rejection).

Any other sampler draws from a numpy Generator per tile of `tile_pixels(spp)` pixels
(`tile_generator`: the SeedSequence child (key, tile)): a stream per tile, fixed by
the key and the tile's index alone, so those renders are local too (a window renders
the tiles it touches).
"""

from __future__ import annotations

import numpy as np

from samplers import ONE_MINUS, bounded, key_words, philox4x32, word_uniforms

PURPOSE_COORDINATES, PURPOSE_EXTRA = 0, 1
#: the largest tile of the numpy-drawn samplers, in pixels (consecutive flat indices)
TILE_MAX = 4096
# rays a tile holds at most (beyond one pixel's spp): a render's chunk, so a numpy
# sampler is called as often as before tiles (each call costs tens of microseconds)
TILE_RAYS = 1 << 16


def render_key(gen):
    """The render's 64-bit Philox key, drawn once from the Generator ``gen``."""
    return int(gen.integers(0, 2 ** 64, dtype=np.uint64))


def tile_pixels(spp):
    """Pixels per tile for numpy-drawn samplers: a power of two, at most TILE_MAX,
    ``TILE_RAYS // spp`` or fewer (one pixel at least). A function of spp alone, so a
    pixel's tile does not depend on chunking, workers or the window rendered."""
    fit = max(1, min(TILE_MAX, TILE_RAYS // spp))
    return 1 << (fit.bit_length() - 1)


def tile_generator(key, tile):
    """The numpy Generator of tile number ``tile`` of the render keyed ``key``: PCG64
    from the SeedSequence (key, spawn key (tile,)), as ``SeedSequence(key).spawn``
    makes its children (numpy's Philox would do, at half PCG64's speed in the draws)."""
    return np.random.default_rng(np.random.SeedSequence(key, spawn_key=(int(tile),)))


def _words(key, pixels, spp, purpose):
    """(4, P, spp) words of purpose ``purpose`` for every sample of ``pixels``."""
    k0, k1 = key_words(key)
    samples = np.arange(spp, dtype=np.uint64)[None, :]
    where = np.asarray(pixels, dtype=np.uint64)[:, None]
    return np.stack(philox4x32(samples, where, purpose, 0, k0, k1))


def stream_orders(key, pixels, spp, word):
    """(P, spp) padding permutations of ``pixels``: Fisher-Yates (i = spp-1 .. 1, swap i
    with ``bounded(word_i, i + 1)``) over word ``word`` of purpose 1 (1: lens, 2: time)."""
    draws = _words(key, pixels, spp, PURPOSE_EXTRA)[word]
    orders = np.tile(np.arange(spp), (len(pixels), 1))
    rows = np.arange(len(pixels))
    for i in range(spp - 1, 0, -1):
        j = bounded(draws[:, i], i + 1).astype(np.intp)
        held = orders[rows, j]
        orders[rows, j] = orders[:, i]
        orders[:, i] = held
    return orders


def stream_samples(key, pixels, spp, tables, columns_used, permute):
    """(P, spp, d) camera samples of ``pixels`` from the render's streams, the kernel's
    five columns (pixel x, y, lens u, v, time) restricted to ``columns_used``.

    ``tables`` are `raytrace._compiled.strata_tables` (stratified, cells (5, spp),
    counts (5,), scales (5,)); ``permute`` says whether the lens and the time group
    are reordered by their padding permutations (strategy 'shuffled')."""
    stratified, cells, counts, _ = tables
    coords = _words(key, pixels, spp, PURPOSE_COORDINATES)
    extra = _words(key, pixels, spp, PURPOSE_EXTRA) if 4 in columns_used else None
    identity = np.tile(np.arange(spp), (len(pixels), 1))
    lens_order = stream_orders(key, pixels, spp, 1) if permute[0] else identity
    time_order = stream_orders(key, pixels, spp, 2) if permute[1] else identity
    out = np.empty((len(pixels), spp, len(columns_used)))
    for k, column in enumerate(columns_used):
        words = coords[column] if column < 4 else extra[0]
        u = word_uniforms(words)
        if stratified:
            order = lens_order if column in (2, 3) else time_order if column == 4 else identity
            # numpy divides where the kernel may multiply by an exact reciprocal: the
            # same value for the power-of-two counts it does that for
            u = (u + cells[column][order]) / counts[column]
        out[..., k] = np.minimum(u, ONE_MINUS)
    return out
