"""Compiled correlated multi-jittered points (Kensler 2013), one point at a time, as
`samplers.families.cmj` builds them (see `samplers.kernels`), and cmj's per-pixel pattern
(`cmj_pattern`, the compiled half of `samplers.families.cmj._cmj_pattern`, compiled on first
use)."""

from __future__ import annotations

import numpy as np

from ..kernels._base import _EIGHT, _FOUR, _MASK32, _ONE, _TWO, _U, ONE_MINUS, jit, philox4x32_words
from ..kernels._pattern import pattern

_K = (np.uint64(0xE170893D), np.uint64(0x0929EB3F), np.uint64(0x6935FA69), np.uint64(0x74DCB303),
      np.uint64(0x9E501CC3), np.uint64(0xC860A3DF))
_R = (np.uint64(0xB36534E5), np.uint64(0x93FC4795), np.uint64(0xDF6E307F))
_CMJ = (np.uint64(0x51633E2D), np.uint64(0xA511E9B3), np.uint64(0x63D83595), np.uint64(0xA399D265),
        np.uint64(0x711AD6A5))


@jit(inline=True)
def _kensler_round(i, p, w):
    """One pass of `samplers.families.cmj._hash_round` on 32-bit values held in uint64."""
    i ^= p
    i = (i * _K[0]) & _MASK32
    i ^= p >> np.uint64(16)
    i ^= (i & w) >> _FOUR
    i ^= p >> _EIGHT
    i = (i * _K[1]) & _MASK32
    i ^= p >> np.uint64(23)
    i ^= (i & w) >> _ONE
    i = (i * (_ONE | (p >> np.uint64(27)))) & _MASK32
    i = (i * _K[2]) & _MASK32
    i ^= (i & w) >> np.uint64(11)
    i = (i * _K[3]) & _MASK32
    i ^= (i & w) >> _TWO
    i = (i * _K[4]) & _MASK32
    i ^= (i & w) >> _TWO
    i = (i * _K[5]) & _MASK32
    i &= w
    return i ^ (i >> np.uint64(5))


@jit(inline=True)
def kensler_permute(index, length, pattern):
    """`samplers.families.cmj.permute` of one index: Kensler's hashed permutation of
    range(length) by cycle walking."""
    if length == 1:
        return _U(0)
    return _kensler_walk(index, length, pattern, _kensler_mask(length))


@jit(inline=True)
def _kensler_mask(length):
    """All ones up to the top bit of length - 1 (`samplers.families.cmj._mask_for`), length >= 2."""
    w = _ONE
    while w < _U(length - 1):
        w = (w << _ONE) | _ONE
    return w


@jit(inline=True)
def _kensler_walk(index, length, pattern, w):
    """`kensler_permute` for length >= 2 with its mask ``w`` given: a pattern's loop
    over its points finds the mask once, where the permutation would search it a point."""
    out = _kensler_round(index, pattern, w)
    while out >= _U(length):
        out = _kensler_round(out, pattern, w)
    return ((out + pattern) & _MASK32) % _U(length)


@jit(inline=True)
def kensler_randfloat(index, pattern):
    """`samplers.families.cmj.randfloat` of one index: Kensler's hashed uniform, i / 2^32."""
    i = index ^ pattern
    i ^= i >> np.uint64(17)
    i ^= i >> np.uint64(10)
    i = (i * _R[0]) & _MASK32
    i ^= i >> np.uint64(12)
    i ^= i >> np.uint64(21)
    i = (i * _R[1]) & _MASK32
    i ^= _R[2]
    i ^= i >> np.uint64(17)
    i = (i * (_ONE | (pattern >> np.uint64(18)))) & _MASK32
    # through int64 (exact below 2^32): uint64 -> float64 takes several instructions on AVX2
    return np.float64(np.int64(i)) * (1.0 / 4294967296.0)


@jit(inline=True)
def _cmj_xy(s, column, row, sx, sy, m, q, x_seed, y_seed):
    """The point of stratum ``s`` (column, row) with sub-cell shuffles (sx, sy), jittered
    by Kensler's hashed floats under the seeds: `samplers.families.cmj._cmj_build`'s formula."""
    jx = kensler_randfloat(s, x_seed)
    jy = kensler_randfloat(s, y_seed)
    x = (float(column) + (float(sy) + jx) / q) / m
    y = (float(row) + (float(sx) + jy) / m) / q
    return min(x, ONE_MINUS), min(y, ONE_MINUS)


@jit(inline=True)
def cmj_point(j, n, m, q, pattern):
    """Point ``j`` (x, y) of `samplers.cmj`'s pattern of index ``pattern`` (in [1, 2^32))
    on the m x q grid, number for number as `samplers.families.cmj._cmj_build` makes it."""
    p = _U(pattern)
    s = kensler_permute(_U(j), n, (p * _CMJ[0]) & _MASK32)
    column, row = s % _U(m), s // _U(m)
    sx = kensler_permute(column, m, (p * _CMJ[1]) & _MASK32)
    sy = kensler_permute(row, q, (p * _CMJ[2]) & _MASK32)
    return _cmj_xy(s, column, row, sx, sy, m, q, (p * _CMJ[3]) & _MASK32, (p * _CMJ[4]) & _MASK32)


