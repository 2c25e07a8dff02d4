"""Orthogonal array sampling (Jarosz et al. 2019): Bose's strength-2 arrays, randomised."""

from __future__ import annotations

from functools import lru_cache
from math import isqrt

import numpy as np

from .galois import field_tables, prime_power
from .._pattern import NO_TABLES, StreamPattern
from .._source import CompiledForm
from .._permutations import compiled_decode, permutation_draws, permutations_from_draws
from .._streams import fisher_yates, stream_words, word_uniforms
from .._validate import as_generator, check_batch, check_int, finish

VARIANTS = ("multi-jittered", "jittered")


def oa_accepts(n):
    """Whether `oa` takes n points: 1 or the square of a prime power."""
    s = isqrt(n)
    return n == 1 or (s * s == n and prime_power(s) is not None)


def oa_levels(n):
    """Levels s of the Bose array of n = s^2 runs (s a prime power), or ValueError."""
    if not oa_accepts(n):
        valid = [q * q for q in range(2, 24) if prime_power(q)]
        raise ValueError(f"n must be 1 or the square of a prime power for sampler 'oa' "
                         f"({', '.join(map(str, valid[:10]))}, ...), got {n}")
    return isqrt(n)


def bose_array(s, dim):
    """Bose's OA(s^2, dim, s, 2): (s^2, dim) levels in 0 .. s-1, every pair of columns
    holding every pair of levels exactly once.

    Run i = a s + b has columns a, b, and a + e_k b for the field's nonzero elements
    e_1 .. e_{s-1} (with s prime: (a + k b) mod s), so dim <= s + 1.
    """
    add, mul = field_tables(s)
    a, b = np.divmod(np.arange(s * s), s)
    columns = [a, b] + [add[a, mul[k, b]] for k in range(1, dim - 1)]
    return np.stack(columns[:dim], axis=1)


def _check(n, dim, batch, variant):
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    s = oa_levels(n)
    if n > 1 and dim > s + 1:
        raise ValueError(f"dim must be <= s + 1 = {s + 1} for sampler 'oa' with n = {n} "
                         f"= {s}^2 (a Bose array has at most s + 1 columns), got {dim}")
    return n, dim, batch, s


def oa_draws(gen, count, n, dim, variant="multi-jittered"):
    """Every number `oa` takes from ``gen``, in its order: a permutation of the s levels
    per column, (multi-jittered) a permutation of the s fine offsets per coarse stratum
    and column, then the uniforms."""
    s = max(oa_levels(n), 1)
    # up to 20 levels (400 samples) a permutation is one integer code
    levels = permutation_draws(gen, (count, dim), s)
    offsets = permutation_draws(gen, (count, dim, s), s) if variant == "multi-jittered" else None
    return levels, offsets, gen.random((count, n, dim))


@lru_cache(maxsize=64)
def _runs(s, dim):
    """The Bose array (n, dim) and each run's rank among the runs of its coarse stratum
    in every column (run order), read-only."""
    array = bose_array(s, dim)
    rank = np.empty_like(array)
    for j in range(dim):
        order = np.argsort(array[:, j], kind="stable")
        rank[order, j] = np.tile(np.arange(s), s)
    array.setflags(write=False)
    rank.setflags(write=False)
    return array, rank


def oa_build(draws, n, dim):
    """The points of `oa` from its draws (`oa_draws`), (count, n, dim)."""
    codes_levels, codes_offsets, uniforms = draws
    if n == 1:
        return oa_from_permutations(None, None, uniforms)
    s = isqrt(n)
    levels = permutations_from_draws(codes_levels, s)
    offsets = None if codes_offsets is None else permutations_from_draws(codes_offsets, s)
    return oa_from_permutations(levels, offsets, uniforms)


def oa_runs(s, dim):
    """(array, rank): the Bose array OA(s^2, dim, s, 2) in run order and each run's rank
    among the s runs of its coarse stratum in every column, (s^2, dim) each, read-only.
    The first k columns of ``oa_runs(s, dim)`` are ``oa_runs(s, k)``."""
    return _runs(s, dim)


