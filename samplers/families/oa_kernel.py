"""Compiled per-pixel patterns of the orthogonal arrays (`samplers.families.oa`): Bose's array
with its level and fine-offset permutations and jitter from a render's words, number
for number as `samplers.families.oa._stream_points` builds them with `oa_from_permutations`."""

from __future__ import annotations

import math

import numpy as np

from ..kernels._base import ONE_MINUS, jit
from ..kernels._pattern import pattern
from ..kernels._words import bounded_word, pixel_words, shuffle_words, word_uniform


@jit(inline=True)
def _levels(spp):
    """s with s * s = spp (a square: the pattern's tables exist only for those)."""
    s = np.int64(math.sqrt(float(spp)))
    while s * s > spp:
        s -= 1
    while (s + 1) * (s + 1) <= spp:
        s += 1
    return s


@jit(inline=True)
def _oa_pixels(pixels, first, count, spp, dim, purpose, key0, key1, runs, out, multi):
    """The patterns of pixels[first:first + count] into out, the multi-jittered
    variant where ``multi``; ``runs`` (n, 2 dim) is the Bose array beside each run's
    rank in its coarse stratum (`samplers.families.oa._oa_tables`)."""
    s = _levels(spp)
    half = runs.shape[1] // 2
    words = np.empty((4, spp), dtype=np.uint64)
    draws = np.empty((dim, spp), dtype=np.uint64)
    levels = np.empty((dim, max(s, 1)), dtype=np.int64)
    offsets = np.empty((dim, spp), dtype=np.int64)
    n, scale = float(spp), float(s)
    # x / n is x * (1 / n) exactly when n is a power of two (numpy divides)
    inverse = 1.0 / n if spp & (spp - 1) == 0 else 0.0
    inverse_s = 1.0 / scale if s & (s - 1) == 0 else 0.0
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for pair in range((dim + 1) // 2):
            # Philox in a loop of its own (vectorised), then the words sorted out
            pixel_words(p, purpose, pair, spp, key0, key1, words)
            for c in range(2 * pair, min(2 * pair + 2, dim)):
                for i in range(spp):
                    out[c, start + i] = word_uniform(words[c - 2 * pair, i])
                    draws[c, i] = words[2 + c - 2 * pair, i]
        if spp == 1:
            for c in range(dim):
                out[c, start] = min(out[c, start], ONE_MINUS)
            continue
        for c in range(dim):
            # the level permutation's step t reads the draw at run t s, which no offset
            # step reads
            for t in range(s):
                levels[c, t] = t
            for t in range(s - 1, 0, -1):
                r = bounded_word(draws[c, t * s], t + 1)
                held = levels[c, r]
                levels[c, r] = levels[c, t]
                levels[c, t] = held
            if multi:
                for a in range(s):
                    shuffle_words(offsets[c], draws[c], a * s, s)
            for r in range(spp):
                a = runs[r, c]
                coarse = levels[c, a]
                u = out[c, start + r]
                if multi:
                    x = float(coarse * s + offsets[c, a * s + runs[r, half + c]]) + u
                    x = x * inverse if inverse != 0.0 else x / n
                else:
                    x = float(coarse) + u
                    x = x * inverse_s if inverse_s != 0.0 else x / scale
                out[c, start + r] = min(x, ONE_MINUS)


@pattern
def oa_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """Multi-jittered orthogonal array points: the counter (i, pixel, purpose, h) gives
    run i's uniforms in columns 2h, 2h + 1 (words 0, 1) and their Fisher-Yates draws
    (words 2, 3): at run a s + t (t >= 1) step t of coarse stratum a's offset
    permutation, at run t s step t of the column's level permutation."""
    _oa_pixels(pixels, first, count, spp, dim, purpose, key0, key1, ints, out, True)


@pattern
def oa_jittered_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """`oa_pattern`'s jittered variant: each point uniform in its coarse cell (the
    offsets' draws are made and not read)."""
    _oa_pixels(pixels, first, count, spp, dim, purpose, key0, key1, ints, out, False)
