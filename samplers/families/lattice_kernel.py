"""Compiled per-pixel pattern of the shifted tables (`samplers.families.lattice`: lattice,
kronecker): the sampler's unshifted points moved mod 1 by a shift from a render's
words, number for number as `samplers.families.lattice._shifted_pattern` makes them with
`shifted_points`."""

from __future__ import annotations

import numpy as np

from ..kernels._base import ONE_MINUS, philox4x32_words
from ..kernels._pattern import pattern

_ZERO = np.uint64(0)
_FIXED = np.uint64((1 << 53) - 1)          # samplers.families.lattice: 53-bit fixed point
_FIXED_SCALE = 2.0 ** -53


@pattern
def shifted_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """The table ``ints`` (spp, dim), 53-bit integers, plus one shift a dimension mod
    2^53: dimension d's is ``w0 << 21 | w1 >> 11`` of the counter (0, pixel, purpose,
    d)."""
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for d in range(dim):
            w0, w1, _, _ = philox4x32_words(_ZERO, p, np.uint64(purpose), np.uint64(d), key0, key1)
            shift = (w0 << np.uint64(21)) | (w1 >> np.uint64(11))
            for i in range(spp):
                fixed = (np.uint64(ints[i, d]) + shift) & _FIXED
                # through int64: the same double (below 2^53), one instruction on AVX2
                out[d, start + i] = min(float(np.int64(fixed)) * _FIXED_SCALE, ONE_MINUS)
