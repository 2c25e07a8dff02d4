"""The compiled routines' base: numba's options, the per-coordinate routines and the
patterns rebuilt from the samplers' own draws (see `samplers.kernels`)."""

from __future__ import annotations

import numpy as np

try:
    import numba
except ImportError:                     # pragma: no cover - numba is a dependency
    numba = None

from .._validate import ONE_MINUS
from ._cache import install_locator


def available() -> bool:
    """Whether numba is installed, so the compiled routines run compiled."""
    return numba is not None


def jit(function=None, *, inline=False, signature=None):
    """numba.njit with samplab's options (cached on disk in the per-user folder of
    `samplers.kernels.cache_root`, no fast-math, numpy's error model: x / 0 gives inf or
    nan as in the numpy path), or the function itself where numba is absent.

    ``inline=True`` inlines a scalar helper into its callers at numba's IR level;
    ``signature`` compiles the function eagerly for that numba signature (a compiled
    pattern's, `samplers.kernels.pattern`, so the engine can call it through a pointer).
    """
    if function is None:
        return lambda f: jit(f, inline=inline, signature=signature)
    if numba is None:
        return function
    options = {"inline": "always"} if inline else {}
    if signature is not None:
        options["signature_or_function"] = signature
    install_locator()
    try:
        return numba.njit(cache=True, nogil=True, fastmath=False, error_model="numpy", **options)(function)
    except RuntimeError as exc:
        if "no locator available" not in str(exc):
            raise
    # code with no source file to key a cache by (exec'd, as the tutorial's tests run it)
    return numba.njit(cache=False, nogil=True, fastmath=False, error_model="numpy", **options)(function)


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
    """`samplers.families.owen.reverse_bits` on 32 bits held in a uint64."""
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
    (`samplers.families.pmj.pmj02_draws`); the construction (each new point in the empty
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
