"""Where a kernel block's samples come from (numba): each routine writes one block of
pixels' camera samples into the scratch rows 0-4 of `raytrace._kernels`, from numpy's
samples, from uniform or jittered uniforms and padding orders, from Owen-scrambled Sobol
digits and seeds, number for number as the numpy path makes them; and the helpers every
fill from the render's Philox streams (`raytrace.streams`) shares: a pixel's words, its
padding permutations, small shuffles (the other stream fills: `raytrace._fill_streams`,
`_fill_arrays`).
"""

from __future__ import annotations

import math

import numpy as np

from samplers.kernels import jit as _jit
from samplers.kernels import owen_coordinate as _owen, philox4x32_words as _philox
from samplers.kernels import stratum_coordinate as _stratum

_WORD = 2.0 ** -32               # samplers._streams.WORD_SCALE
_U0, _U1, _U4 = np.uint64(0), np.uint64(1), np.uint64(4)


@_jit
def fill_samples(first, block, spp, scratch, samples, time_index, lens, has_time, t_open, t_close):
    """Samples drawn by numpy, (P, spp, d), into the scratch rows 0-4."""
    for q in range(block):
        for j in range(spp):
            k = q * spp + j
            p = first + q
            scratch[0, k] = samples[p, j, 0]
            scratch[1, k] = samples[p, j, 1]
            if lens:
                scratch[2, k] = samples[p, j, 2]
                scratch[3, k] = samples[p, j, 3]
            scratch[4, k] = t_open + samples[p, j, time_index] * (t_close - t_open) if has_time else t_open


@_jit
def fill_strata(first, block, spp, scratch, uniforms_pixel, uniforms_lens, uniforms_time,
                 lens_order, time_order, jittered, cells, counts, scales, lens, has_time,
                 t_open, t_close):
    """Uniform or jittered groups rebuilt from their uniforms, paired by the orders."""
    for q in range(block):
        for j in range(spp):
            k = q * spp + j
            p = first + q
            scratch[0, k] = _stratum(uniforms_pixel[p, j, 0], cells[0, j], counts[0], scales[0], jittered)
            scratch[1, k] = _stratum(uniforms_pixel[p, j, 1], cells[1, j], counts[1], scales[1], jittered)
            if lens:
                i = lens_order[p, j]
                scratch[2, k] = _stratum(uniforms_lens[p, i, 0], cells[2, i], counts[2], scales[2], jittered)
                scratch[3, k] = _stratum(uniforms_lens[p, i, 1], cells[3, i], counts[3], scales[3], jittered)
            scratch[4, k] = t_open
            if has_time:
                i = time_order[p, j]
                u = _stratum(uniforms_time[p, i, 0], cells[4, i], counts[4], scales[4], jittered)
                scratch[4, k] = t_open + u * (t_close - t_open)


@_jit
def fill_owen(first, block, spp, scratch, digits, seeds, lens_order, time_order, lens,
               has_time, t_open, t_close):
    """Owen-scrambled Sobol samples from their digits and seeds, paired by the orders."""
    for q in range(block):
        for j in range(spp):
            k = q * spp + j
            p = first + q
            scratch[0, k] = _owen(digits[j, 0], seeds[p, 0])
            scratch[1, k] = _owen(digits[j, 1], seeds[p, 1])
            if lens:
                i = lens_order[p, j]
                scratch[2, k] = _owen(digits[i, 2], seeds[p, 2])
                scratch[3, k] = _owen(digits[i, 3], seeds[p, 3])
            scratch[4, k] = t_open
            if has_time:
                i = time_order[p, j]
                scratch[4, k] = t_open + _owen(digits[i, 4], seeds[p, 4]) * (t_close - t_open)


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
_TABLE_LARGEST = 6
_FY_TABLE, _FY_OFFSET, _FACTORIALS = _fisher_yates_table(_TABLE_LARGEST)


@_jit(inline=True)
def _bounded(word, n):
    """A 32-bit word bounded to 0 .. n-1 by the high half of word * n."""
    return np.int64((word * np.uint64(n)) >> np.uint64(32))


