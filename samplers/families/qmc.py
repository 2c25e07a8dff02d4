"""Scrambled Sobol and Halton (scipy.stats.qmc)."""

from __future__ import annotations

from functools import lru_cache
import itertools
import math
import warnings
from pathlib import Path

import numpy as np

from .._pattern import NO_TABLES, StreamPattern
from .._source import CompiledForm
from .._streams import bounded, fisher_yates, stream_words
from .._validate import as_generator, check_batch, check_int, finish

_TWO32 = 2.0**32


# scipy's direction numbers for the first 32 dimensions and 32 bits (n up to 2**32),
# shipped so that a render need not import scipy.stats (~0.5 s); made once by
# scipy_direction_numbers(32, 32) and tested equal to it
_TABLE = Path(__file__).parent.with_name("data") / "sobol_directions.npy"
_TABLE_DIMS, _TABLE_BITS = 32, 32


@lru_cache(maxsize=None)
def _direction_table() -> np.ndarray:
    table = np.load(_TABLE)
    table.setflags(write=False)
    return table


def _sobol_direction_numbers(dim: int, bits: int) -> np.ndarray:
    """scipy's first ``bits`` Sobol direction numbers per dimension, uint32 (dim, bits):
    from the shipped table where it reaches, else from scipy."""
    if dim <= _TABLE_DIMS and bits <= _TABLE_BITS:
        return _direction_table()[:dim, :bits]
    return scipy_direction_numbers(dim, bits)


@lru_cache(maxsize=64)
def scipy_direction_numbers(dim: int, bits: int) -> np.ndarray:
    """scipy's first ``bits`` Sobol direction numbers per dimension, uint32 (dim, bits).

    scipy emits points in Gray-code order, x_j = XOR of v_k over the set bits of
    gray(j) = j ^ (j >> 1), so v_k is its point number 2**(k+1) - 1. Reading them off
    the points takes 2**bits points (4 GiB at 28 bits, what a 16384-wide zsobol render
    asks for), so they come from the engine's table of them (its ``_sv``), checked
    against its first 2**min(bits, 12) points; where that table is missing or differs,
    from the points up to 24 bits, and a ValueError beyond.
    """
    from scipy.stats import qmc  # scipy.stats costs ~0.5 s: loaded only when used

    engine = qmc.Sobol(dim, scramble=False, bits=32)
    table = np.asarray(getattr(engine, "_sv", np.zeros((0, 0))))
    check = min(bits, 12)
    if table.shape[0] == dim and table.shape[1] >= bits:
        direction = table[:, :bits].astype(np.uint32)
        points = (engine.random_base2(check) * _TWO32).astype(np.uint32)
        if np.array_equal(points[2 ** np.arange(1, check + 1) - 1].T, direction[:, :check]):
            direction.setflags(write=False)
            return direction
        engine.reset()
    if bits > 24:
        raise ValueError(f"Sobol direction numbers beyond 24 bits need scipy's table of them "
                         f"(Sobol._sv), which this scipy lacks; {bits} bits asked for")
    points = engine.random_base2(bits)
    direction = (points[2 ** np.arange(1, bits + 1) - 1] * _TWO32).astype(np.uint32).T
    direction.setflags(write=False)
    return direction


def _lms_columns(gen: np.random.Generator, shape: tuple[int, ...], bits: int) -> np.ndarray:
    """Columns 0..bits-1 (MSB first) of random lower-triangular binary matrices.

    Column c has its diagonal bit (significance 31 - c) set and uniform bits below.
    """
    c = np.arange(bits, dtype=np.uint64)
    diagonal = np.uint64(1) << (np.uint64(31) - c)
    below = gen.integers(0, 2**32, size=shape + (bits,), dtype=np.uint64) & (diagonal - np.uint64(1))
    return (diagonal | below).astype(np.uint32)


