"""samplers' compiled routines (numba): points rebuilt from a sampler's own draws.

Importing this module imports numba (about 0.3 s), so nothing else in `samplers`
imports it at load time; the compiled forms of the registry (`CompiledForm`) load it
when they build points, and `raytrace`'s kernels call its per-coordinate routines
inside their loops. Each routine repeats, number for number, what the numpy sampler
computes from the same draws:

- `stratum_coordinate`: one coordinate of `uniform` or `jittered` from its uniform;
- `owen_coordinate`: one coordinate of `sobol_owen` from its Sobol digits and seed;
- `pmj02_points`: whole `pmj02` patterns from its 53-bit draws;
- `coded_permutations`: permutations of up to 20 elements from their codes;
- `philox4x32_words`: the counter-based generator of `samplers._streams` (Philox4x32-10);
- `zsobol_points`, `dithered_points`: the screen samplers' patterns from the image's
  draws and the pixels' coordinates.
"""

from __future__ import annotations

import numpy as np

try:
    import numba
except ImportError:                     # pragma: no cover - numba is a dependency
    numba = None

from ._validate import ONE_MINUS


def available() -> bool:
    """Whether numba is installed, so the compiled routines run compiled."""
    return numba is not None


def jit(function=None, *, inline=False):
    """numba.njit with samplab's options (cached on disk, no fast-math, numpy's error
    model: x / 0 gives inf or nan as in the numpy path), or the function itself where
    numba is absent.

    ``inline=True`` inlines a scalar helper into its callers at numba's IR level.
    """
    if function is None:
        return lambda f: jit(f, inline=inline)
    if numba is None:
        return function
    options = {"inline": "always"} if inline else {}
    return numba.njit(cache=True, nogil=True, fastmath=False, error_model="numpy", **options)(function)


@jit(inline=True)
def stratum_coordinate(u, cell, count, scale, jittered):
    """One coordinate of a uniform (jittered=False) or jittered point drawn from the
    uniform ``u``: (u + cell) / count as `samplers.jittered` computes it, then clipped
    below 1. ``scale`` is 1 / count when count is a power of two (the product is then
    the quotient exactly, and far cheaper), else 0."""
    if not jittered:
        return min(u, ONE_MINUS)
    x = (u + cell) * scale if scale != 0.0 else (u + cell) / count
    return min(x, ONE_MINUS)


_U = np.uint64
_MASK32 = np.uint64(0xFFFFFFFF)
_M1, _M2 = np.uint64(0xAAAAAAAA), np.uint64(0x55555555)
_M3, _M4 = np.uint64(0xCCCCCCCC), np.uint64(0x33333333)
_M5, _M6 = np.uint64(0xF0F0F0F0), np.uint64(0x0F0F0F0F)
_M7, _M8 = np.uint64(0xFF00FF00), np.uint64(0x00FF00FF)
_H1, _H2, _H3 = np.uint64(0x3D20ADEA), np.uint64(0x05526C56), np.uint64(0x53A22864)
_ONE, _TWO, _FOUR, _EIGHT, _SIXTEEN = _U(1), _U(2), _U(4), _U(8), _U(16)


@jit(inline=True)
def _reverse32(x):
    """`samplers._owen.reverse_bits` on 32 bits held in a uint64."""
    x = ((x & _M1) >> _ONE) | ((x & _M2) << _ONE)
    x = ((x & _M3) >> _TWO) | ((x & _M4) << _TWO)
    x = ((x & _M5) >> _FOUR) | ((x & _M6) << _FOUR)
    x = ((x & _M7) >> _EIGHT) | ((x & _M8) << _EIGHT)
    return ((x >> _SIXTEEN) | (x << _SIXTEEN)) & _MASK32


@jit(inline=True)
def owen_coordinate(digits, seed):
    """`nested_uniform_scramble` of one 32-bit value, as a coordinate in [0, 1):
    uint32 wrap-around is uint64 arithmetic masked to 32 bits."""
    x = _reverse32(digits)
    x ^= (x * _H1) & _MASK32
    x = (x + seed) & _MASK32
    x = (x * ((seed >> _SIXTEEN) | _ONE)) & _MASK32
    x ^= (x * _H2) & _MASK32
    x ^= (x * _H3) & _MASK32
    return min(float(_reverse32(x)) * (1.0 / 4294967296.0), ONE_MINUS)


_PMJ_BITS = 53


