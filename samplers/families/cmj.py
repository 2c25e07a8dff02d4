"""Correlated multi-jittered sampling (Kensler 2013), vectorised on uint32."""

from __future__ import annotations

import numpy as np

from .._factor import balanced_factors
from .._pattern import StreamPattern
from .._source import CompiledForm
from .._streams import bounded, stream_words
from .._validate import as_generator, check_batch, check_dim_allowed, check_int, finish

_U32 = np.uint32


def _mask_for(length: int) -> np.uint32:
    """All ones up to the highest bit of ``length - 1`` (w in the paper), length >= 2."""
    return _U32((1 << (length - 1).bit_length()) - 1)


def _hash_round(i: np.ndarray, p: np.ndarray, w: np.uint32) -> np.ndarray:
    """One pass of Kensler's invertible hash on the low bits selected by ``w``."""
    i = i ^ p
    low = np.empty_like(i)           # one scratch array for every (i & w) >> k

    def fold(shift):
        np.bitwise_and(i, w, out=low)
        np.right_shift(low, _U32(shift), out=low)
        np.bitwise_xor(i, low, out=i)
    i *= _U32(0xE170893D)
    i ^= p >> _U32(16)
    fold(4)
    i ^= p >> _U32(8)
    i *= _U32(0x0929EB3F)
    i ^= p >> _U32(23)
    fold(1)
    i *= _U32(1) | (p >> _U32(27))
    i *= _U32(0x6935FA69)
    fold(11)
    i *= _U32(0x74DCB303)
    fold(2)
    i *= _U32(0x9E501CC3)
    fold(2)
    i *= _U32(0xC860A3DF)
    i &= w
    np.right_shift(i, _U32(5), out=low)
    i ^= low
    return i


def permute(index: np.ndarray, length: int, pattern: np.ndarray) -> np.ndarray:
    """Kensler's hashed permutation of ``range(length)``, by cycle walking.

    ``index`` (uint32, values below ``length``) and ``pattern`` (uint32) broadcast;
    for a fixed pattern the map index -> result is a bijection of range(length).
    """
    index, pattern = np.broadcast_arrays(np.asarray(index, _U32), np.asarray(pattern, _U32))
    if length == 1:
        return np.zeros(index.shape, _U32)
    w = _mask_for(length)
    out = _hash_round(index, pattern, w)
    todo = np.flatnonzero(out >= length)
    flat, flat_p = out.reshape(-1), pattern.reshape(-1)
    # The hash is a bijection of [0, w]; re-hashing values that fell outside
    # [0, length) walks each cycle until it re-enters, keeping a bijection.
    while todo.size:
        flat[todo] = _hash_round(flat[todo], flat_p[todo], w)
        todo = todo[flat[todo] >= length]
    return (out + pattern) % _U32(length)


def randfloat(index: np.ndarray, pattern: np.ndarray) -> np.ndarray:
    """Kensler's hashed uniform in [0, 1), returned in double precision (i / 2**32)."""
    pattern = np.asarray(pattern, _U32)
    i = np.asarray(index, _U32) ^ pattern
    low = np.empty_like(i)

    def fold(shift):
        np.right_shift(i, _U32(shift), out=low)
        np.bitwise_xor(i, low, out=i)
    fold(17)
    fold(10)
    i *= _U32(0xB36534E5)
    fold(12)
    fold(21)
    i *= _U32(0x93FC4795)
    i ^= _U32(0xDF6E307F)
    fold(17)
    i *= _U32(1) | (pattern >> _U32(18))
    return i * (1.0 / 2.0**32)


