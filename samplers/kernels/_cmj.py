"""Compiled correlated multi-jittered points (Kensler 2013), one point at a time, as
`samplers._cmj` builds them (see `samplers.kernels`)."""

from __future__ import annotations

import numpy as np

from ._base import _EIGHT, _FOUR, _MASK32, _ONE, _TWO, _U, ONE_MINUS, jit

_K = (np.uint64(0xE170893D), np.uint64(0x0929EB3F), np.uint64(0x6935FA69), np.uint64(0x74DCB303),
      np.uint64(0x9E501CC3), np.uint64(0xC860A3DF))
_R = (np.uint64(0xB36534E5), np.uint64(0x93FC4795), np.uint64(0xDF6E307F))
_CMJ = (np.uint64(0x51633E2D), np.uint64(0xA511E9B3), np.uint64(0x63D83595), np.uint64(0xA399D265),
        np.uint64(0x711AD6A5))


@jit(inline=True)
def _kensler_round(i, p, w):
    """One pass of `samplers._cmj._hash_round` on 32-bit values held in uint64."""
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
    """`samplers._cmj.permute` of one index: Kensler's hashed permutation of
    range(length) by cycle walking."""
    if length == 1:
        return _U(0)
    w = _ONE                                # all ones up to the top bit of length - 1
    while w < _U(length - 1):
        w = (w << _ONE) | _ONE
    out = _kensler_round(index, pattern, w)
    while out >= _U(length):
        out = _kensler_round(out, pattern, w)
    return ((out + pattern) & _MASK32) % _U(length)


@jit(inline=True)
def kensler_randfloat(index, pattern):
    """`samplers._cmj.randfloat` of one index: Kensler's hashed uniform, i / 2^32."""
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
    return float(i) * (1.0 / 4294967296.0)


@jit(inline=True)
def cmj_point(j, n, m, q, pattern):
    """Point ``j`` (x, y) of `samplers.cmj`'s pattern of index ``pattern`` (in [1, 2^32))
    on the m x q grid, number for number as `samplers._cmj._cmj_build` makes it."""
    p = _U(pattern)
    s = kensler_permute(_U(j), n, (p * _CMJ[0]) & _MASK32)
    column, row = s % _U(m), s // _U(m)
    sx = kensler_permute(column, m, (p * _CMJ[1]) & _MASK32)
    sy = kensler_permute(row, q, (p * _CMJ[2]) & _MASK32)
    jx = kensler_randfloat(s, (p * _CMJ[3]) & _MASK32)
    jy = kensler_randfloat(s, (p * _CMJ[4]) & _MASK32)
    x = (float(column) + (float(sy) + jx) / q) / m
    y = (float(row) + (float(sx) + jy) / m) / q
    return min(x, ONE_MINUS), min(y, ONE_MINUS)
