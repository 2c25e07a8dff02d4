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

import math
import sys

import numpy as np

#: the round multipliers and the key increments (Weyl sequence) of Philox4x32
PHILOX_M0, PHILOX_M1 = 0xD2511F53, 0xCD9E8D57
PHILOX_W0, PHILOX_W1 = 0x9E3779B9, 0xBB67AE85
PHILOX_ROUNDS = 10
#: a 32-bit word w as a float64 in [0, 1): w * 2^-32, exact (every such value is a double)
WORD_SCALE = 2.0 ** -32

_MASK = np.uint64(0xFFFFFFFF)
_SHIFT = np.uint64(32)
# counters a block of the numpy rounds holds: four 64 KB products and two 32 KB words,
# in L2 (twice as many ran at 0.9x the time here, four times at 2x: past L2)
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
    return tuple(_philox_stacked(c0, c1, c2, c3, k0, k1))


def _philox_stacked(*words):
    """`philox4x32`'s four words as one (4, *shape) uint64 array."""
    words = [np.asarray(w, dtype=np.uint64) for w in words]
    for w in words:
        if np.any(w > _MASK):
            raise ValueError("philox4x32 takes 32-bit words (values in [0, 2**32))")
    shape = np.broadcast_shapes(*(w.shape for w in words))
    size = math.prod(shape)
    # each word a scalar or its broadcast as flat uint32 (half the bytes the rounds move)
    flat = [int(w) if w.ndim == 0 else np.broadcast_to(w, shape).astype(np.uint32).reshape(-1)
            for w in words]
    out = np.empty((4, size), dtype=np.uint64)
    # one scratch for every block (fresh large arrays a block cost page faults: 0.5-1 ms
    # a call of 65,536 counters after other work)
    scratch = (np.empty((4, min(size, _BLOCK)), dtype=np.uint64),
               np.empty((2, min(size, _BLOCK)), dtype=np.uint32))
    # in blocks that stay in cache: the rounds are 60 passes over their arrays (from main
    # memory they ran at 40 % of the speed)
    for start in range(0, size, _BLOCK):
        part = slice(start, min(start + _BLOCK, size))
        block = [w if isinstance(w, int) else w[part] for w in flat]
        for row, word in zip(out[:, part], _rounds(part.stop - part.start, *block, scratch)):
            row[...] = word
    return out.reshape((4,) + shape)


def _rounds(n, c0, c1, c2, c3, k0, k1, scratch):
    """The ten rounds on ``n`` counters, each word an int or a uint32 array of n;
    ``scratch`` a (4, >= n) uint64 and a (2, >= n) uint32 array.

    The state is uint32; each round's two 32 x 32-bit products are uint64 (exact), and
    their high and low halves are read through uint32 views of them (little-endian:
    [low, high]), so no pass shifts or masks. The products alternate between two pairs
    of buffers, so the low halves (the next c1 and c3) stay valid for a round."""
    m0, m1 = np.uint64(PHILOX_M0), np.uint64(PHILOX_M1)
    products = scratch[0][:, :n]
    halves = scratch[0].view(np.uint32).reshape(4, -1, 2)[:, :n]
    low, high = (0, 1) if sys.byteorder == "little" else (1, 0)
    # the new c0 and c2 overwrite the old, which the products have consumed
    x0, x2 = scratch[1][0, :n], scratch[1][1, :n]
    for round_ in range(PHILOX_ROUNDS):
        if round_:                       # the key schedule: a Weyl sequence mod 2^32
            k0 = _weyl(k0, PHILOX_W0)
            k1 = _weyl(k1, PHILOX_W1)
        a, b = (0, 1) if round_ % 2 == 0 else (2, 3)
        np.multiply(c0, m0, out=products[a])
        np.multiply(c2, m1, out=products[b])
        # (c0, c1, c2, c3) <- (hi(p1) ^ c1 ^ k0, lo(p1), hi(p0) ^ c3 ^ k1, lo(p0))
        np.bitwise_xor(halves[b, :, high], c1, out=x0)
        np.bitwise_xor(x0, _word(k0), out=x0)
        np.bitwise_xor(halves[a, :, high], c3, out=x2)
        np.bitwise_xor(x2, _word(k1), out=x2)
        c0, c1, c2, c3 = x0, halves[b, :, low], x2, halves[a, :, low]
    return c0, c1, c2, c3


def _word(k):
    return np.uint32(k) if isinstance(k, int) else k


def _weyl(k, step):
    """k + step mod 2^32, for an int or a uint32 array."""
    return (k + step) & 0xFFFFFFFF if isinstance(k, int) else k + np.uint32(step)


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
    return _philox_stacked(samples, where, purpose, extra, k0, k1)


def fisher_yates(draws):
    """Permutations of range(L) (one per row of ``draws`` (..., L), intp): for i = L-1 .. 1,
    swap i with ``bounded(draws[..., i], i + 1)`` (draws[..., 0] is not read): uniform
    over all permutations to within a relative 2^-32 x L per step (multiply-shift, no
    rejection). `samplers.kernels.shuffle_words` in compiled code."""
    size = draws.shape[-1]
    flat = draws.reshape(-1, size)
    orders = np.tile(np.arange(size), (len(flat), 1))
    # swapped through flat indices: 1.3-1.5x the speed of (rows, j) fancy indexing
    # (4096 x 16 to 16 x 4096 draws)
    cells = orders.reshape(-1)
    starts = np.arange(len(flat)) * size
    for i in range(size - 1, 0, -1):
        j = bounded(flat[:, i], i + 1).astype(np.intp)
        j += starts
        here = starts + i
        held = cells[j]
        cells[j] = cells[here]
        cells[here] = held
    return orders.reshape(draws.shape)


def stream_uniforms(key, pixels, count, dim, purpose):
    """(P, count, dim) float64 uniforms, as `word_uniforms` maps words (unclipped). In
    one or two dimensions a counter holds per = 4 // dim samples: coordinate d of sample
    j is word (j % per) dim + d of the counter (j // per, pixel, purpose, 0), so no word
    is left unused; in three or more, coordinate d of sample j is word d % 4 of the
    counter (j, pixel, purpose, d // 4)."""
    pixels = np.asarray(pixels)
    out = np.empty((len(pixels), count, dim))
    if dim <= 2:
        per = 4 // dim
        counters = -(-count // per)
        words = stream_words(key, pixels, counters, purpose)[:per * dim]
        # [s, d, pixel, c] -> [pixel, c per + s, d]
        words = words.reshape(per, dim, len(pixels), counters).transpose(2, 3, 0, 1)
        np.multiply(words.reshape(len(pixels), counters * per, dim)[:, :count], WORD_SCALE,
                    out=out)
        return out
    for extra in range((dim + 3) // 4):
        words = stream_words(key, pixels, count, purpose, extra)
        for w in range(min(4, dim - 4 * extra)):
            # word_uniforms in one pass (the cast inside the multiply): the same doubles
            np.multiply(words[w], WORD_SCALE, out=out[..., 4 * extra + w])
    return out