def scrambled_sobol_u32(n, direction, columns, shift):
    """The first ``n`` Sobol points under given linear scrambles and digital shifts.

    ``direction`` (dim, bits) holds the direction numbers v_k, ``columns``
    (batch, dim, bits) the first columns of each lower-triangular matrix L and
    ``shift`` (batch, 1, dim) the XOR shifts; returns uint32 (batch, n, dim). With
    ``columns`` = the diagonal bits and ``shift`` = 0 this is scipy's unscrambled set.
    """
    batch, dim, bits = columns.shape
    # Scramble the generator matrix once per pattern: L v_k, where v_k has bits only
    # at significance 31..31-k, so only the first k+1 columns of L take part.
    scrambled_v = np.zeros((batch, dim, bits), dtype=np.uint32)
    for c in range(bits):
        has_bit = ((direction >> np.uint32(31 - c)) & np.uint32(1)).astype(bool)  # (dim, bits)
        scrambled_v ^= np.where(has_bit, columns[..., c:c + 1], np.uint32(0))
    # Points in scipy's Gray-code order by reflection: gray(2**k + i) is
    # 2**k | gray(2**k - 1 - i), so x[2**k + i] = x[2**k - 1 - i] ^ v_k.
    points = np.zeros((batch, n, dim), dtype=np.uint32)
    for k in range(bits):
        start, stop = 2**k, min(2 ** (k + 1), n)
        points[:, start:stop] = points[:, start - 1::-1][:, : stop - start] ^ scrambled_v[:, None, :, k]
    points ^= shift
    return points


def sobol(n, dim=2, *, rng=None, batch=None):
    """Scrambled Sobol points: linear matrix scramble plus digital shift.

    One pattern (``batch=None``) is ``scipy.stats.qmc.Sobol(dim, scramble=True)``'s
    first ``n`` points. A batch applies the same scramble, Matousek's random
    lower-triangular matrix times the generator matrix followed by a random XOR
    shift, to scipy's unscrambled points, independently per pattern and vectorised,
    since creating one scipy engine per pixel costs about a millisecond each.

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1``. Powers of two give (0, m, 2)-nets in the first
        two dimensions; other ``n`` take the first ``n`` points of the next power of
        two, which loses the net balance (scipy warns about it; samplab does not pass
        the warning on, and the convergence rate of non-powers is measurably worse).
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
    .. [1] I. M. Sobol', "On the distribution of points in a cube and the approximate
       evaluation of integrals", USSR Comput. Math. Math. Phys. 7(4), 1967.
    .. [2] J. Matousek, "On the L2-discrepancy for anchored boxes", J. Complexity
       14(4), 1998 (linear matrix scrambling).

    Examples
    --------
    >>> p = sobol(16, rng=0)
    >>> sorted((p[:, 0] * 16).astype(int).tolist()) == list(range(16))
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    if dim > 21201:
        raise ValueError(f"dim must be <= 21201 for sampler 'sobol', got {dim}")
    gen = as_generator(rng)
    if batch is None:
        from scipy.stats import qmc

        engine = qmc.Sobol(dim, scramble=True, rng=gen)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            return finish(engine.random(n)[None], None)
    return _sobol_build(_sobol_draws(gen, batch, n, dim), n, dim)


def _sobol_draws(gen, count, n, dim):
    """A batch's draws: the scramble matrices' columns, then the digital shifts."""
    if dim > 21201:
        raise ValueError(f"dim must be <= 21201 for sampler 'sobol', got {dim}")
    bits = max((n - 1).bit_length(), 1)
    columns = _lms_columns(gen, (count, dim), bits)
    shift = gen.integers(0, 2**32, size=(count, 1, dim), dtype=np.uint64).astype(np.uint32)
    return columns, shift


def _sobol_build(draws, n, dim):
    columns, shift = draws
    bits = columns.shape[-1]
    scrambled = scrambled_sobol_u32(n, _sobol_direction_numbers(dim, bits), columns, shift)
    return finish(scrambled * (1.0 / _TWO32), len(columns))


def sobol_directions(dim, bits):
    """scipy's first ``bits`` Sobol direction numbers of dimensions 0 .. dim-1, uint32
    (dim, bits), read-only (the table `sobol` scrambles)."""
    return _sobol_direction_numbers(dim, bits)


def sobol_from_draws(below, shift, n):
    """`sobol`'s points from its random bits: ``below`` (count, dim, bits) uint32 words
    whose bits under column c's diagonal (significance 31 - c) fill column c of each
    lower-triangular scramble matrix, ``shift`` (count, dim) the digital shifts;
    (count, n, dim) float64, bits = max(bit_length(n - 1), 1)."""
    below = np.asarray(below, dtype=np.uint64)
    diagonal = np.uint64(1) << (np.uint64(31) - np.arange(below.shape[-1], dtype=np.uint64))
    columns = (diagonal | (below & (diagonal - np.uint64(1)))).astype(np.uint32)
    shift = np.asarray(shift, dtype=np.uint64).astype(np.uint32)[:, None, :]
    return _sobol_build((columns, shift), n, below.shape[1])


def _first_primes(count: int) -> list[int]:
    primes, candidate = [], 2
    while len(primes) < count:
        if all(candidate % p for p in primes if p * p <= candidate):
            primes.append(candidate)
        candidate += 1
    return primes


@lru_cache(maxsize=8)
def _all_permutations(base: int) -> np.ndarray:
    return np.array(list(itertools.permutations(range(base))), dtype=np.float64)


def _random_permutations_small(gen, shape, base):
    """Uniform random permutations of range(base), ``shape + (base,)``, as floats."""
    if base <= 7:        # pick one of base! permutations from a table
        table = _all_permutations(base)
        return table[gen.integers(0, len(table), size=shape)]
    return np.argsort(gen.random(shape + (base,)), axis=-1).astype(np.float64)


def halton(n, dim=2, *, rng=None, batch=None):
    """Scrambled Halton points: random digit permutations of the radical inverses.

    One pattern is ``scipy.stats.qmc.Halton(dim, scramble=True)``'s first ``n``
    points. A batch applies the same scramble (an independent random permutation of
    the digits at each digit position, per dimension, as scipy and Owen 2017 do) to
    every pattern at once: the digits of indices below ``n`` are permuted
    explicitly, and the positions past them, where every index has digit 0,
    contribute one uniform random tail per pattern.

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1``.
    dim : int, optional
        Dimensions, ``dim >= 1`` (dimension k uses the k-th prime as base).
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
    .. [1] J. H. Halton, "On the efficiency of certain quasi-random sequences of
       points in evaluating multi-dimensional integrals", Numer. Math. 2, 1960.
    .. [2] A. B. Owen, "A randomized Halton algorithm in R", arXiv:1706.02808, 2017.

    Examples
    --------
    >>> p = halton(9, rng=0)
    >>> sorted((p[:, 1] * 9).astype(int).tolist()) == list(range(9))
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    gen = as_generator(rng)
    if batch is None:
        from scipy.stats import qmc

        return finish(qmc.Halton(dim, scramble=True, rng=gen).random(n)[None], None)
    return _halton_build(_halton_draws(gen, batch, n, dim), n, dim)