@jit(inline=True)
def _shuffle_table(table, length, pattern):
    """table[i] = `kensler_permute` (i, length, pattern) for i < length."""
    if length == 1:
        table[0] = _U(0)
        return
    w = _kensler_mask(length)
    for i in range(length):
        table[i] = _kensler_walk(_U(i), length, pattern, w)


@jit(inline=True)
def _sample_order(order, spp, seed, mask):
    """order[j] = `kensler_permute` (j, spp, seed) for j < spp (spp >= 2, ``mask`` its
    `_kensler_mask`), in passes: one hash round for every j (a loop without the walk's
    branch, which LLVM can vectorise), the cycle walk of the values that fell outside
    (never for a power of two: the round maps [0, mask] into itself), then ``(out +
    seed) mod 2^32 mod spp`` from the two residues taken once (seed mod spp, 2^32 mod
    spp) instead of a division a sample."""
    for j in range(spp):
        order[j] = _kensler_round(_U(j), seed, mask)
    if mask + _ONE != _U(spp):
        for j in range(spp):
            while order[j] >= _U(spp):
                order[j] = _kensler_round(order[j], seed, mask)
    n = np.int64(spp)
    seed_residue = np.int64(seed % _U(spp))
    wrap_residue = np.int64((_MASK32 % _U(spp) + _ONE) % _U(spp))     # 2^32 mod spp
    first_wrapping = _MASK32 + _ONE - seed            # out + seed wraps past 2^32 from here
    for j in range(spp):
        # out + seed - [wrapped] 2^32 is congruent to this, which lies in (-spp, 2 spp)
        v = np.int64(order[j]) + seed_residue
        if order[j] >= first_wrapping:
            v -= wrap_residue
        if v < 0:
            v += n
        elif v >= n:
            v -= n
        order[j] = _U(v)


def _uncompiled_cmj_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """`samplers.families.cmj._cmj_pattern`, number for number: each pixel's pattern index
    ``1 + bounded(w, 2**32 - 1)`` from word 0 of the counter (0, pixel, purpose, 0),
    then `cmj_point`'s construction of every point on the m x q grid ints[0] = (m, q).

    The numbers are `cmj_point`'s, the work not: the sub-cell shuffles hashed once a
    pixel, the sample order in passes (`_sample_order`) and, for power-of-two grids, no
    division: 6.5 against 13.2 ns a point at 16 spp, 4.2 against 12.4 at 256, where
    `cmj_point` a point at a time made the same points (AMD EPYC, one thread)."""
    m, q = ints[0, 0], ints[0, 1]
    indices = np.empty(count, dtype=np.uint64)
    # the block's Philox calls in a loop of nothing else, which LLVM vectorises
    for c in range(count):
        w0, _, _, _ = philox4x32_words(_U(0), _U(pixels[first + c]), _U(purpose), _U(0),
                                       key0, key1)
        indices[c] = _ONE + ((w0 * _MASK32) >> np.uint64(32))
    # the sub-cell shuffles take only m and q distinct values a pattern (sx of a point's
    # column, sy of its row): hashed once a pixel, not twice a point
    column_shuffle = np.empty(m, dtype=np.uint64)
    row_shuffle = np.empty(q, dtype=np.uint64)
    order = np.zeros(spp, dtype=np.uint64)
    # y / m is y * (1 / m) exactly when m is a power of two (numpy divides)
    inverse_m = 1.0 / m if m & (m - 1) == 0 else 0.0
    inverse_q = 1.0 / q if q & (q - 1) == 0 else 0.0
    # a power-of-two m splits a point's stratum into column and row by a mask and a shift
    column_mask = _U(m - 1) if m & (m - 1) == 0 else _U(0)
    row_shift = _U(0)
    while (_ONE << row_shift) < _U(m):
        row_shift += _ONE
    mask = _kensler_mask(spp) if spp > 1 else _U(0)
    for c in range(count):
        p = indices[c]
        _shuffle_table(column_shuffle, m, (p * _CMJ[1]) & _MASK32)
        _shuffle_table(row_shuffle, q, (p * _CMJ[2]) & _MASK32)
        if spp > 1:
            _sample_order(order, spp, (p * _CMJ[0]) & _MASK32, mask)
        x_seed, y_seed = (p * _CMJ[3]) & _MASK32, (p * _CMJ[4]) & _MASK32
        start = c * spp
        if inverse_m != 0.0 and inverse_q != 0.0:
            # the grid of every power-of-two spp: no division left in the loop
            for j in range(spp):
                s = order[j]
                column, row = s & column_mask, s >> row_shift
                jx, jy = kensler_randfloat(s, x_seed), kensler_randfloat(s, y_seed)
                sx = np.float64(np.int64(column_shuffle[column]))
                sy = np.float64(np.int64(row_shuffle[row]))
                x = (np.float64(np.int64(column)) + (sy + jx) * inverse_q) * inverse_m
                y = (np.float64(np.int64(row)) + (sx + jy) * inverse_m) * inverse_q
                out[0, start + j] = min(x, ONE_MINUS)
                out[1, start + j] = min(y, ONE_MINUS)
            continue
        for j in range(spp):
            s = order[j]
            column, row = s % _U(m), s // _U(m)
            out[0, start + j], out[1, start + j] = _cmj_xy(s, column, row, column_shuffle[column],
                                                           row_shuffle[row], m, q, x_seed, y_seed)


#: the compiled pattern (`samplers.kernels.pattern`)
cmj_pattern = pattern(_uncompiled_cmj_pattern)
