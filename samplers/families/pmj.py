"""Progressive multi-jittered (0, 2) sequences, generated level by level."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .._pattern import StreamPattern
from .._source import CompiledForm
from .._streams import stream_words
from .._validate import as_generator, check_batch, check_dim_allowed, check_int, finish

# Coordinates are kept as 53-bit fixed-point integers, so every stratum index is
# exact and every value converts to float64 without rounding.
_BITS = 53
_MAX_LEVELS = 32


def _sobol_first_two(bits: int) -> np.ndarray:
    """Direction numbers (2, bits) of Sobol's first two dimensions in closed form.

    Dimension 0 is van der Corput (v_b = 2**(31 - b)); dimension 1 has the Pascal
    triangle mod 2 as generator matrix (digit l + 1 of v_b is C(b, l) mod 2, and by
    Lucas' theorem C(b, l) is odd exactly when l's bits are a subset of b's).
    """
    b = np.arange(bits)[:, None]
    l = np.arange(32)[None, :]
    odd = ((l & b) == l) & (l <= b)
    weights = (1 << (31 - np.arange(32))).astype(np.int64)
    return np.stack([1 << (31 - np.arange(bits)), (odd * weights).sum(axis=1)]).astype(np.int64)


@lru_cache(maxsize=1)
def _sibling_xors() -> np.ndarray:
    """XOR offsets (2, 32): new point ``2**k + i`` takes the empty sibling stratum of
    point ``i ^ xors[d, k]`` in dimension ``d`` at resolution ``2**(k + 1)``.

    For a digital sequence with generator matrix C, points a and b share the first k
    digits of dimension d and differ in digit k + 1 exactly when C (a ^ b) has the
    digits 0...01 at the top. C of a Sobol dimension is upper triangular with a unit
    diagonal (direction number v_b ends with digit b + 1), so the index difference is
    found by back substitution; its bit k is always set, which puts the partner below
    2**k. Owen scrambling keeps this sibling relation, so the offsets hold for every
    scrambled copy.
    """
    direction = _sobol_first_two(_MAX_LEVELS)
    xors = np.zeros((2, _MAX_LEVELS), dtype=np.int64)
    for d in range(2):
        for k in range(_MAX_LEVELS):
            index, acc = 0, 0
            for b in range(k, -1, -1):
                digit = (acc >> (31 - b)) & 1
                target = 1 if b == k else 0
                if digit != target:
                    index |= 1 << b
                    acc ^= int(direction[d, b])
            xors[d, k] = index & ((1 << k) - 1)
    xors.setflags(write=False)
    return xors


def pmj02_draws(gen, count, n):
    """The 53-bit integers pmj02 draws, point by point, uint64 (count, n, 2): point 0's
    coordinates, then each doubling's jitter, dimension 0 before 1 (the order of the
    generator calls; `PMJ02_FORM` draws through it)."""
    draws = np.empty((count, n, 2), dtype=np.uint64)
    draws[:, 0] = gen.integers(0, 2**_BITS, size=(count, 2), dtype=np.uint64)
    size = 1
    while size < n:
        new = min(size, n - size)
        for d in range(2):
            draws[:, size:size + new, d] = gen.integers(0, 2**_BITS, size=(count, new), dtype=np.uint64)
        size *= 2
    return draws


def _pmj02_build(draws, n, dim):
    from ..kernels import pmj02_points

    return pmj02_points(draws, _sibling_xors())


def _pmj02_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's pmj02 points (`samplers.StreamPattern.numpy`): point j's 53-bit draws
    are ``w0 << 21 | w1 >> 11`` (dimension 0) and ``w2 << 21 | w3 >> 11`` (dimension 1)
    of the words of the counter (j, pixel, purpose, 0), and `pmj02_from_draws` builds
    the points from them as `pmj02` does from its generator's."""
    words = stream_words(key, pixels, spp, purpose)
    draws = np.empty((len(pixels), spp, 2), dtype=np.uint64)
    draws[..., 0] = (words[0] << np.uint64(21)) | (words[1] >> np.uint64(11))
    draws[..., 1] = (words[2] << np.uint64(21)) | (words[3] >> np.uint64(11))
    return pmj02_from_draws(draws)


def _pmj02_tables(n, dim):
    """ints (2, 32): the XOR offsets (`sibling_xors`); None but in 2D and for the
    counts pmj02 refuses (beyond 2**32)."""
    if dim != 2 or n > 2**_MAX_LEVELS:
        return None
    # a writable copy: the compiled pattern's signature takes no read-only tables
    return sibling_xors().copy(), np.zeros((0, 0))