def oa_from_permutations(levels, offsets, uniforms):
    """`oa` points from their permutations: ``levels`` (count, dim, s) a permutation of
    the s levels per column, ``offsets`` (count, dim, s, s) a permutation of the s fine
    offsets per column and coarse stratum (None: the 'jittered' variant) and
    ``uniforms`` (count, n, dim), n = s^2 >= 4. Run r's coordinate j is
    ``(levels[j, a] s + offsets[j, a, t] + u) / n`` (``(levels[j, a] + u) / s``
    jittered), a = the run's level in column j of the Bose array, t its rank there.
    For n = 1 (no array: one point) the points are the uniforms, and the permutations
    are not read."""
    count, n, dim = uniforms.shape
    if n == 1:
        return finish(uniforms.copy(), count)
    s = isqrt(n)
    array, rank = _runs(s, dim)
    points = np.empty_like(uniforms)
    for j in range(dim):
        # the same s levels in every pattern: gathers along the last axis by one index
        coarse = np.take(levels[:, j, :], array[:, j], axis=1)             # (count, n)
        if offsets is None:
            points[:, :, j] = (coarse + uniforms[:, :, j]) / s
            continue
        # every coarse stratum of a column holds s runs (strength 2): the run of rank t
        # in the stratum of unpermuted level a takes offsets[.., a, t], a permutation of
        # the s fine offsets drawn for that stratum
        fine = np.take(offsets[:, j].reshape(count, s * s), array[:, j] * s + rank[:, j], axis=1)
        points[:, :, j] = ((coarse * s + fine) + uniforms[:, :, j]) / n
    return finish(points, count)


def oa(n, dim=2, *, rng=None, batch=None, variant="multi-jittered"):
    """Orthogonal array points: every pair of dimensions jittered on an s x s grid.

    Bose's strength-2 orthogonal array OA(s^2, dim, s, 2) (``n = s^2``, s a prime
    power, ``dim <= s + 1``) with its levels randomly permuted per column, so that
    every 2D projection has exactly one point in each of its ``s x s`` cells. The
    'jittered' variant puts each point uniformly in its cell; 'multi-jittered' also
    makes every 1D projection a Latin hypercube of ``n`` strata, by a random
    permutation of the fine offsets within each coarse stratum (the paper's MJ-style
    offsets with their shuffle). Unlike Mitsuba's ``orthogonal`` sampler, which rounds
    the sample count up to the next prime square, another n is an error.

    Parameters
    ----------
    n : int
        Points per pattern: 1 or ``s**2`` with s a prime power (4, 9, 16, 25, 49,
        64, 81, 121, 169, 256, 289, ...).
    dim : int, optional
        Dimensions, ``1 <= dim <= s + 1``.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.
    variant : {'multi-jittered', 'jittered'}, optional

    Returns
    -------
    ndarray
        ``(n, dim)`` float64 in [0, 1), or ``(batch, n, dim)``; points in run order.

    References
    ----------
    .. [1] W. Jarosz, A. Enayet, A. Kensler, C. Kilpatrick, P. Christensen, "Orthogonal
       array sampling for Monte Carlo rendering", Computer Graphics Forum 38(4)
       (EGSR), 2019.
    .. [2] R. C. Bose, "On the construction of balanced incomplete block designs",
       Annals of Eugenics 9, 1939.

    Examples
    --------
    >>> p = oa(25, 4, rng=0)
    >>> cells = {(int(x * 5), int(y * 5)) for x, y in p[:, [1, 3]]}
    >>> len(cells)
    25
    >>> sorted((p[:, 2] * 25).astype(int).tolist()) == list(range(25))
    True
    """
    n, dim, batch, _ = _check(n, dim, batch, variant)
    draws = oa_draws(as_generator(rng), batch or 1, n, dim, variant)
    points = oa_build(draws, n, dim)
    return points if batch else points[0]


