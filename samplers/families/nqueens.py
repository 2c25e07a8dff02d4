"""N-queens-like sampling: N-rooks whose cells avoid shared diagonals, unbiased."""

from __future__ import annotations

from functools import lru_cache
import math
from pathlib import Path

import numpy as np

from .._pattern import StreamPattern
from .._source import CompiledForm
from .._streams import bounded, stream_words, word_uniforms
from .._validate import as_generator, check_batch, check_dim_allowed, check_int, finish

# Fixed seed of the base search: the base for each n is the same in every process.
_SEARCH_SEED = 20260101


def toroidal_conflicts(perm: np.ndarray) -> int:
    """Pairs of queens ``(i, perm[i])`` sharing a diagonal or anti-diagonal mod n."""
    n = len(perm)
    rows = np.arange(n)
    diag = np.bincount((perm - rows) % n, minlength=n)
    anti = np.bincount((perm + rows) % n, minlength=n)
    return int((diag * (diag - 1) // 2).sum() + (anti * (anti - 1) // 2).sum())


def plain_conflicts(rows: np.ndarray, cols: np.ndarray) -> int:
    """Pairs of cells on a common diagonal or anti-diagonal of the board (no wrap)."""
    _, diag = np.unique(rows - cols, return_counts=True)
    _, anti = np.unique(rows + cols, return_counts=True)
    return int((diag * (diag - 1) // 2).sum() + (anti * (anti - 1) // 2).sum())


def _swap_delta(counts, old_i, old_j, new_i, new_j):
    """Change in sum C(count, 2) when old_i, old_j leave and new_i, new_j join."""
    leave_i = counts[old_i] - 1
    leave_j = counts[old_j] - (old_j == old_i) - 1
    join_i = counts[new_i] - (new_i == old_i) - (new_i == old_j)
    join_j = counts[new_j] - (new_j == old_i) - (new_j == old_j) + (new_j == new_i)
    return join_i + join_j - leave_i - leave_j


def _search_steps(n: int) -> int:
    """Swap budget: enough for n <= 32 to reach its optimum, bounded work beyond."""
    return min(100 * n + 2000, 20_000, 20_000_000 // n)


def _search(n: int) -> np.ndarray:
    """Min-conflicts local search over row swaps (vectorised over the swap partner)."""
    rng = np.random.default_rng(_SEARCH_SEED + n)
    rows = np.arange(n)
    perm = rng.permutation(n)
    diag = np.bincount((perm - rows) % n, minlength=n)
    anti = np.bincount((perm + rows) % n, minlength=n)
    cost = toroidal_conflicts(perm)
    best_cost, best = cost, perm.copy()
    # Even n needs >= 1 conflict on each family (the diagonal sums cannot all be
    # distinct mod n), so 2 is optimal there; the stop for multiples of 3 is heuristic.
    good_enough = 2 if n % 6 else 3
    for _ in range(_search_steps(n)):
        if best_cost <= good_enough:
            break
        d, a = (perm - rows) % n, (perm + rows) % n
        i = rng.choice(np.flatnonzero((diag[d] > 1) | (anti[a] > 1)))
        delta = (_swap_delta(diag, d[i], d, (perm - i) % n, (perm[i] - rows) % n)
                 + _swap_delta(anti, a[i], a, (perm + i) % n, (perm[i] + rows) % n))
        delta[i] = n * n
        step = delta.min()
        if step > 0 and rng.random() > 0.05:   # occasional uphill moves escape plateaus
            continue
        j = rng.choice(np.flatnonzero(delta == step))
        for k in (i, j):
            diag[d[k]] -= 1
            anti[a[k]] -= 1
        perm[i], perm[j] = perm[j], perm[i]
        for k in (i, j):
            diag[(perm[k] - k) % n] += 1
            anti[(perm[k] + k) % n] += 1
        cost += int(step)
        if cost < best_cost:
            best_cost, best = cost, perm.copy()
    return best


# The search's results for the counts lectures and renderers use most (powers of two
# and squares from 32 on, where it takes 0.3-3 s), stored once: the same permutations
# `_search` returns (tests/samplers/test_permutations.py recomputes some), loaded in microseconds.
BASE_TABLE = Path(__file__).parent.with_name("data") / "nqueens_bases.npz"
TABLE_COUNTS = tuple(sorted({2 ** k for k in range(5, 13)}
                            | {s * s for s in range(6, 33) if math.gcd(s * s, 6) != 1}))


@lru_cache(maxsize=1)
def _stored_bases() -> dict:
    try:
        with np.load(BASE_TABLE, allow_pickle=False) as table:
            return {int(key[1:]): table[key].astype(np.int64) for key in table.files}
    except FileNotFoundError:
        return {}


def write_base_table(path=BASE_TABLE):
    """Run the search for every count of `TABLE_COUNTS` and store the permutations."""
    np.savez_compressed(path, **{f"n{n}": _search(n).astype(np.int16) for n in TABLE_COUNTS})


@lru_cache(maxsize=256)
def _base(n: int) -> tuple[np.ndarray, int]:
    if math.gcd(n, 6) == 1:
        perm = (2 * np.arange(n)) % n          # j = 2i: no toroidal conflicts at all
    elif n in _stored_bases():
        perm = _stored_bases()[n].copy()
    else:
        perm = _search(n)
    perm.setflags(write=False)
    return perm, toroidal_conflicts(perm)


def nqueens_base(n):
    """The base permutation `nqueens` shifts, and its toroidal conflicting pairs.

    ``gcd(n, 6) == 1`` uses ``j = 2i mod n`` (no conflicts); other ``n`` use a seeded
    min-conflicts search, the same result in every process (for the counts of
    `TABLE_COUNTS`, read from its stored results). The conflict count
    bounds the diagonal conflicts of every pattern `nqueens` returns.

    Examples
    --------
    >>> nqueens_base(5)[1], nqueens_base(8)[1]
    (0, 2)
    """
    n = check_int(n, "n")
    if n in (2, 3):
        raise ValueError(f"n must be 1 or >= 4 for sampler 'nqueens', got {n}: no "
                         "permutation of 2 or 3 rooks avoids sharing diagonals")
    return _base(n)


def nqueens(n, dim=2, *, rng=None, batch=None):
    """N-queens-like points: N-rooks whose cells avoid shared diagonals, unbiased.

    Every pattern is a base permutation with few *toroidal* diagonal conflicts
    (`nqueens_base`), shifted by a uniformly random toroidal offset ``(s, t)`` and
    transformed by a uniformly random symmetry of the square, then jittered within
    its cells. The shift alone makes every cell of the ``n x n`` board occupied with
    probability exactly ``1/n``; a uniform pick among plain N-queens solutions would
    not (corner cells are rarer). Shifts and symmetries preserve toroidal
    diagonals, and a plain diagonal conflict is a toroidal one, so each pattern has
    at most ``nqueens_base(n)[1]`` conflicting pairs: none when ``gcd(n, 6) == 1``,
    at most 3 for the other ``n <= 32`` (see ``docs/samplers.md`` beyond).

    Parameters
    ----------
    n : int
        Points per pattern: 1 or ``n >= 4`` (2 and 3 have no solution).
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
    .. [1] P. Shirley, "Discrepancy as a quality measure for sample distributions",
       Eurographics 1991; the N-queens refinement of N-rooks is the lecture's.
    .. [2] G. Polya, "Uber die 'doppelt-periodischen' Losungen des n-Damen-Problems",
       1918 (toroidal solutions exist exactly when gcd(n, 6) = 1).

    Examples
    --------
    >>> p = nqueens(7, rng=0)
    >>> cells = (p * 7).astype(int)
    >>> len(set(cells[:, 0] - cells[:, 1])) == len(set(cells[:, 0] + cells[:, 1])) == 7
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    points = _nqueens_build(_nqueens_draws(as_generator(rng), batch or 1, n, dim), n, dim)
    return points if batch else points[0]


def _nqueens_draws(gen, count, n, dim):
    """nqueens' draws: the cyclic shifts, the flips and transposition, the jitter."""
    check_dim_allowed(dim, (2,), "nqueens")
    nqueens_base(n)                          # refuses 2 and 3 before any draw
    shift = gen.integers(0, n, size=(count, 2, 1))
    flips = gen.integers(0, 2, size=(count, 3, 1)).astype(bool)
    return shift, flips, gen.random((count, n, 2))


def _nqueens_build(draws, n, dim):
    shift, flips, jitter = draws
    base, _ = nqueens_base(n)
    rows = (np.arange(n) + shift[:, 0]) % n
    cols = (base + shift[:, 1]) % n
    rows = np.where(flips[:, 0], n - 1 - rows, rows)
    cols = np.where(flips[:, 1], n - 1 - cols, cols)
    rows, cols = np.where(flips[:, 2], cols, rows), np.where(flips[:, 2], rows, cols)
    points = jitter.copy()
    points[..., 0] += rows
    points[..., 1] += cols
    points /= n
    return finish(points, len(points))


def nqueens_patterns(shifts, flips, jitter):
    """`nqueens`' patterns (count, n, 2) from given transforms: ``shifts`` (count, 2)
    toroidal offsets in [0, n), ``flips`` (count, 3) booleans (flip rows, flip columns,
    transpose) and ``jitter`` (count, n, 2) in [0, 1); what `nqueens` builds from the
    numbers it draws, for renderers that take them from their own streams
    (`NQUEENS_FORM`'s pattern).

    Examples
    --------
    >>> import numpy as np
    >>> nqueens_patterns([[0, 0]], [[0, 0, 0]], np.zeros((1, 5, 2))).shape
    (1, 5, 2)
    """
    jitter = np.asarray(jitter, dtype=np.float64)
    count, n = jitter.shape[:2]
    shifts = np.asarray(shifts, dtype=np.int64).reshape(count, 2, 1)
    flips = np.asarray(flips, dtype=bool).reshape(count, 3, 1)
    nqueens_base(n)
    return _nqueens_build((shifts, flips, jitter), n, 2)


#: the counter's last word of a pattern's transform (its jitter's is 0)
TRANSFORM_EXTRA = 1


def _nqueens_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's N-queens points (`samplers.StreamPattern.numpy`).

    Point j's jitter is words 0 and 1 of the counter (j, pixel, purpose, 0) as
    uniforms; the pattern's transform comes from the counter (0, pixel, purpose,
    `TRANSFORM_EXTRA`): the toroidal shift of rows and of columns ``bounded(w0, n)``
    and ``bounded(w1, n)``, and the flips of rows, of columns and the transposition
    the top three bits of w2 (bits 29, 30, 31). `nqueens_patterns` then builds the
    points, as `nqueens` does from its generator's numbers.
    """
    words = stream_words(key, pixels, spp, purpose)
    transform = stream_words(key, pixels, 1, purpose, TRANSFORM_EXTRA)[..., 0]
    shifts = np.stack([bounded(transform[0], spp), bounded(transform[1], spp)], axis=1)
    top = transform[2] >> np.uint64(29)
    flips = np.stack([(top >> np.uint64(b)) & np.uint64(1) for b in range(3)], axis=1).astype(bool)
    jitter = np.stack([word_uniforms(words[0]), word_uniforms(words[1])], axis=-1)
    return nqueens_patterns(shifts, flips, jitter)


def _nqueens_tables(n, dim):
    """ints (1, n): the base permutation (`nqueens_base`); None but in 2D and for the
    counts nqueens refuses (2 and 3: the generator's draw then says why)."""
    if dim != 2 or n in (2, 3):
        return None
    return nqueens_base(n)[0].astype(np.int64)[None, :], np.zeros((0, 0))


NQUEENS_FORM = CompiledForm(
    _nqueens_draws, _nqueens_build,
    pattern=StreamPattern("samplers.families.nqueens_kernel:nqueens_pattern", _nqueens_pattern,
                          _nqueens_tables))