@jit
def pmj02_points(draws, xors):
    """`pmj02`'s patterns from its draws, as float64 (count, n, 2).

    ``draws`` (count, n, 2) holds, point by point, the 53-bit integers pmj02 draws
    (`samplers._pmj.pmj02_draws`); the construction (each new point in the empty
    sibling stratum of its XOR partner) is the one of `pmj02`.
    """
    count, n = draws.shape[0], draws.shape[1]
    points = np.empty((n, 2), dtype=np.uint64)
    out = np.empty((count, n, 2))
    full = np.uint64(2**_PMJ_BITS - 1)
    for p in range(count):
        points[0, 0] = draws[p, 0, 0]
        points[0, 1] = draws[p, 0, 1]
        size, level = 1, 0
        while size < n:
            new = min(size, n - size)
            free = np.uint64(_PMJ_BITS - level - 1)
            mask = full >> np.uint64(level + 1)
            for d in range(2):
                for i in range(new):
                    partner = points[i ^ xors[d, level], d]
                    sibling = ((partner >> free) ^ np.uint64(1)) << free
                    points[size + i, d] = sibling | (draws[p, size + i, d] & mask)
            size, level = 2 * size, level + 1
        for i in range(n):
            out[p, i, 0] = min(float(points[i, 0]) * (1.0 / 2.0**_PMJ_BITS), ONE_MINUS)
            out[p, i, 1] = min(float(points[i, 1]) * (1.0 / 2.0**_PMJ_BITS), ONE_MINUS)
    return out


@jit
def coded_permutations(codes, k):
    """`samplers._permutations.permutations_from_draws` for k <= 20 codes, (rows, k)
    int64 from ``codes`` (rows,) uint64: the same mixed-radix digits driving the same
    Fisher-Yates swaps, one row at a time."""
    out = np.empty((codes.shape[0], k), dtype=np.int64)
    for r in range(codes.shape[0]):
        for t in range(k):
            out[r, t] = t
        rest = codes[r]
        for i in range(k - 1, 0, -1):
            radix = np.uint64(i + 1)
            j = np.int64(rest % radix)
            rest = rest // radix
            held = out[r, i]
            out[r, i] = out[r, j]
            out[r, j] = held
    return out


@jit
def multijitter_points(pi, sigma, jitter):
    """`multijitter`'s points from its column and row permutations pi (count, m, q),
    sigma (count, q, m) and jitter (count, n, 2), with its arithmetic: (u + stratum)
    / n, then clipped below 1."""
    count, m, q = pi.shape
    n = m * q
    out = np.empty_like(jitter)
    for c in range(count):
        for i in range(m):
            for j in range(q):
                k = i * q + j
                out[c, k, 0] = min((jitter[c, k, 0] + float(i * q + pi[c, i, j])) / n, ONE_MINUS)
                out[c, k, 1] = min((jitter[c, k, 1] + float(j * m + sigma[c, j, i])) / n, ONE_MINUS)
    return out


@jit
def oa_points(levels, offsets, uniforms, array, rank, s, multi):
    """`oa`'s points from its level permutations (count, dim, s), fine-offset
    permutations (count, dim, s, s; multi-jittered only), uniforms (count, n, dim) and
    the Bose array with each run's rank in its stratum (n, dim)."""
    count, n, dim = uniforms.shape
    out = np.empty_like(uniforms)
    for c in range(count):
        for i in range(n):
            for j in range(dim):
                coarse = levels[c, j, array[i, j]]
                if multi:
                    fine = offsets[c, j, array[i, j], rank[i, j]]
                    x = (float(coarse * s + fine) + uniforms[c, i, j]) / n
                else:
                    x = (float(coarse) + uniforms[c, i, j]) / s
                out[c, i, j] = min(x, ONE_MINUS)
    return out


_PHILOX_M0, _PHILOX_M1 = np.uint64(0xD2511F53), np.uint64(0xCD9E8D57)
_PHILOX_W0, _PHILOX_W1 = np.uint64(0x9E3779B9), np.uint64(0xBB67AE85)
_SHIFT32 = np.uint64(32)


@jit(inline=True)
def philox4x32_words(c0, c1, c2, c3, k0, k1):
    """Philox4x32-10 of the counter (c0..c3) under the key (k0, k1), all uint64 holding
    32-bit words: the four output words, as `samplers._streams.philox4x32` computes them."""
    for round_ in range(10):
        if round_ > 0:
            k0 = (k0 + _PHILOX_W0) & _MASK32
            k1 = (k1 + _PHILOX_W1) & _MASK32
        p0 = _PHILOX_M0 * c0
        p1 = _PHILOX_M1 * c2
        c0, c1, c2, c3 = ((p1 >> _SHIFT32) ^ c1 ^ k0, p1 & _MASK32,
                          (p0 >> _SHIFT32) ^ c3 ^ k1, p0 & _MASK32)
    return c0, c1, c2, c3


_GOLDEN64, _ODD64 = np.uint64(0x9E3779B97F4A7C15), np.uint64(0xD1B54A32D192ED03)
_S30, _S27, _S31, _S32 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(32)
_SPLIT1, _SPLIT2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_THREE, _TWENTY_FOUR = np.uint64(3), np.uint64(24)


@jit(inline=True)
def _mix64(z):
    """`samplers._zsobol._mix` (SplitMix64's finaliser) of one uint64."""
    z = (z ^ (z >> _S30)) * _SPLIT1
    z = (z ^ (z >> _S27)) * _SPLIT2
    return z ^ (z >> _S31)


@jit(inline=True)
def _permuted_digits(index, bits, seed, permutations, low, below):
    """The digits of `samplers._zsobol.permute_digits` of one index of ``bits``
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
