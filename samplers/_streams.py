"""Counter-based random numbers: Philox4x32-10, a pure function of (counter, key).

A counter-based generator makes the i-th random number a function of i and a key,
with no state carried from one number to the next, so any number can be computed
where and when it is needed, in any order, on any core, and a pixel's samples depend
on nothing but the pixel. Philox4x32-10 (Salmon, Moraes, Dror and Shaw 2011) maps a
128-bit counter (four 32-bit words) and a 64-bit key (two words) to four 32-bit words
through ten rounds of two 32 x 32 -> 64-bit multiplications; it passes TestU01's
BigCrush for every key and counter pattern its authors tried, and is the generator of
cuRAND, TensorFlow and JAX's "rbg" counterparts. This module is the numpy reference
(vectorised over any broadcastable arrays); `samplers.kernels.philox4x32_words` is the
same function for compiled code (bit-equal, tested), and both are pinned to the
published known-answer vectors of the Random123 distribution.

References
----------
.. [1] J. K. Salmon, M. A. Moraes, R. O. Dror, D. E. Shaw, "Parallel random numbers:
   as easy as 1, 2, 3", Proc. SC'11, 2011, section 4 (Philox) and table 2.
"""

from __future__ import annotations

import numpy as np

#: the round multipliers and the key increments (Weyl sequence) of Philox4x32
PHILOX_M0, PHILOX_M1 = 0xD2511F53, 0xCD9E8D57
PHILOX_W0, PHILOX_W1 = 0x9E3779B9, 0xBB67AE85
PHILOX_ROUNDS = 10
#: a 32-bit word w as a float64 in [0, 1): w * 2^-32, exact (every such value is a double)
WORD_SCALE = 2.0 ** -32

_MASK = np.uint64(0xFFFFFFFF)
_SHIFT = np.uint64(32)
# counters a block of the numpy rounds holds (six 64 KB arrays: in L2)
_BLOCK = 8192


def philox4x32(c0, c1, c2, c3, k0, k1):
    """Philox4x32-10 of the counter (c0, c1, c2, c3) under the key (k0, k1).

    Parameters
    ----------
    c0, c1, c2, c3, k0, k1 : int or array_like of int
        32-bit words (values in [0, 2^32)), broadcast against each other.

    Returns
    -------
    tuple of four ndarray, uint64
        The four output words, each in [0, 2^32).

    Examples
    --------
    >>> [hex(int(w)) for w in philox4x32(0, 0, 0, 0, 0, 0)]    # Random123's first KAT
    ['0x6627e8d5', '0xe169c58d', '0xbc57ac4c', '0x9b00dbd8']
    """
    words = [np.asarray(w, dtype=np.uint64) for w in (c0, c1, c2, c3, k0, k1)]
    for w in words:
        if np.any(w > _MASK):
            raise ValueError("philox4x32 takes 32-bit words (values in [0, 2**32))")
    scalar_key = words[4].ndim == 0 and words[5].ndim == 0
    arrays = np.broadcast_arrays(*(words[:4] if scalar_key else words))
    counters = [np.array(w) for w in arrays[:4]]
    keys = words[4:] if scalar_key else [np.array(w) for w in arrays[4:]]
    if counters[0].size <= _BLOCK:
        return _rounds(*counters, *keys)
    # in blocks that stay in cache: the rounds are ~100 passes over their arrays, which
    # from main memory ran at 40 % of the speed (167 against 67 ns a call, 2^20 calls)
    out = [np.empty(counters[0].shape, dtype=np.uint64) for _ in range(4)]
    flat_in = [c.reshape(-1) for c in counters]
    flat_keys = keys if scalar_key else [k.reshape(-1) for k in keys]
    flat_out = [o.reshape(-1) for o in out]
    for start in range(0, counters[0].size, _BLOCK):
        part = slice(start, start + _BLOCK)
        block_keys = flat_keys if scalar_key else [k[part] for k in flat_keys]
        done = _rounds(*(c[part].copy() for c in flat_in), *block_keys)
        for o, d in zip(flat_out, done):
            o[part] = d
    return tuple(out)


