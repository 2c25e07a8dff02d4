"""Compiled per-pixel pattern of the scrambled Faure sequence (`samplers.families.faure`),
number for number as `samplers.families.faure._faure_pattern` makes it with
`faure_build`: the same draws from the same words, the same integer digits, the same
sum times b^-M."""

from __future__ import annotations

import numpy as np

from ..kernels._base import ONE_MINUS, jit, philox4x32_words
from ..kernels._pattern import pattern
from ..kernels._words import bounded_word

_ZERO = np.uint64(0)
_LOW = np.uint64(21)
_HIGH = np.uint64(11)


@jit(inline=True)
def _fill(words, counter, p, purpose, d, key0, key1):
    w0, w1, w2, w3 = philox4x32_words(np.uint64(counter), p, np.uint64(purpose), np.uint64(d),
                                      key0, key1)
    words[0] = w0
    words[1] = w1
    words[2] = w2
    words[3] = w3


@jit
def _base2(p, purpose, d, key0, key1, digits, m, matrix, columns, out, start, spp):
    """Base 2: column k of the scramble is the 53-bit draw of counter k below its
    diagonal bit 52 - k, and a 1 there; column c of L C the XOR of L's columns k with
    C[k, c] = 1; point i the shift XOR the columns of i's bits."""
    top = digits - 1
    shift = np.uint64(0)
    for k in range(m):
        w0, w1, w2, w3 = philox4x32_words(np.uint64(k), p, np.uint64(purpose), np.uint64(d),
                                          key0, key1)
        diagonal = np.uint64(1) << np.uint64(top - k)
        columns[k] = ((w0 << _LOW) | (w1 >> _HIGH)) & (diagonal - np.uint64(1)) | diagonal
        if k == 0:
            shift = ((w2 << _LOW) | (w3 >> _HIGH)) & ((np.uint64(1) << np.uint64(digits)) - np.uint64(1))
    for c in range(m - 1, -1, -1):                 # column c of L C needs L's columns k <= c
        column = np.uint64(0)
        for k in range(c + 1):
            if matrix[k * m + c]:
                column ^= columns[k]
        columns[c] = column
    scale = 2.0 ** -digits
    for i in range(spp):
        value = shift
        for c in range(m):
            if (i >> c) & 1:
                value ^= columns[c]
        out[d, start + i] = min(float(np.int64(value)) * scale, ONE_MINUS)


@jit
def _draw_digits(p, purpose, d, key0, key1, base, digits, m, lower, shift):
    """A larger base: word t of the dimension is word t % 4 of the counter
    (t // 4, pixel, purpose, d); column k of the scramble takes its diagonal
    (1 + bounded(w, b - 1)) and the M - 1 - k digits below it, the columns in turn, then
    the shift its M digits."""
    t = 0
    words = np.empty(4, dtype=np.uint64)
    for k in range(m):
        for r in range(k, digits):
            if t % 4 == 0:
                _fill(words, t // 4, p, purpose, d, key0, key1)
            if r == k:
                lower[r, k] = 1 + bounded_word(words[t % 4], base - 1)
            else:
                lower[r, k] = bounded_word(words[t % 4], base)
            t += 1
    for r in range(digits):
        if t % 4 == 0:
            _fill(words, t // 4, p, purpose, d, key0, key1)
        shift[r] = bounded_word(words[t % 4], base)
        t += 1


@pattern
def faure_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """The scrambled Faure points of each pixel; ``ints`` and ``floats`` the tables of
    `samplers.families.faure._faure_tables`. Base 2 works on 53-bit columns (a point is
    the XOR of its index's columns and the shift); a larger base on digits."""
    base, digits, m = ints[0, 0], ints[0, 1], ints[0, 2]
    scale = floats[0, 0]
    lower = np.zeros((digits, m), dtype=np.int64)
    generator = np.empty((digits, m), dtype=np.int64)
    shift = np.empty(digits, dtype=np.int64)
    columns = np.empty(m, dtype=np.uint64)
    index = np.empty(m, dtype=np.int64)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for d in range(dim):
            matrix = ints[d, 3 + digits:]                     # C_d, row k at [k * m:]
            if base == 2:
                _base2(p, purpose, d, key0, key1, digits, m, matrix, columns, out, start, spp)
                continue
            _draw_digits(p, purpose, d, key0, key1, base, digits, m, lower, shift)
            for r in range(digits):
                for c in range(m):
                    total = 0
                    for k in range(min(r, c) + 1):            # L lower, C upper triangular
                        total += lower[r, k] * matrix[k * m + c]
                    generator[r, c] = total % base
            for i in range(spp):
                rest = i
                for c in range(m):
                    index[c] = rest % base
                    rest //= base
                value = 0
                for r in range(digits):
                    z = shift[r]
                    for c in range(m):
                        z += generator[r, c] * index[c]
                    value += (z % base) * ints[d, 3 + r]
                out[d, start + i] = min(float(value) * scale, ONE_MINUS)