PMJ02_FORM = CompiledForm(lambda gen, count, n, dim: pmj02_draws(gen, count, n), _pmj02_build,
                          pattern=StreamPattern("samplers.families.pmj_kernel:pmj02_pattern",
                                                _pmj02_pattern, _pmj02_tables))


def pmj02(n, dim=2, *, rng=None, batch=None):
    """Progressive multi-jittered (0, 2) sequence: every prefix of 2**k points is a
    (0, k, 2)-net.

    Every elementary interval of area 2**-k (any shape 2**-a by 2**-(k-a)) holds
    exactly one of the first 2**k points, so each prefix is at once jittered (for
    even k), N-rooks and multi-jittered, and the sequence can be cut anywhere.

    Built by the stochastic generation of Helmer, Christensen and Kensler [2]: the
    points are made one doubling at a time, each new point placed uniformly at random
    inside the empty sibling of the 1D stratum (at the new resolution) of an earlier
    point picked by an XOR of indices; one vectorised step per doubling, O(N) work.
    The XOR offsets come from the generator matrices of Sobol's first two dimensions,
    which makes the result an Owen-scrambled (0, 2)-sequence [2]: the same
    stratification as Christensen et al.'s pmj02 [1], with the subquadrant order fixed
    by the matrices where [1] draws it at random.

    Parameters
    ----------
    n : int
        Points per pattern, ``1 <= n <= 2**32``; powers of two give complete nets,
        other counts are prefixes of the next one.
    dim : int, optional
        Must be 2.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.

    Returns
    -------
    ndarray
        ``(n, 2)`` float64 in [0, 1), or ``(batch, n, 2)``.

    References
    ----------
    .. [1] P. Christensen, A. Kensler, C. Kilpatrick, "Progressive multi-jittered
       sample sequences", Computer Graphics Forum 37(4) (EGSR), 2018.
    .. [2] A. Helmer, P. Christensen, A. Kensler, "Stochastic generation of (t, s)
       sample sequences", EGSR (Symposium track), 2021.
    .. [3] M. Pharr, "Efficient generation of points that satisfy two-dimensional
       elementary intervals", Journal of Computer Graphics Techniques 8(1), 2019.

    Examples
    --------
    >>> p = pmj02(16, rng=0)
    >>> cells = (p * [4, 4]).astype(int)
    >>> len({tuple(c) for c in cells.tolist()})
    16
    >>> sorted((p[:8, 0] * 8).astype(int).tolist()) == list(range(8))
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    check_dim_allowed(dim, (2,), "pmj02")
    if n > 2**_MAX_LEVELS:
        raise ValueError(f"n must be <= 2**{_MAX_LEVELS} for sampler 'pmj02', got {n}")
    points = pmj02_from_draws(pmj02_draws(as_generator(rng), batch or 1, n))
    return points if batch else points[0]


def pmj02_from_draws(draws):
    """`pmj02`'s patterns (count, n, 2) from its 53-bit draws (count, n, 2), uint64 (the
    numbers `pmj02` takes from its generator, `pmj02_draws`; a renderer may take them
    from its own streams, `PMJ02_FORM`'s pattern).

    Examples
    --------
    >>> import numpy as np
    >>> draws = np.random.default_rng(0).integers(0, 2**53, (1, 8, 2), dtype=np.uint64)
    >>> sorted((pmj02_from_draws(draws)[0, :, 0] * 8).astype(int).tolist()) == list(range(8))
    True
    """
    points = np.array(draws, dtype=np.uint64)            # jitter bits, replaced in place
    if points.ndim != 3 or points.shape[2] != 2:
        raise ValueError(f"draws must be (count, n, 2), got shape {points.shape}")
    n = points.shape[1]
    xors = _sibling_xors()
    full = np.uint64(2**_BITS - 1)
    size, level = 1, 0
    while size < n:
        new = min(size, n - size)
        free = np.uint64(_BITS - level - 1)                  # bits below the new stratum
        index = np.arange(new)
        for d in range(2):
            partner = points[:, index ^ xors[d, level], d]
            sibling = ((partner >> free) ^ np.uint64(1)) << free
            jitter = points[:, size:size + new, d] & (full >> np.uint64(level + 1))
            points[:, size:size + new, d] = sibling | jitter
        size, level = 2 * size, level + 1
    return finish(points * (1.0 / 2.0**_BITS), len(points))


def sibling_xors():
    """`pmj02`'s XOR offsets (2, 32) int64, for compiled consumers (`_sibling_xors`)."""
    return np.ascontiguousarray(_sibling_xors(), dtype=np.int64)