def _rounds(c0, c1, c2, c3, k0, k1):
    """The ten rounds on equal-shaped uint64 arrays, c0 .. c3 overwritten."""
    m0, m1 = np.uint64(PHILOX_M0), np.uint64(PHILOX_M1)
    p0, p1 = np.empty_like(c0), np.empty_like(c0)
    for round_ in range(PHILOX_ROUNDS):
        if round_:                       # the key schedule: a Weyl sequence mod 2^32
            k0 = (k0 + np.uint64(PHILOX_W0)) & _MASK
            k1 = (k1 + np.uint64(PHILOX_W1)) & _MASK
        np.multiply(c0, m0, out=p0)      # < 2^64: a 32 x 32-bit product, exact in uint64
        np.multiply(c2, m1, out=p1)
        # (c0, c1, c2, c3) <- (hi(p1) ^ c1 ^ k0, lo(p1), hi(p0) ^ c3 ^ k1, lo(p0)),
        # in place: c0 and c2 are free once the products are taken
        np.right_shift(p1, _SHIFT, out=c0)
        c0 ^= c1
        c0 ^= k0
        np.right_shift(p0, _SHIFT, out=c2)
        c2 ^= c3
        c2 ^= k1
        np.bitwise_and(p1, _MASK, out=c1)
        np.bitwise_and(p0, _MASK, out=c3)
    return c0, c1, c2, c3


def key_words(seed):
    """The Philox key (k0, k1) of a 64-bit ``seed``: its low and high words."""
    seed = int(seed)
    if not 0 <= seed < 2 ** 64:
        raise ValueError(f"seed must be in [0, 2**64), got {seed}")
    return seed & 0xFFFFFFFF, seed >> 32


def word_uniforms(words):
    """32-bit words as float64 uniforms in [0, 1): ``w * 2^-32`` (exact)."""
    return np.asarray(words, dtype=np.uint64).astype(np.float64) * WORD_SCALE


def bounded(words, bound):
    """``floor(w * bound / 2^32)``: a word mapped to [0, bound) by one multiplication
    (Lemire's multiply-shift). Not exactly uniform: a value's probability differs from
    1 / bound by less than 1 / 2^32 (relative error below bound / 2^32)."""
    return (np.asarray(words, dtype=np.uint64) * np.asarray(bound, dtype=np.uint64)) >> _SHIFT


def stream_words(key, pixels, count, purpose, extra=0):
    """(4, P, count) uint64: the words of the counters (j, pixel, purpose, extra), j <
    count, for each flat pixel index of ``pixels`` under the render's 64-bit ``key``
    (`samplers.kernels.pixel_words` in compiled code)."""
    k0, k1 = key_words(key)
    samples = np.arange(count, dtype=np.uint64)[None, :]
    where = np.asarray(pixels, dtype=np.uint64)[:, None]
    return np.stack(philox4x32(samples, where, purpose, extra, k0, k1))


def fisher_yates(draws):
    """Permutations of range(L) (one per row of ``draws`` (..., L), intp): for i = L-1 .. 1,
    swap i with ``bounded(draws[..., i], i + 1)`` (draws[..., 0] is not read): uniform
    over all permutations to within a relative 2^-32 x L per step (multiply-shift, no
    rejection). `samplers.kernels.shuffle_words` in compiled code."""
    size = draws.shape[-1]
    flat = draws.reshape(-1, size)
    orders = np.tile(np.arange(size), (len(flat), 1))
    rows = np.arange(len(flat))
    for i in range(size - 1, 0, -1):
        j = bounded(flat[:, i], i + 1).astype(np.intp)
        held = orders[rows, j]
        orders[rows, j] = orders[:, i]
        orders[:, i] = held
    return orders.reshape(draws.shape)


def stream_uniforms(key, pixels, count, dim, purpose):
    """(P, count, dim) float64 uniforms: coordinate d of sample j is word d % 4 of the
    counter (j, pixel, purpose, d // 4), as `word_uniforms` maps it (unclipped)."""
    out = np.empty((len(pixels), count, dim))
    for extra in range((dim + 3) // 4):
        words = stream_words(key, pixels, count, purpose, extra)
        for w in range(min(4, dim - 4 * extra)):
            out[..., 4 * extra + w] = word_uniforms(words[w])
    return out