def first_primes(count):
    """The first ``count`` primes: the bases of `halton`'s dimensions."""
    return list(_first_primes(count))


def halton_digits(base, n):
    """(positions, explicit): how many base-``base`` digits `halton` gives a coordinate
    (scipy's count) and how many of them vary over the indices below n."""
    return _halton_digits(base, n)


def _halton_digits(base, n):
    """(positions, explicit): scipy's digit count for ``base`` and how many of those
    digits vary over the indices below n."""
    positions = max(math.ceil(54 / math.log2(base)) - 1, 1)
    explicit = 1
    while base**explicit < n and explicit < positions:
        explicit += 1
    return positions, explicit


def _halton_draws(gen, count, n, dim):
    """Per dimension: the digit permutations of the varying positions, then the
    random digits of the rest."""
    draws = []
    for base in _first_primes(dim):
        positions, explicit = _halton_digits(base, n)
        perms = _random_permutations_small(gen, (count, explicit), base)        # (count, L, b)
        draws.append((perms, gen.integers(0, base, size=(count, positions - explicit))))
    return draws


def _halton_weights(base, positions):
    """The digit weights base^-(l + 1), l < positions, float64."""
    return float(base) ** -(np.arange(positions) + 1.0)


def _halton_build(draws, n, dim):
    """`halton`'s points (count, n, dim) from its draws (`_halton_draws`): per dimension
    the digit permutations (count, explicit, base) of the positions that vary below n
    and the random digits (count, positions - explicit) of the rest.

    Point i's coordinate is the sum of its permuted digits' weights position by
    position, the largest weight first, plus the random digits' weights summed in the
    same order: a fixed order of additions, which compiled code repeats bit for bit
    (`samplers.families.qmc_kernel.halton_pattern`; a matrix product would sum in the order
    of whichever BLAS numpy has).
    """
    count = len(draws[0][0])
    index = np.arange(n)
    points = np.empty((count, n, dim))
    for axis, (base, (perms, tail_digits)) in enumerate(zip(_first_primes(dim), draws)):
        positions, explicit = _halton_digits(base, n)
        weights = _halton_weights(base, positions)
        # each permuted digit's weight taken once, then gathered by point i's digits
        scaled = perms * weights[:explicit, None]
        value = np.take(scaled[:, 0], index % base, axis=1)
        for position in range(1, explicit):
            value += np.take(scaled[:, position], (index // base ** position) % base, axis=1)
        rest = np.zeros(count)
        for m in range(positions - explicit):
            rest += tail_digits[:, m] * weights[explicit + m]
        points[..., axis] = value + rest[:, None]
    return finish(points, count)


def _sobol_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's scrambled Sobol points, built by `sobol_from_draws`: dimension d's
    scramble column c takes the bits under its diagonal from word 0 of the counter
    (c, pixel, purpose, d), its digital shift is word 1 of (0, pixel, purpose, d)."""
    bits = max((spp - 1).bit_length(), 1)
    below = np.empty((len(pixels), dim, bits), dtype=np.uint64)
    shift = np.empty((len(pixels), dim), dtype=np.uint64)
    for d in range(dim):
        words = stream_words(key, pixels, bits, purpose, d)
        below[:, d] = words[0]
        shift[:, d] = words[1][:, 0]
    return sobol_from_draws(below, shift, spp)


def _sobol_tables(n, dim):
    """ints (dim, bits): the direction numbers `sobol` scrambles (`sobol_directions`);
    None past its 21201 dimensions."""
    if dim > 21201:
        return None
    return sobol_directions(dim, max((n - 1).bit_length(), 1)).astype(np.int64), NO_TABLES[1]


def _halton_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's scrambled Halton points, built by `_halton_build`: dimension d (base b,
    the d-th prime) takes word 0 of the counter (l b + t, pixel, purpose, d) as the draw
    at step t of the Fisher-Yates permutation of position l's digits, and word
    1 + m % 3 of the counter (m // 3, pixel, purpose, d), bounded to b, as its m-th
    random digit past the positions that vary below spp."""
    count = len(pixels)
    draws = []
    for d, base in enumerate(_first_primes(dim)):
        positions, explicit = _halton_digits(base, spp)
        tail = positions - explicit
        words = stream_words(key, pixels, max(explicit * base, (tail + 2) // 3), purpose, d)
        perms = fisher_yates(words[0][:, :explicit * base].reshape(count, explicit, base))
        m = np.arange(tail)
        draws.append((perms, bounded(words[1 + m % 3, :, m // 3].T, base)))
    return _halton_build(draws, spp, dim)


def _halton_tables(n, dim):
    """ints (dim, 3): each dimension's base, digit positions and positions that vary
    below n (`halton_digits`); floats (dim, 53): its digit weights base^-(l + 1), zero
    past its positions (base 2 has the most, 53)."""
    bases = _first_primes(dim)
    rows = np.array([(base, *_halton_digits(base, n)) for base in bases], dtype=np.int64)
    weights = np.zeros((dim, 53))
    for d, (base, positions, _) in enumerate(rows):
        weights[d, :positions] = _halton_weights(int(base), int(positions))
    return rows, weights


SOBOL_FORM = CompiledForm(_sobol_draws, _sobol_build,
                          pattern=StreamPattern("samplers.families.qmc_kernel:sobol_pattern",
                                                _sobol_pattern, _sobol_tables))
HALTON_FORM = CompiledForm(_halton_draws, _halton_build,
                           pattern=StreamPattern("samplers.families.qmc_kernel:halton_pattern",
                                                 _halton_pattern, _halton_tables))