@_jit(inline=True)
def _shuffle_words(order, draws, start, size):
    """order[start:start + size] set to 0 .. size-1, then Fisher-Yates by the words
    draws[start + s] bounded to s + 1 at step s (`raytrace.streams.fisher_yates`)."""
    if size == 4:
        # multijitter's 4 x 4 grid at 16 spp, written out: constant trip counts let LLVM
        # unroll it (a 16-point pattern 12.0 against 15.6 ns a sample, sizes at run time,
        # in one ad-hoc numba loop)
        index = (_bounded(draws[start + 1], 2) + 2 * _bounded(draws[start + 2], 3)
                 + 6 * _bounded(draws[start + 3], 4))
        row = _FY_OFFSET[4] + 4 * index
        order[start] = _FY_TABLE[row]
        order[start + 1] = _FY_TABLE[row + 1]
        order[start + 2] = _FY_TABLE[row + 2]
        order[start + 3] = _FY_TABLE[row + 3]
        return
    if 2 <= size <= _TABLE_LARGEST:
        index = 0
        for s in range(1, size):
            r = np.int64((draws[start + s] * np.uint64(s + 1)) >> np.uint64(32))
            index += r * _FACTORIALS[s]
        row = _FY_OFFSET[size] + index * size
        for s in range(size):
            order[start + s] = _FY_TABLE[row + s]
        return
    for s in range(size):
        order[start + s] = s
    for s in range(size - 1, 0, -1):
        r = np.int64((draws[start + s] * np.uint64(s + 1)) >> np.uint64(32))
        held = order[start + r]
        order[start + r] = order[start + s]
        order[start + s] = held


@_jit(inline=True)
def _uniform(word):
    """A 32-bit word (held in a uint64) as word * 2^-32, converted through int64: the
    same double, and one instruction where uint64 -> float64 takes several on AVX2."""
    return np.float64(np.int64(word)) * _WORD


@_jit(inline=True)
def _pair_words(p, purpose, pair, spp, key0, key1, words):
    """Pixel p's words of counter (j, p, purpose, pair), j < spp, into words[:, :spp].
    A loop of nothing else: LLVM vectorises it (3-4 ns a sample), where Philox inside a
    loop that also shuffles or keeps counters ran scalar (10-13 ns a sample)."""
    for k in range(spp):
        w0, w1, w2, w3 = _philox(np.uint64(k), p, np.uint64(purpose), np.uint64(pair), key0, key1)
        words[0, k] = w0
        words[1, k] = w1
        words[2, k] = w2
        words[3, k] = w3


@_jit(inline=True)
def _pixel_words(p, purpose, spp, key0, key1, words):
    """Pixel p's Philox words of ``purpose`` for samples 0 .. spp-1 (the counter's last
    word 0) into words (4, spp)."""
    _pair_words(p, purpose, 0, spp, key0, key1, words)


@_jit(inline=True)
def _padding_order(order, draws, spp):
    """order[:spp] the Fisher-Yates permutation whose step s takes the word draws[s]
    bounded to s + 1 (`raytrace.streams.fisher_yates`)."""
    for j in range(spp):
        order[j] = j
    # each step's bound from its word inside the chain of swaps: the products do not
    # wait on the swaps, and no pass stores them first (16 spp: 5.1 against 7.8 ns a sample)
    for s in range(spp - 1, 0, -1):
        r = _bounded(draws[s], s + 1)
        held = order[r]
        order[r] = order[s]
        order[s] = held


@_jit(inline=True)
def _padding(p, spp, key0, key1, time_uniforms, permute_lens, permute_time, lens_order,
             time_order, time_u, words):
    """Pixel p's purpose-1 words: its time uniforms into time_u (if ``time_uniforms``) and
    its lens and time padding permutations (Fisher-Yates) into lens_order[:spp] and
    time_order[:spp]."""
    _pixel_words(p, 1, spp, key0, key1, words)
    if time_uniforms:
        for j in range(spp):
            time_u[j] = _uniform(words[0, j])
    if permute_lens:
        _padding_order(lens_order, words[1], spp)
    if permute_time:
        _padding_order(time_order, words[2], spp)


@_jit
def fill_owen_streams(first, block, spp, scratch, pixels, key0, key1, digits, lens, has_time,
                      permute_lens, permute_time, lens_order, time_order, time_u, words, t_open,
                      t_close):
    """Owen-scrambled Sobol groups from the render's streams
    (`raytrace.streams.owen_stream`, number for number): per pixel its five scramble
    seeds (purpose 4) and padding orders (purpose 1), then per sample the scrambled
    digits."""
    for q_ in range(block):
        p = np.uint64(pixels[first + q_])
        if permute_lens or permute_time:
            _padding(p, spp, key0, key1, False, permute_lens, permute_time, lens_order, time_order,
                     time_u, words)
        s0, s1, s2, s3 = _philox(_U0, p, _U4, _U0, key0, key1)
        s4, _, _, _ = _philox(_U1, p, _U4, _U0, key0, key1)
        for j in range(spp):
            k = q_ * spp + j
            scratch[0, k] = _owen(digits[j, 0], s0)
            scratch[1, k] = _owen(digits[j, 1], s1)
            if lens:
                i = lens_order[j] if permute_lens else j
                scratch[2, k] = _owen(digits[i, 2], s2)
                scratch[3, k] = _owen(digits[i, 3], s3)
            scratch[4, k] = t_open
            if has_time:
                i = time_order[j] if permute_time else j
                scratch[4, k] = t_open + _owen(digits[i, 4], s4) * (t_close - t_open)
