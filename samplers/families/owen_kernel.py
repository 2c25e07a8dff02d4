"""Compiled per-pixel pattern of Owen-scrambled Sobol (`samplers.families.owen`): the fixed
Sobol digits scrambled by seeds from a render's words, number for number as
`samplers.families.owen._owen_pattern` makes them with `_owen_build`."""

from __future__ import annotations

import numpy as np

from ..kernels._base import owen_coordinate, philox4x32_words
from ..kernels._pattern import pattern

_ZERO = np.uint64(0)


@pattern
def owen_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """`owen_coordinate` of the digits ``ints`` (spp, dim): dimension d's seed is word
    d % 4 of the counter (0, pixel, purpose, d // 4)."""
    seeds = np.empty(dim + 3, dtype=np.uint64)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for extra in range((dim + 3) // 4):
            w0, w1, w2, w3 = philox4x32_words(_ZERO, p, np.uint64(purpose), np.uint64(extra),
                                              key0, key1)
            seeds[4 * extra] = w0
            seeds[4 * extra + 1] = w1
            seeds[4 * extra + 2] = w2
            seeds[4 * extra + 3] = w3
        for d in range(dim):
            seed = seeds[d]
            for j in range(spp):
                out[d, start + j] = owen_coordinate(np.uint64(ints[j, d]), seed)
