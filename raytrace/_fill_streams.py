"""Where a kernel block's samples come from when the render's streams make them
(numba): one pixel's multi-jittered, correlated multi-jittered, pmj02 or N-queens
pattern from its Philox words, and `fill_streams`, which writes a block of pixels'
uniform, jittered or patterned groups into the scratch rows 0-4 of
`raytrace._kernels`, number for number as `raytrace.streams` makes them.
"""

from __future__ import annotations

import numpy as np

from samplers import ONE_MINUS
from samplers.kernels import jit as _jit
from samplers.kernels import cmj_point as _cmj_point, philox4x32_words as _philox
from samplers.kernels import stratum_coordinate as _stratum

from ._fill import _U0, _U1, _padding, _pixel_words, _shuffle_words, _uniform


@_jit(inline=True)
def _multijitter_grid(p, purpose, spp, m, q, key0, key1, ints, words, out, row):
    """One pixel's multi-jittered pattern from its ``purpose`` words
    (`raytrace.streams.multijitter_stream`, number for number) into out[row] (x) and
    out[row + 1] (y): pi_i's Fisher-Yates step s reads word 2 of sample i q + s, sigma_j's
    word 3 of j m + s."""
    # rows taken once: a view made per call or per loop costs a reference count each
    pi, sigma, draws_pi, draws_sigma = ints[2], ints[3], words[2], words[3]
    _pixel_words(p, purpose, spp, key0, key1, words)
    # the shuffles read their bounded draws straight from the words (no pass of their own)
    for i in range(m):
        _shuffle_words(pi, draws_pi, i * q, q)
    for j in range(q):
        _shuffle_words(sigma, draws_sigma, j * m, m)
    n = float(spp)
    # x / n is x * (1 / n) exactly when n is a power of two (numpy divides)
    inverse = 1.0 / n if spp & (spp - 1) == 0 else 0.0
    for i in range(m):
        for j in range(q):
            k = i * q + j
            x = _uniform(words[0, k]) + float(i * q + pi[k])
            y = _uniform(words[1, k]) + float(j * m + sigma[j * m + i])
            if inverse != 0.0:
                out[row, k] = min(x * inverse, ONE_MINUS)
                out[row + 1, k] = min(y * inverse, ONE_MINUS)
            else:
                out[row, k] = min(x / n, ONE_MINUS)
                out[row + 1, k] = min(y / n, ONE_MINUS)


@_jit
def _multijitter_pattern(p, purpose, spp, m, q, key0, key1, ints, words, out, row):
    """`_multijitter_grid` for any m x q grid."""
    _multijitter_grid(p, purpose, spp, m, q, key0, key1, ints, words, out, row)


@_jit
def _multijitter_pattern16(p, purpose, key0, key1, ints, words, out, row):
    """`_multijitter_grid` for the 4 x 4 grid of 16 spp (the default count): with its
    sizes constant LLVM unrolls and vectorises every loop (a rect-lens render, pixel and
    lens patterns, one thread, fresh caches, processes alternating: 18.6-20.8 against
    15.1-17.1 M rays/s, one run of the latter at 11.1 in a slow spell left out)."""
    _multijitter_grid(p, purpose, 16, 4, 4, key0, key1, ints, words, out, row)


@_jit
def _cmj_pattern(p, purpose, spp, m, q, key0, key1, out_x, out_y):
    """One pixel's correlated multi-jittered pattern (`raytrace.streams.cmj_stream`,
    number for number): its pattern index from word 0 of sample 0 of ``purpose``."""
    w0, _, _, _ = _philox(_U0, p, np.uint64(purpose), _U0, key0, key1)
    pattern = _U1 + ((w0 * np.uint64(0xFFFFFFFF)) >> np.uint64(32))
    for j in range(spp):
        out_x[j], out_y[j] = _cmj_point(j, spp, m, q, pattern)


@_jit
def _pmj02_pattern(p, purpose, spp, xors, key0, key1, words, points, out_x, out_y):
    """One pixel's pmj02 pattern (`raytrace.streams.pmj02_stream`, number for number):
    53-bit draws from the words of ``purpose``, then `samplers.pmj02_from_draws`'s
    construction (each new point in the empty sibling stratum of its XOR partner)."""
    _pixel_words(p, purpose, spp, key0, key1, words)
    for j in range(spp):
        points[j, 0] = (words[0, j] << np.uint64(21)) | (words[1, j] >> np.uint64(11))
        points[j, 1] = (words[2, j] << np.uint64(21)) | (words[3, j] >> np.uint64(11))
    full = np.uint64(2**53 - 1)
    size, level = 1, 0
    while size < spp:
        new = min(size, spp - size)
        free = np.uint64(53 - level - 1)
        mask = full >> np.uint64(level + 1)
        for d in range(2):
            for i in range(new):
                partner = points[i ^ xors[d, level], d]
                sibling = ((partner >> free) ^ _U1) << free
                points[size + i, d] = sibling | (points[size + i, d] & mask)
        size, level = 2 * size, level + 1
    for j in range(spp):
        out_x[j] = min(float(points[j, 0]) * (1.0 / 2.0**53), ONE_MINUS)
        out_y[j] = min(float(points[j, 1]) * (1.0 / 2.0**53), ONE_MINUS)


