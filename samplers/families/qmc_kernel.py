"""Compiled per-pixel patterns of scrambled Sobol and Halton (`samplers.families.qmc`): their
scrambles from a render's words, number for number as `samplers.families.qmc._sobol_pattern`
(`sobol_from_draws`) and `_halton_pattern` (`_halton_build`) make them."""

from __future__ import annotations

import numpy as np

from ..kernels._base import ONE_MINUS
from ..kernels._pattern import pattern
from ..kernels._words import pixel_words, shuffle_words, word_uniform

_ONE = np.uint64(1)
_BIT31 = np.uint64(31)
_WORD_BITS = np.uint64(32)


@pattern
def sobol_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """Matousek's scramble of Sobol's generator matrices and a digital shift per
    dimension: dimension d's scramble column c takes the bits under its diagonal from
    word 0 of the counter (c, pixel, purpose, d), its shift is word 1 of (0, pixel,
    purpose, d); ``ints[d]`` its direction numbers; the points in scipy's Gray-code
    order."""
    bits = ints.shape[1]
    words = np.empty((4, bits), dtype=np.uint64)
    scrambled = np.empty(bits, dtype=np.uint64)
    points = np.empty(spp, dtype=np.uint64)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for d in range(dim):
            pixel_words(p, purpose, d, bits, key0, key1, words)
            shift = words[1, 0]
            # the lower-triangular matrix times each direction number, column by column
            for k in range(bits):
                v = np.uint64(ints[d, k])
                acc = np.uint64(0)
                for c in range(bits):
                    if (v >> (_BIT31 - np.uint64(c))) & _ONE:
                        diagonal = _ONE << (_BIT31 - np.uint64(c))
                        acc ^= diagonal | (words[0, c] & (diagonal - _ONE))
                scrambled[k] = acc
            # Gray-code order by reflection: x[2^k + i] = x[2^k - 1 - i] ^ v_k
            points[0] = 0
            for k in range(bits):
                low = 1 << k
                stop = min(2 << k, spp)
                for i in range(stop - low):
                    points[low + i] = points[low - 1 - i] ^ scrambled[k]
            for i in range(spp):
                out[d, start + i] = min(word_uniform(points[i] ^ shift), ONE_MINUS)


@pattern
def halton_pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    """Owen's random digit permutations of the radical inverses: dimension d (``ints[d]``
    = base b, digit positions, positions that vary below spp; ``floats[d, l]`` =
    b^-(l + 1)) takes word 0 of the counter (l b + t, pixel, purpose, d) as step t of
    position l's Fisher-Yates and word 1 + m % 3 of (m // 3, pixel, purpose, d),
    bounded to b, as its m-th random digit past them. Sums as `_halton_build` does:
    the permuted digits' weights position by position, then the random digits'."""
    widest, explicit_most = 1, 1
    for d in range(dim):
        base, positions, explicit = ints[d, 0], ints[d, 1], ints[d, 2]
        widest = max(widest, explicit * base, (positions - explicit + 2) // 3)
        explicit_most = max(explicit_most, explicit * base)
    words = np.empty((4, widest), dtype=np.uint64)
    perms = np.empty(explicit_most, dtype=np.int64)
    scaled = np.empty(explicit_most)
    digits = np.empty(explicit_most, dtype=np.int64)
    for q in range(count):
        p = np.uint64(pixels[first + q])
        start = q * spp
        for d in range(dim):
            base, positions, explicit = ints[d, 0], ints[d, 1], ints[d, 2]
            tail = positions - explicit
            pixel_words(p, purpose, d, max(explicit * base, (tail + 2) // 3), key0, key1, words)
            for position in range(explicit):
                shuffle_words(perms, words[0], position * base, base)
            rest = 0.0
            for m in range(tail):
                digit = (words[1 + m % 3, m // 3] * np.uint64(base)) >> _WORD_BITS
                rest += float(digit) * floats[d, explicit + m]
            # each digit's permuted value scaled once, and point i's digits counted up
            # like an odometer (no division a sample): a point costs `explicit` additions
            for position in range(explicit):
                digits[position] = 0
                for digit in range(base):
                    scaled[position * base + digit] = (float(perms[position * base + digit])
                                                       * floats[d, position])
            for i in range(spp):
                value = scaled[digits[0]]
                for position in range(1, explicit):
                    value += scaled[position * base + digits[position]]
                out[d, start + i] = min(value + rest, ONE_MINUS)
                for position in range(explicit):
                    digits[position] += 1
                    if digits[position] < base:
                        break
                    digits[position] = 0