def oa_jittered(n, dim=2, *, rng=None, batch=None):
    """`oa` with ``variant='jittered'``: each point uniform in its coarse cell."""
    return oa(n, dim, rng=rng, batch=batch, variant="jittered")


def _checked_draws(variant):
    def draw(gen, count, n, dim):
        _check(n, dim, count, variant)
        return oa_draws(gen, count, n, dim, variant)
    return draw


def _compiled_build(draws, n, dim):
    """oa_build by `samplers.kernels.oa_points` (the same arithmetic, one pass)."""
    from ..kernels import oa_points

    codes_levels, codes_offsets, uniforms = draws
    if n == 1:
        return oa_build(draws, n, dim)
    s = isqrt(n)
    array, rank = _runs(s, dim)
    levels = compiled_decode(codes_levels, s)
    multi = codes_offsets is not None
    offsets = compiled_decode(codes_offsets, s) if multi else np.zeros((1, 1, 1, 1), np.intp)
    return oa_points(levels, offsets, uniforms, array, rank, s, multi)


def _stream_points(key, pixels, n, dim, purpose, multi):
    """A render's orthogonal array points (P, n, dim), 'multi-jittered' or 'jittered'
    (``multi`` False), built by `oa_from_permutations` from the words of ``purpose``:
    the counter (i, pixel, purpose, h) serves the pair of columns 2h and 2h + 1, its
    words 0 and 1 the uniforms of run i in those columns, its words 2 and 3 their
    Fisher-Yates draws. Column c's draw at run i = a s + t is the draw at step t
    (t >= 1) of coarse stratum a's fine-offset permutation, and the draw at run t s
    (which no offset step reads) that at step t of the column's level permutation."""
    count = len(pixels)
    uniforms = np.empty((count, n, dim))
    draws = np.empty((count, dim, n), dtype=np.uint64)
    for pair in range((dim + 1) // 2):
        words = stream_words(key, pixels, n, purpose, pair)
        for c in range(2 * pair, min(2 * pair + 2, dim)):
            uniforms[..., c] = word_uniforms(words[c - 2 * pair])
            draws[:, c] = words[2 + c - 2 * pair]
    if n == 1:
        return oa_from_permutations(None, None, uniforms)
    s = isqrt(n)
    grid = draws.reshape(count, dim, s, s)
    levels = fisher_yates(np.ascontiguousarray(grid[..., 0]))
    offsets = fisher_yates(grid) if multi else None
    return oa_from_permutations(levels, offsets, uniforms)


def _oa_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's multi-jittered orthogonal array points (`_stream_points`)."""
    return _stream_points(key, pixels, spp, dim, purpose, True)


def _oa_jittered_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's jittered orthogonal array points (`_stream_points`; the offsets'
    draws are made and not read)."""
    return _stream_points(key, pixels, spp, dim, purpose, False)


def _oa_tables(n, dim):
    """ints (n, 2 dim): the Bose array (`oa_runs`), then each run's rank in its coarse
    stratum, column by column (zeros for n = 1, which has no array); None where `oa`
    refuses (n, dim): n no square of a prime power, or dim > s + 1."""
    if not oa_accepts(n) or (n > 1 and dim > isqrt(n) + 1):
        return None
    if n == 1:
        return np.zeros((1, 2 * dim), dtype=np.int64), NO_TABLES[1]
    array, rank = oa_runs(isqrt(n), dim)
    return np.concatenate([array, rank], axis=1).astype(np.int64), NO_TABLES[1]


OA_FORM = CompiledForm(_checked_draws("multi-jittered"), _compiled_build,
                       pattern=StreamPattern("samplers.families.oa_kernel:oa_pattern", _oa_pattern,
                                             _oa_tables))
OA_JITTERED_FORM = CompiledForm(
    _checked_draws("jittered"), _compiled_build,
    pattern=StreamPattern("samplers.families.oa_kernel:oa_jittered_pattern", _oa_jittered_pattern,
                          _oa_tables))
