"""Sobol points with hash-based nested uniform (Owen) scrambling (Burley 2020,
Vegdahl 2021)."""

from __future__ import annotations

import numpy as np

from .._pattern import NO_TABLES, StreamPattern
from .qmc import _sobol_direction_numbers, scrambled_sobol_u32
from .._source import CompiledForm
from .._streams import stream_words
from .._validate import ONE_MINUS, as_generator, check_batch, check_int, finish

_U32 = np.uint32


def reverse_bits(x):
    """Reverse the 32 bits of every uint32 in ``x``."""
    x = np.asarray(x, dtype=_U32)
    x = ((x & _U32(0xAAAAAAAA)) >> _U32(1)) | ((x & _U32(0x55555555)) << _U32(1))
    x = ((x & _U32(0xCCCCCCCC)) >> _U32(2)) | ((x & _U32(0x33333333)) << _U32(2))
    x = ((x & _U32(0xF0F0F0F0)) >> _U32(4)) | ((x & _U32(0x0F0F0F0F)) << _U32(4))
    x = ((x & _U32(0xFF00FF00)) >> _U32(8)) | ((x & _U32(0x00FF00FF)) << _U32(8))
    return (x >> _U32(16)) | (x << _U32(16))


def nested_uniform_scramble(x, seed):
    """A hash approximation of Owen's nested uniform scramble of 32-bit digits
    (Laine and Karras 2011, Burley 2020, with Vegdahl's 2021 hash, as pbrt-v4's
    FastOwenScrambler).

    In bit-reversed order, additions and multiplications move information only from
    less to more significant reversed bits, i.e. from leading to trailing digits of the
    original: every output digit depends on the digits above it and the seed alone,
    which is the structure of a nested scramble (and keeps every (t, m, s)-net a net).
    Whether the flips are as independent as Owen's fair coins is a property of the
    constants: Burley's (the first ones used here) gave estimator variances 0.64 to 1.30
    times Owen's (tests/samplers/test_owen.py measures this against a scramble by definition, a
    fair coin per node of the digit tree); Vegdahl's match it within the sampling error.
    """
    return reverse_bits(scramble_reversed(reverse_bits(x), seed))


def scramble_reversed(x, seed):
    """`nested_uniform_scramble` on digits given and returned bit-reversed (a caller
    that builds reversed digits directly skips one reversal)."""
    seed = np.asarray(seed, dtype=_U32)
    x = x ^ x * _U32(0x3D20ADEA)
    x = (x + seed) * ((seed >> _U32(16)) | _U32(1))       # seed broadcasts over x
    x ^= x * _U32(0x05526C56)
    x ^= x * _U32(0x53A22864)
    return x


def sobol_owen(n, dim=2, *, rng=None, batch=None):
    """Sobol points with hash-based Owen scrambling, a fresh seed per pattern and dimension.

    scipy supplies the direction numbers; each dimension of each pattern is scrambled
    by `nested_uniform_scramble` with its own 32-bit seed from ``rng``. For ``n = 2**m``
    the first two dimensions form a (0, m, 2)-net, and on smooth integrands the variance
    falls like N^-3 (RMSE slope about -1.5).

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1`` (powers of two keep the net property).
    dim : int, optional
        Dimensions, ``1 <= dim <= 21201``.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.

    Returns
    -------
    ndarray
        ``(n, dim)`` float64 in [0, 1), or ``(batch, n, dim)``.

    References
    ----------
    .. [1] B. Burley, "Practical hash-based Owen scrambling", Journal of Computer
       Graphics Techniques 9(4), 2020.
    .. [2] A. B. Owen, "Randomly permuted (t, m, s)-nets and (t, s)-sequences", 1995.
    .. [3] N. Vegdahl, "Building a better LK hash", psychopath.io, 2021 (the final hash,
       revised 2021-05-08).

    Examples
    --------
    >>> p = sobol_owen(16, rng=0)
    >>> sorted((p[:, 0] * 16).astype(int).tolist()) == list(range(16))
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    if dim > 21201:
        raise ValueError(f"dim must be <= 21201 for sampler 'sobol-owen', got {dim}")
    count = batch or 1
    base = sobol_base(n, dim)
    seeds = scramble_seeds(as_generator(rng), count, dim)[:, None, :]
    points = nested_uniform_scramble(base, seeds)                    # (count, n, dim)
    return finish(points * (1.0 / 2.0**32), batch)


def _owen_draws(gen, count, n, dim):
    """What sobol_owen uses: the shared digits (n, dim) and its seeds (count, dim)."""
    return sobol_base(n, dim)[0], scramble_seeds(gen, count, dim)


def _owen_build(draws, n, dim):
    digits, seeds = draws
    points = np.empty((len(seeds), n, dim))
    # a dimension at a time: numpy's inner loops then run over the n points, where over
    # (count, n, dim) they ran over dim (a 4096 x 16 x 2 pattern: 1.9 against 2.4 ms)
    for d in range(dim):
        scrambled = nested_uniform_scramble(np.ascontiguousarray(digits[:, d])[None, :],
                                            seeds[:, d, None])
        np.multiply(scrambled, 1.0 / 2.0**32, out=points[..., d])
    return np.minimum(points, ONE_MINUS, out=points)


def _owen_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's Owen-scrambled Sobol points, built by `_owen_build` from the fixed
    digits ``tables[0]`` (spp, dim): dimension d's scramble seed is word d % 4 of the
    counter (0, pixel, purpose, d // 4)."""
    seeds = np.empty((len(pixels), dim), dtype=_U32)
    for extra in range((dim + 3) // 4):
        words = stream_words(key, pixels, 1, purpose, extra)
        for w in range(min(4, dim - 4 * extra)):
            seeds[:, 4 * extra + w] = words[w, :, 0]
    return _owen_build((tables[0].astype(_U32), seeds), spp, dim)


def _owen_tables(n, dim):
    """ints (n, dim): the unscrambled Sobol digits every pixel shares (`sobol_base`);
    None past the 21201 dimensions of `sobol_owen`."""
    if dim > 21201:
        return None
    return sobol_base(n, dim)[0].astype(np.int64), NO_TABLES[1]


SOBOL_OWEN_FORM = CompiledForm(_owen_draws, _owen_build,
                               pattern=StreamPattern("samplers.families.owen_kernel:owen_pattern",
                                                     _owen_pattern, _owen_tables))


def scramble_seeds(gen, count, dim):
    """One 32-bit scramble seed per pattern and dimension, uint32 (count, dim)."""
    return gen.integers(0, 2**32, size=(count, dim), dtype=np.uint64).astype(_U32)


def sobol_base(n, dim):
    """The first ``n`` unscrambled Sobol points as 32-bit digits, uint32 (1, n, dim)."""
    bits = max((n - 1).bit_length(), 1)
    diagonal = (np.uint64(1) << (np.uint64(31) - np.arange(bits, dtype=np.uint64))).astype(_U32)
    return scrambled_sobol_u32(n, _sobol_direction_numbers(dim, bits),
                               np.broadcast_to(diagonal, (1, dim, bits)), np.zeros((1, 1, dim), _U32))