def cmj(n, dim=2, *, rng=None, batch=None):
    """Correlated multi-jittered points (Kensler 2013).

    Multi-jittered on the ``m x q`` grid (``m * q = n``, closest to square), but the
    sub-cell shuffle is one permutation shared by all columns (and one by all rows),
    computed by Kensler's hash with cycle walking; the jitter is hashed too, and the
    sample order is permuted as in the paper's final listing. Each pattern draws
    its pattern index from ``rng`` in ``[1, 2**32)``: index 0 would make every
    derived seed ``p * constant`` zero, so the x and y jitter and both permutations
    would be identical.

    Parameters
    ----------
    n : int
        Points per pattern, ``1 <= n < 2**32``.
    dim : int, optional
        Must be 2.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.

    Returns
    -------
    ndarray
        ``(n, 2)`` float64 in [0, 1), or ``(batch, n, 2)``.

    Notes
    -----
    Jitter has 32 bits of resolution (``i / 2**32``) rather than the paper's float.

    References
    ----------
    .. [1] A. Kensler, "Correlated multi-jittered sampling", Pixar Technical Memo
       13-01, 2013.

    Examples
    --------
    >>> p = cmj(16, rng=0)
    >>> sorted((p[:, 1] * 16).astype(int).tolist()) == list(range(16))
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    check_dim_allowed(dim, (2,), "cmj")
    if n >= 2**32:
        raise ValueError(f"n must be below 2**32 for sampler 'cmj', got {n}")
    points = _cmj_build(_cmj_draws(as_generator(rng), batch or 1, n, dim), n, dim)
    return points if batch else points[0]


def _cmj_draws(gen, count, n, dim):
    """cmj's only draw: each pattern's index in [1, 2**32), uint32 (1, count)."""
    check_dim_allowed(dim, (2,), "cmj")
    return gen.integers(1, 2**32, size=(1, count), dtype=np.uint64).astype(_U32)


def _cmj_build(p, n, dim):
    count = p.shape[1]
    m, q = balanced_factors(n, 2)
    # patterns along the last axis: every array operation runs over one long row per
    # point index instead of a 16-long row per pattern
    s = permute(np.arange(n, dtype=_U32)[:, None], n, p * _U32(0x51633E2D))     # (n, count)
    column, row = s % _U32(m), s // _U32(m)
    # the shuffles take m and q distinct values per pattern: hash those, then look up
    sx = np.take_along_axis(permute(np.arange(m, dtype=_U32)[:, None], m, p * _U32(0xA511E9B3)),
                            column.astype(np.intp), axis=0)
    sy = np.take_along_axis(permute(np.arange(q, dtype=_U32)[:, None], q, p * _U32(0x63D83595)),
                            row.astype(np.intp), axis=0)
    jx = randfloat(s, p * _U32(0xA399D265))
    jy = randfloat(s, p * _U32(0x711AD6A5))
    points = np.empty((count, n, 2))
    points[..., 0] = ((column + (sy + jx) / q) / m).T
    points[..., 1] = ((row + (sx + jy) / m) / q).T
    return finish(points, count)


def cmj_patterns(indices, n):
    """`cmj`'s patterns (count, n, 2) for given pattern indices (count,) in [1, 2**32):
    what `cmj` builds from the indices it draws, for renderers that take the indices
    from their own streams (`CMJ_FORM`'s pattern).

    Examples
    --------
    >>> import numpy as np
    >>> cmj_patterns([7, 7], 4).shape
    (2, 4, 2)
    """
    indices = np.asarray(indices, dtype=np.uint64).reshape(-1)
    if np.any(indices < 1) or np.any(indices >= 2**32):
        raise ValueError("indices must lie in [1, 2**32)")
    return _cmj_build(indices.astype(_U32)[None, :], check_int(n, "n"), 2)


def _cmj_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's correlated multi-jittered points (`samplers.StreamPattern.numpy`).

    Each pixel's pattern index is ``1 + bounded(w, 2**32 - 1)`` of word 0 ``w`` of the
    counter (0, pixel, purpose, 0), in [1, 2**32) as `cmj` draws it; every point is
    then Kensler's construction of its index and the pattern's (`cmj_patterns`). The
    pattern reads no other word: one Philox call a pixel.
    """
    index_words = stream_words(key, pixels, 1, purpose)[0, :, 0]
    return cmj_patterns(1 + bounded(index_words, 2**32 - 1), spp)


def _cmj_tables(n, dim):
    """ints [[m, q]], the grid the compiled pattern places the points on; None but in 2D
    (and for the counts `cmj` refuses)."""
    if dim != 2 or n >= 2**32:
        return None
    return np.array([balanced_factors(n, 2)], dtype=np.int64), np.zeros((0, 0))


CMJ_FORM = CompiledForm(_cmj_draws, _cmj_build,
                        pattern=StreamPattern("samplers.families.cmj_kernel:cmj_pattern", _cmj_pattern,
                                              _cmj_tables))
