"""Compiled per-pixel patterns of the stratified family (`samplers.families.stratified`):
uniform, jittered, N-rooks and multi-jittered points from a render's words, number for
number as the family's numpy patterns make them."""

from __future__ import annotations

import numpy as np

from ..kernels._base import ONE_MINUS, jit, stratum_coordinate
from ..kernels._pattern import pattern
from ..kernels._words import fisher_yates_words, pixel_words, shuffle_words, word_uniform


@jit(inline=True)
def _uniforms(p, purpose, spp, dim, d, key0, key1, words, u, at):
    """Dimension d's uniforms of a pixel's samples into u[at:at + spp] (each below
    1 - 2^-32, so below ONE_MINUS unclipped), laid out on the words
    as `samplers.stream_uniforms` lays them: in one or two dimensions per = 4 // dim
    samples a counter (c, pixel, purpose, 0), sample c per + s taking word s dim + d;
    else word d % 4 of sample j's counter (j, pixel, purpose, d // 4). Each layout has
    its own loop of constant strides, which LLVM vectorises (a stride known only at run
    time cost uniform renders 10-30 %)."""
    if dim > 2:
        if d % 4 == 0:
            pixel_words(p, purpose, d // 4, spp, key0, key1, words)
        for j in range(spp):
            u[at + j] = word_uniform(words[d % 4, j])
    elif dim == 2:
        if d == 0:
            pixel_words(p, purpose, 0, (spp + 1) // 2, key0, key1, words)
        for c in range(spp // 2):
            u[at + 2 * c] = word_uniform(words[d, c])
            u[at + 2 * c + 1] = word_uniform(words[2 + d, c])
        if spp % 2:
            u[at + spp - 1] = word_uniform(words[d, spp // 2])
    else:
        pixel_words(p, purpose, 0, (spp + 3) // 4, key0, key1, words)
        for j in range(spp):
            u[at + j] = word_uniform(words[j % 4, j // 4])


@pattern
def uniform_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """Uniforms as `samplers.stream_uniforms` lays them out (`_uniforms`)."""
    words = np.empty((4, spp), dtype=np.uint64)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        for d in range(dim):
            _uniforms(p, purpose, spp, dim, d, key0, key1, words, out[d], q * spp)


@pattern
def jittered_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """`uniform_pattern`'s uniforms, sample j in cell ints[d, 1 + j] of ints[d, 0] along
    dimension d (floats[d, 0]: 1 / cells where that is a power of two, else 0)."""
    words = np.empty((4, spp), dtype=np.uint64)
    u = np.empty(spp)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for d in range(dim):
            _uniforms(p, purpose, spp, dim, d, key0, key1, words, u, 0)
            cells, scale = ints[d, 0], floats[d, 0]
            for j in range(spp):
                out[d, start + j] = stratum_coordinate(u[j], ints[d, 1 + j], cells, scale, True)


@pattern
def nrooks_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """Dimensions 2e and 2e + 1 share the counters (j, pixel, purpose, e): dimension d
    takes word 2 (d % 2) as the jitter of point j and word 2 (d % 2) + 1 as the
    Fisher-Yates draw at step j of its permutation of the n intervals (dimension 0 keeps
    them in order)."""
    words = np.empty((4, spp), dtype=np.uint64)
    order = np.empty(spp, dtype=np.int64)
    n = float(spp)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for d in range(dim):
            if d % 2 == 0:
                pixel_words(p, purpose, d // 2, spp, key0, key1, words)
            w = 2 * (d % 2)
            if d == 0:
                for j in range(spp):
                    order[j] = j
            else:
                fisher_yates_words(order, words[w + 1], 0, spp)
            for j in range(spp):
                out[d, start + j] = min((word_uniform(words[w, j]) + float(order[j])) / n, ONE_MINUS)


@jit(inline=True)
def _multijitter_grid(p, purpose, spp, m, q, key0, key1, words, perms, out, start):
    pi, sigma = perms[0], perms[1]
    pixel_words(p, purpose, 0, spp, key0, key1, words)
    # the shuffles read their bounded draws straight from the words (no pass of their own)
    for i in range(m):
        shuffle_words(pi, words[2], i * q, q)
    for j in range(q):
        shuffle_words(sigma, words[3], j * m, m)
    n = float(spp)
    # x / n is x * (1 / n) exactly when n is a power of two (numpy divides)
    inverse = 1.0 / n if spp & (spp - 1) == 0 else 0.0
    for i in range(m):
        for j in range(q):
            k = i * q + j
            x = word_uniform(words[0, k]) + float(i * q + pi[k])
            y = word_uniform(words[1, k]) + float(j * m + sigma[j * m + i])
            if inverse != 0.0:
                out[0, start + k] = min(x * inverse, ONE_MINUS)
                out[1, start + k] = min(y * inverse, ONE_MINUS)
            else:
                out[0, start + k] = min(x / n, ONE_MINUS)
                out[1, start + k] = min(y / n, ONE_MINUS)


@jit
def _multijitter_any(p, purpose, spp, m, q, key0, key1, words, perms, out, start):
    """`_multijitter_grid` for any m x q grid, compiled on its own: inlined beside the
    4 x 4 case, the general loop ran 1.5x slower (6.0 against 4.1 ns a sample, 256 spp)."""
    _multijitter_grid(p, purpose, spp, m, q, key0, key1, words, perms, out, start)


@pattern
def multijitter_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """Chiu et al.'s pattern on the m x q grid ints[0] = (m, q): point k = i q + j at
    sub-column i q + pi_i(j), sub-row j m + sigma_j(i), from the counter (k, pixel,
    purpose, 0): words 0 and 1 the jitter, word 2 of sample i q + s the Fisher-Yates draw
    at step s of pi_i, word 3 of sample j m + s that of sigma_j."""
    m, q = ints[0, 0], ints[0, 1]
    words = np.empty((4, spp), dtype=np.uint64)
    perms = np.empty((2, spp), dtype=np.int64)
    for c in range(count):
        p = np.uint64(pixels[first + c])
        if m == 4 and q == 4:
            # the 4 x 4 grid of 16 spp (the default count): with its sizes constant LLVM
            # unrolls and vectorises every loop (18.6-20.8 against 15.1-17.1 M rays/s,
            # rect-lens, pixel and lens patterns, one thread)
            _multijitter_grid(p, purpose, 16, 4, 4, key0, key1, words, perms, out, c * 16)
        else:
            _multijitter_any(p, purpose, spp, m, q, key0, key1, words, perms, out, c * spp)
