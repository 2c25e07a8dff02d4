"""Compiled screen samplers: `zsobol` / `zsobol_joint` and `dithered` patterns from
the image's draws and the pixels' coordinates (see `samplers.kernels`)."""

from __future__ import annotations

import numpy as np

from ..kernels._base import _ONE, ONE_MINUS, jit, owen_coordinate

_GOLDEN64, _ODD64 = np.uint64(0x9E3779B97F4A7C15), np.uint64(0xD1B54A32D192ED03)
_S30, _S27, _S31, _S32 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(32)
_SPLIT1, _SPLIT2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_THREE, _TWENTY_FOUR = np.uint64(3), np.uint64(24)


@jit(inline=True)
def _mix64(z):
    """`samplers.families.zsobol._mix` (SplitMix64's finaliser) of one uint64."""
    z = (z ^ (z >> _S30)) * _SPLIT1
    z = (z ^ (z >> _S27)) * _SPLIT2
    return z ^ (z >> _S31)


@jit(inline=True)
def _permuted_digits(index, bits, seed, permutations, low, below):
    """The digits of `samplers.families.zsobol.permute_digits` of one index of ``bits``
    significant bits at the base-4 levels whose shift is >= ``below`` (``low`` False)
    or < ``below`` (``low`` True), and the last base-2 digit of an odd ``bits`` with
    the low ones; the two ORed are the permuted index."""
    out = np.uint64(0)
    level = 0
    for shift in range(bits - 2, -1, -2):
        if (shift < below) == low:
            higher = index >> np.uint64(shift + 2)
            digit = (index >> np.uint64(shift)) & _THREE
            hashed = _mix64(higher * _GOLDEN64 ^ seed ^ np.uint64(level))
            choice = ((hashed >> _S32) * _TWENTY_FOUR) >> _S32
            out |= permutations[choice * np.uint64(4) + digit] << np.uint64(shift)
        level += 1
    if bits % 2 == 1 and low:
        flip = _mix64((index >> _ONE) * _ODD64 ^ seed ^ np.uint64(level)) & _ONE
        out |= (index & _ONE) ^ flip
    return out


@jit(inline=True)
def _sobol_digits(index, direction, column):
    digits = np.uint64(0)
    b = 0
    while index:
        if index & _ONE:
            digits ^= np.uint64(direction[b, column])
        index >>= _ONE
        b += 1
    return digits


@jit
def zsobol_points(morton, n, log2n, dim, bits, joint, seeds, direction, permutations):
    """`zsobol` / `zsobol_joint` patterns (count, n, dim) of the pixels whose Morton
    indices are ``morton`` (count,), from the image's seeds (dim Owen seeds, then one
    digit-permutation seed per group of dimensions) and Sobol's direction numbers
    (bits, columns), number for number as the numpy sampler computes them.

    Per pixel, the digit levels above its log2 n sample bits and their Sobol digits
    (linear over XOR) are computed once, and each lower level's permutation choice once
    per distinct set of higher digits (few: they vary with a sample's top bits only);
    per sample the permuted low digits (< 2 n: a level may straddle bit log2 n) index
    a table of Sobol digits."""
    count = morton.shape[0]
    groups = 1 if joint else (dim + 1) // 2
    table = np.empty((2 * n, direction.shape[1]), dtype=np.uint64)
    for v in range(2 * n):
        for c in range(direction.shape[1]):
            table[v, c] = _sobol_digits(np.uint64(v), direction, c)
    # the base-4 levels below bit log2n: their shifts and level numbers
    low_shifts = np.array([shift for shift in range(bits - 2, -1, -2) if shift < log2n], dtype=np.int64)
    low_levels = (bits - 2 - low_shifts) // 2
    last_level = (bits - 2) // 2 + 1 if bits >= 2 else 0
    odd = bits % 2 == 1
    choices = np.zeros((groups, max(low_shifts.shape[0], 1), n), dtype=np.uint64)
    flips = np.zeros((groups, n), dtype=np.uint64)
    high = np.empty(dim, dtype=np.uint64)
    out = np.empty((count, n, dim))
    for p in range(count):
        prefix = morton[p] << np.uint64(log2n)
        for group in range(groups):
            seed = seeds[dim + group]
            first, last = (0, dim) if joint else (2 * group, min(2 * group + 2, dim))
            permuted = _permuted_digits(prefix, bits, seed, permutations, False, log2n)
            for d in range(first, last):
                high[d] = _sobol_digits(permuted, direction, d if joint else d - first)
            for i in range(low_shifts.shape[0]):
                above = np.uint64(low_shifts[i] + 2)
                for k in range(max(n >> (low_shifts[i] + 2), 1)):
                    upper = (prefix >> above) | np.uint64(k)
                    hashed = _mix64(upper * _GOLDEN64 ^ seed ^ np.uint64(low_levels[i]))
                    choices[group, i, k] = ((hashed >> _S32) * _TWENTY_FOUR) >> _S32
            if odd:
                for k in range(max(n >> 1, 1)):
                    upper = (prefix >> _ONE) | np.uint64(k)
                    flips[group, k] = _mix64(upper * _ODD64 ^ seed ^ np.uint64(last_level)) & _ONE
        for j in range(n):
            index = prefix | np.uint64(j)
            for group in range(groups):
                low = np.uint64(0)
                for i in range(low_shifts.shape[0]):
                    shift = low_shifts[i]
                    digit = (index >> np.uint64(shift)) & _THREE
                    choice = choices[group, i, j >> (shift + 2)]
                    low |= permutations[choice * np.uint64(4) + digit] << np.uint64(shift)
                if odd:
                    low |= (index & _ONE) ^ flips[group, j >> 1]
                first, last = (0, dim) if joint else (2 * group, min(2 * group + 2, dim))
                for d in range(first, last):
                    digits = high[d] ^ table[low, d if joint else d - first]
                    out[p, j, d] = owen_coordinate(digits, seeds[d])
    return out


@jit
def dithered_points(base, offsets, masks, pixels):
    """`dithered` patterns (count, n, dim): the image's one pattern ``base`` (n, dim)
    shifted toroidally by each pixel's mask values (masks (dim, side, side), per-image
    ``offsets`` (dim, 2)), as the numpy sampler computes them."""
    count, n, dim = pixels.shape[0], base.shape[0], base.shape[1]
    side = masks.shape[1]
    out = np.empty((count, n, dim))
    for p in range(count):
        for d in range(dim):
            shift = masks[d, (pixels[p, 1] + offsets[d, 1]) % side, (pixels[p, 0] + offsets[d, 0]) % side]
            for j in range(n):
                out[p, j, d] = min((base[j, d] + shift) % 1.0, ONE_MINUS)
    return out
