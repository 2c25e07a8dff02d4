"""Compiled pmj02 pattern (`samplers.families.pmj`): a render's words as 53-bit draws, then the
stochastic construction, number for number as the family's numpy pattern
(`samplers.families.pmj._pmj02_pattern`) makes it."""

from __future__ import annotations

import numpy as np

from ..kernels._base import ONE_MINUS
from ..kernels._pattern import pattern
from ..kernels._words import pixel_words

_BITS = 53                              # samplers.families.pmj._BITS
_FULL = np.uint64(2**_BITS - 1)
_SCALE = 1.0 / 2.0**_BITS


@pattern
def pmj02_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """`samplers.families.pmj._pmj02_pattern`, number for number: point j's draws ``w0 << 21 |
    w1 >> 11`` and ``w2 << 21 | w3 >> 11`` of the counter (j, pixel, purpose, 0), then
    each doubling's new point i in the empty sibling stratum of point i ^ ints[d, level]
    (`samplers.families.pmj.pmj02_from_draws`), ints the XOR offsets (2, 32)."""
    words = np.empty((4, spp), dtype=np.uint64)
    # one row a dimension: the doubling's partner reads and new writes stay in one row
    points = np.empty((2, spp), dtype=np.uint64)
    for c in range(count):
        pixel_words(np.uint64(pixels[first + c]), purpose, 0, spp, key0, key1, words)
        for j in range(spp):
            points[0, j] = (words[0, j] << np.uint64(21)) | (words[1, j] >> np.uint64(11))
            points[1, j] = (words[2, j] << np.uint64(21)) | (words[3, j] >> np.uint64(11))
        size, level = 1, 0
        while size < spp:
            new = min(size, spp - size)
            free = np.uint64(_BITS - level - 1)                  # bits below the new stratum
            mask = _FULL >> np.uint64(level + 1)
            for d in range(2):
                xor = ints[d, level]
                for i in range(new):
                    sibling = ((points[d, i ^ xor] >> free) ^ np.uint64(1)) << free
                    points[d, size + i] = sibling | (points[d, size + i] & mask)
            size, level = 2 * size, level + 1
        start = c * spp
        for j in range(spp):
            # below 2^53, so exact through int64: one instruction where uint64 -> float64
            # takes several on AVX2 (`samplers.kernels.word_uniform`)
            out[0, start + j] = min(np.float64(np.int64(points[0, j])) * _SCALE, ONE_MINUS)
            out[1, start + j] = min(np.float64(np.int64(points[1, j])) * _SCALE, ONE_MINUS)