@_jit
def _nqueens_pattern(p, purpose, spp, base, key0, key1, words, out_x, out_y):
    """One pixel's N-queens pattern (`raytrace.streams.nqueens_stream`, number for
    number): the base permutation shifted and flipped by the words of sample 0 of
    ``purpose + 3``, jittered by the words of ``purpose``."""
    n = spp
    w0, w1, w2, _ = _philox(_U0, p, np.uint64(purpose + 3), _U0, key0, key1)
    shift_row = np.int64((w0 * np.uint64(n)) >> np.uint64(32))
    shift_col = np.int64((w1 * np.uint64(n)) >> np.uint64(32))
    top = w2 >> np.uint64(29)
    flip_rows, flip_cols, transpose = top & _U1, (top >> _U1) & _U1, (top >> np.uint64(2)) & _U1
    _pixel_words(p, purpose, spp, key0, key1, words)
    for j in range(n):
        row = (j + shift_row) % n
        col = (base[j] + shift_col) % n
        if flip_rows:
            row = n - 1 - row
        if flip_cols:
            col = n - 1 - col
        if transpose:
            row, col = col, row
        out_x[j] = min((_uniform(words[0, j]) + float(row)) / n, ONE_MINUS)
        out_y[j] = min((_uniform(words[1, j]) + float(col)) / n, ONE_MINUS)


@_jit
def fill_streams(first, block, spp, scratch, pixels, key0, key1, jittered, cells, counts,
                 scales, lens, has_time, permute_lens, permute_time, lens_order, time_order,
                 time_u, patterned_pixel, patterned_lens, m, q, kind, base, patterns, ints, words,
                 points_u64, t_open, t_close):
    """Uniform, jittered or multi-jittered groups from the render's Philox streams
    (`raytrace.streams.stream_samples`, number for number): per pixel the purpose-1
    words (time uniforms, Fisher-Yates draws of both padding permutations) and the
    multi-jittered patterns, then per sample the purpose-0 words (pixel and lens
    uniforms of stratified groups)."""
    stratified_words = (not patterned_pixel) or (lens and not patterned_lens)
    plain = (not jittered and not patterned_pixel and not patterned_lens and not has_time
             and not permute_lens)
    for q_ in range(block):
        p = np.uint64(pixels[first + q_])
        if has_time or permute_lens or permute_time:
            _padding(p, spp, key0, key1, has_time, permute_lens, permute_time, lens_order,
                     time_order, time_u, words)
        for purpose, wanted, row in ((2, patterned_pixel, 0), (3, lens and patterned_lens, 2)):
            if not wanted:
                continue
            if kind == 1:
                _cmj_pattern(p, purpose, spp, m, q, key0, key1, patterns[row], patterns[row + 1])
            elif kind == 2:
                _nqueens_pattern(p, purpose, spp, base[0], key0, key1, words, patterns[row],
                                 patterns[row + 1])
            elif kind == 3:
                _pmj02_pattern(p, purpose, spp, base, key0, key1, words, points_u64,
                               patterns[row], patterns[row + 1])
            elif m == 4 and q == 4:
                _multijitter_pattern16(p, purpose, key0, key1, ints, words, patterns, row)
            else:
                _multijitter_pattern(p, purpose, spp, m, q, key0, key1, ints, words, patterns, row)
        if stratified_words:
            _pixel_words(p, 0, spp, key0, key1, words)
        if plain:
            # uniform points, the lens unpermuted, no time: a loop LLVM vectorises (12.2
            # against 15.7 ns a ray for the whole uniform render, benchmarks/kernel.py)
            start = q_ * spp
            for j in range(spp):
                scratch[0, start + j] = min(_uniform(words[0, j]), ONE_MINUS)
                scratch[1, start + j] = min(_uniform(words[1, j]), ONE_MINUS)
                scratch[2, start + j] = min(_uniform(words[2, j]), ONE_MINUS)
                scratch[3, start + j] = min(_uniform(words[3, j]), ONE_MINUS)
                scratch[4, start + j] = t_open
            continue
        for j in range(spp):
            k = q_ * spp + j
            w0, w1, w2, w3 = words[0, j], words[1, j], words[2, j], words[3, j]
            # written out for both groups: an inlined helper for the pair made this loop
            # three times slower (72.7 against 23.8 M rays/s, uniform, 16 spp, fresh caches)
            if patterned_pixel:
                scratch[0, k] = patterns[0, j]
                scratch[1, k] = patterns[1, j]
            else:
                scratch[0, k] = _stratum(_uniform(w0), cells[0, j], counts[0], scales[0], jittered)
                scratch[1, k] = _stratum(_uniform(w1), cells[1, j], counts[1], scales[1], jittered)
            if lens:
                i = lens_order[j] if permute_lens else j
                if patterned_lens:
                    scratch[2, k] = patterns[2, i]
                    scratch[3, k] = patterns[3, i]
                else:
                    scratch[2, k] = _stratum(_uniform(w2), cells[2, i], counts[2], scales[2], jittered)
                    scratch[3, k] = _stratum(_uniform(w3), cells[3, i], counts[3], scales[3], jittered)
            scratch[4, k] = t_open
            if has_time:
                i = time_order[j] if permute_time else j
                u = _stratum(time_u[j], cells[4, i], counts[4], scales[4], jittered)
                scratch[4, k] = t_open + u * (t_close - t_open)
