"""The render's counter-based words inside compiled patterns (numba): a pixel's Philox
words, a word as a uniform or a bounded integer, and Fisher-Yates shuffles driven by
words, which every sampler's compiled pattern shares (`samplers.kernels.pattern`).
Each is, number for number, the numpy routine of `samplers._streams`.
"""

from __future__ import annotations

import math

import numpy as np

from ._base import jit, philox4x32_words

WORD = 2.0 ** -32               # samplers._streams.WORD_SCALE


@jit(inline=True)
def pixel_words(p, purpose, extra, count, key0, key1, words):
    """Words of the counters (j, p, purpose, extra), j < count, into words[:, :count]
    (`samplers.stream_words`). A loop of nothing else: LLVM vectorises it (3-4 ns a
    sample), where Philox inside a loop that also shuffles ran scalar (10-13 ns)."""
    for k in range(count):
        w0, w1, w2, w3 = philox4x32_words(np.uint64(k), p, np.uint64(purpose), np.uint64(extra),
                                          key0, key1)
        words[0, k] = w0
        words[1, k] = w1
        words[2, k] = w2
        words[3, k] = w3


@jit(inline=True)
def word_uniform(word):
    """A 32-bit word (held in a uint64) as word * 2^-32 (`samplers.word_uniforms`),
    converted through int64: the same double, and one instruction where uint64 ->
    float64 takes several on AVX2."""
    return np.float64(np.int64(word)) * WORD


@jit(inline=True)
def bounded_word(word, n):
    """A 32-bit word bounded to 0 .. n-1 by the high half of word * n (`samplers.bounded`)."""
    return np.int64((word * np.uint64(n)) >> np.uint64(32))


def _fisher_yates_table(largest):
    """Every outcome of Fisher-Yates on 2 .. ``largest`` elements, flat int8: the
    permutation of n elements whose step s drew r_s (0 <= r_s <= s) at row
    sum(r_s s!) of the n! rows of n entries from offset[n] on. Returns (table, offset,
    factorials)."""
    offset = np.zeros(largest + 1, dtype=np.int64)
    factorials = np.array([math.factorial(s) for s in range(largest + 1)], dtype=np.int64)
    rows = []
    for size in range(2, largest + 1):
        offset[size] = sum(len(r) for r in rows)
        for index in range(math.factorial(size)):
            order = list(range(size))
            for s in range(size - 1, 0, -1):
                r = (index // math.factorial(s)) % (s + 1)
                order[r], order[s] = order[s], order[r]
            rows.append(order)
    flat = [v for row in rows for v in row]
    return np.array(flat, dtype=np.int8), offset, factorials


# shuffles of up to 6 elements (multijitter's 4 x 4 grid at 16 spp) read their outcome
# off a table (5 KB) instead of a chain of dependent swaps
TABLE_LARGEST = 6
FY_TABLE, FY_OFFSET, FACTORIALS = _fisher_yates_table(TABLE_LARGEST)


@jit(inline=True)
def shuffle_words(order, draws, start, size):
    """order[start:start + size] set to 0 .. size-1, then Fisher-Yates by the words
    draws[start + s] bounded to s + 1 at step s (`samplers.fisher_yates`)."""
    if size == 4:
        # multijitter's 4 x 4 grid at 16 spp, written out: constant trip counts let LLVM
        # unroll it (a 16-point pattern 12.0 against 15.6 ns a sample, sizes at run time)
        index = (bounded_word(draws[start + 1], 2) + 2 * bounded_word(draws[start + 2], 3)
                 + 6 * bounded_word(draws[start + 3], 4))
        row = FY_OFFSET[4] + 4 * index
        order[start] = FY_TABLE[row]
        order[start + 1] = FY_TABLE[row + 1]
        order[start + 2] = FY_TABLE[row + 2]
        order[start + 3] = FY_TABLE[row + 3]
        return
    if 2 <= size <= TABLE_LARGEST:
        index = 0
        for s in range(1, size):
            index += bounded_word(draws[start + s], s + 1) * FACTORIALS[s]
        row = FY_OFFSET[size] + index * size
        for s in range(size):
            order[start + s] = FY_TABLE[row + s]
        return
    fisher_yates_words(order, draws, start, size)


@jit(inline=True)
def fisher_yates_words(order, draws, start, size):
    """`shuffle_words` by the chain of swaps, for any size: each step's bound from its
    word inside the chain (the products do not wait on the swaps, and no pass stores
    them first: 16 spp, 5.1 against 7.8 ns a sample)."""
    for s in range(size):
        order[start + s] = s
    for s in range(size - 1, 0, -1):
        r = bounded_word(draws[start + s], s + 1)
        held = order[start + r]
        order[start + r] = order[start + s]
        order[start + s] = held
