"""Compiled N-queens pattern (`samplers.families.nqueens`): the base permutation shifted,
flipped and jittered by a render's words, number for number as the family's numpy
pattern (`samplers.families.nqueens._nqueens_pattern`) makes it."""

from __future__ import annotations

import numpy as np

from ..kernels._base import ONE_MINUS, philox4x32_words
from ..kernels._pattern import pattern
from ..kernels._words import bounded_word, pixel_words, word_uniform

# samplers.families.nqueens.TRANSFORM_EXTRA, written here: numba freezes a global into the code
# it caches under this file's stamp, which a change in samplers/families/nqueens.py would not renew
TRANSFORM_EXTRA = np.uint64(1)


@pattern
def nqueens_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """`samplers.families.nqueens._nqueens_pattern`, number for number: queen j of the base
    permutation ints[0] in row (j + s) mod n and column (base[j] + t) mod n, the shift
    (s, t) and the three flips from the counter (0, pixel, purpose, TRANSFORM_EXTRA),
    then jittered in its cell by words 0 and 1 of the counter (j, pixel, purpose, 0)."""
    n = spp
    base = ints[0]
    words = np.empty((4, spp), dtype=np.uint64)
    # x / n is x * (1 / n) exactly when n is a power of two (numpy divides)
    inverse = 1.0 / n if n & (n - 1) == 0 else 0.0
    for c in range(count):
        p = np.uint64(pixels[first + c])
        w0, w1, w2, _ = philox4x32_words(np.uint64(0), p, np.uint64(purpose), TRANSFORM_EXTRA,
                                         key0, key1)
        shift_row, shift_col = bounded_word(w0, n), bounded_word(w1, n)
        top = w2 >> np.uint64(29)
        flip_rows = (top & np.uint64(1)) != 0
        flip_cols = ((top >> np.uint64(1)) & np.uint64(1)) != 0
        transpose = (top >> np.uint64(2)) != 0
        pixel_words(p, purpose, 0, spp, key0, key1, words)
        start = c * spp
        for j in range(n):
            # both sums lie below 2 n: a subtraction where % would divide a sample
            row = j + shift_row
            if row >= n:
                row -= n
            col = base[j] + shift_col
            if col >= n:
                col -= n
            if flip_rows:
                row = n - 1 - row
            if flip_cols:
                col = n - 1 - col
            if transpose:
                row, col = col, row
            x = word_uniform(words[0, j]) + float(row)
            y = word_uniform(words[1, j]) + float(col)
            if inverse != 0.0:
                out[0, start + j] = min(x * inverse, ONE_MINUS)
                out[1, start + j] = min(y * inverse, ONE_MINUS)
            else:
                out[0, start + j] = min(x / n, ONE_MINUS)
                out[1, start + j] = min(y / n, ONE_MINUS)
