"""Rank-1 lattice rules and Kronecker sequences, randomly shifted (Cranley-Patterson).

Both are a table of unshifted points and one uniform shift per pattern and dimension,
added mod 1. Every coordinate is held as a 53-bit fixed-point integer (a multiple of
2^-53), so the shift mod 1 is exact integer arithmetic and the points are exactly the
doubles ``X * 2^-53``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .owen import reverse_bits
from .._pattern import NO_TABLES, StreamPattern
from .._source import CompiledForm
from .._streams import stream_words
from .._validate import as_generator, check_batch, check_int, finish

#: the first 32 components of the embedded lattice sequence's generating vector of
#: Cools, Kuo and Nuyens (2006), "exod2_base2_m20_CKN" in Nuyens' Magic Point Shop:
#: n = 2^m points for every m <= 20, built component by component for the unanchored
#: Sobolev space with order-2 weights (every 2D projection taken into account)
CKN_VECTOR = (1, 182667, 469891, 498753, 110745, 446247, 250185, 118627, 245333, 283199,
              408519, 391023, 246327, 126539, 399185, 461527, 300343, 69681, 516695, 436179,
              106383, 238523, 413283, 70841, 47719, 300129, 113029, 123925, 410745, 211325,
              17489, 511893)
CKN_BITS = 20
FIXED_BITS = 53
_MASK = np.uint64((1 << FIXED_BITS) - 1)
_SCALE = 2.0 ** -FIXED_BITS
SHIFTS = ("random", None)


def fibonacci_index(n):
    """k with F_k = n (F_1 = F_2 = 1, k >= 3), or None when n is no Fibonacci number
    above 1."""
    a, b, k = 1, 2, 3
    while b < n:
        a, b, k = b, a + b, k + 1
    return k if b == n and n >= 2 else None


def _fibonacci(k):
    a, b = 1, 1
    for _ in range(k - 2):
        a, b = b, a + b
    return b


def generating_vector(n, dim):
    """The generating vector `lattice` uses for n points in dim dimensions: (1, F_{k-1})
    for the Fibonacci lattice (dim 2, n = F_k), else `CKN_VECTOR`'s first dim
    components (n <= 2^20)."""
    k = fibonacci_index(n)
    if dim == 2 and k is not None:
        return (1, _fibonacci(k - 1))
    return CKN_VECTOR[:dim]


@lru_cache(maxsize=32)
def lattice_table(n, dim):
    """(n, dim) uint64: `lattice`'s unshifted points as 53-bit fixed-point integers,
    read-only. The Fibonacci lattice in index order i = 0 .. n-1, point (i/n, {i F_{k-1}/n})
    (floor of the value times 2^53); otherwise the first n points of the embedded
    lattice sequence in radical-inverse order, point i = {phi_2(i) z} with phi_2(i) =
    bitreverse_20(i) / 2^20, exact: every prefix of 2^m points is the rank-1 lattice
    {j z / 2^m : j < 2^m}."""
    _check(n, dim, None, "lattice", "random", False)
    z = np.array(generating_vector(n, dim), dtype=np.uint64)
    i = np.arange(n, dtype=np.uint64)
    if dim == 2 and fibonacci_index(n) is not None:
        residues = (i[:, None] * z[None, :]) % np.uint64(n)
        table = np.floor(residues / n * 2.0 ** FIXED_BITS).astype(np.uint64)
    else:
        # phi_2(i) 2^20: i's 20 bits reversed (i < 2^20 here)
        k = (reverse_bits(i) >> np.uint32(32 - CKN_BITS)).astype(np.uint64)
        residues = (k[:, None] * z[None, :]) & np.uint64((1 << CKN_BITS) - 1)
        table = residues << np.uint64(FIXED_BITS - CKN_BITS)
    table.setflags(write=False)
    return table


def kronecker_alpha(dim):
    """Roberts' R_d: alpha_j = g^-j (j = 1 .. dim), g the positive root of
    x^(dim + 1) = x + 1 (the golden ratio for dim = 1), as float64."""
    g = 2.0
    for _ in range(80):                    # Newton's method from above: monotone
        g -= (g ** (dim + 1) - g - 1) / ((dim + 1) * g ** dim - 1)
    return np.array([g ** -(j + 1) % 1.0 for j in range(dim)])


@lru_cache(maxsize=32)
def kronecker_table(n, dim):
    """(n, dim) uint64: `kronecker`'s unshifted points i alpha mod 1 (i = 0 .. n-1) as
    53-bit fixed-point integers, alpha rounded to 53 bits once and the products exact
    mod 2^53, read-only."""
    alpha = np.round(kronecker_alpha(dim) * 2.0 ** FIXED_BITS).astype(np.uint64)
    table = (np.arange(n, dtype=np.uint64)[:, None] * alpha[None, :]) & _MASK
    table.setflags(write=False)
    return table


def _check(n, dim, batch, name, shift, tent):
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    if shift not in SHIFTS:
        raise ValueError(f"shift must be one of {SHIFTS}, got {shift!r}")
    if not isinstance(tent, bool):
        raise TypeError(f"tent must be True or False, got {tent!r}")
    if name == "lattice":
        if dim > len(CKN_VECTOR) and not (dim == 2 and fibonacci_index(n)):
            raise ValueError(f"dim must be <= {len(CKN_VECTOR)} for sampler 'lattice' "
                             f"(the generating vector shipped), got {dim}")
        if n > 1 << CKN_BITS and not (dim == 2 and fibonacci_index(n)):
            raise ValueError(f"n must be <= 2^{CKN_BITS} = {1 << CKN_BITS} for sampler "
                             f"'lattice' (the generating vector's largest rule), got {n}")
    return n, dim, batch


def shift_draws(gen, count, n, dim):
    """The uniform shifts, 53-bit integers (count, dim): all a pattern draws."""
    return gen.integers(0, 1 << FIXED_BITS, size=(count, dim), dtype=np.uint64)


def shifted_points(table, shifts, tent=False):
    """(count, n, dim) float64: ``table`` (n, dim) plus each pattern's ``shifts``
    (count, dim) mod 1 (None: unshifted), then the baker's transform 1 - |2x - 1|
    where ``tent``."""
    fixed = table[None] if shifts is None else (table[None] + shifts[:, None, :]) & _MASK
    points = fixed * _SCALE
    if tent:
        points = 1.0 - np.abs(2.0 * points - 1.0)
    return finish(np.ascontiguousarray(points), len(points))


def _sampler(name, table_of, n, dim, rng, batch, shift, tent):
    n, dim, batch = _check(n, dim, batch, name, shift, tent)
    table = table_of(n, dim)
    shifts = shift_draws(as_generator(rng), batch or 1, n, dim) if shift else None
    points = shifted_points(table, shifts, tent)
    if shifts is None and batch:
        points = np.repeat(points, batch, axis=0)
    return points if batch else points[0]


def lattice(n, dim=2, *, rng=None, batch=None, shift="random", tent=False):
    """Rank-1 lattice points, randomly shifted: x_i = {i z / n + Delta}.

    The Fibonacci lattice z = (1, F_{k-1}) in two dimensions when n = F_k; otherwise
    the embedded lattice sequence of Cools, Kuo and Nuyens (2006) with its published
    generating vector, whose first n points (radical-inverse order) are, for n = 2^m,
    the lattice rule {j z / 2^m}. ``shift='random'`` adds one uniform shift per pattern
    (Cranley and Patterson 1976), which makes every point uniform and patterns
    independent; ``shift=None`` gives the rule itself. ``tent=True`` applies the
    baker's transform 1 - |2x - 1| afterwards (Hickernell 2002), which makes the rule
    integrate non-periodic smooth functions at the rate of periodic ones.

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1``: any Fibonacci number in 2D, else up to 2^20.
        Counts that are no power of two (nor Fibonacci in 2D) take a prefix of the
        sequence, which is no lattice.
    dim : int, optional
        Dimensions, ``1 <= dim <= 32`` (the components shipped).
    rng : {None, int, SeedSequence, Generator}, optional
        Source of the shifts, normalised with `numpy.random.default_rng`.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.
    shift : {'random', None}, optional
    tent : bool, optional

    Returns
    -------
    ndarray
        ``(n, dim)`` float64 in [0, 1), or ``(batch, n, dim)``.

    References
    ----------
    .. [1] R. Cools, F. Y. Kuo, D. Nuyens, "Constructing embedded lattice rules for
       multivariate integration", SIAM J. Sci. Comput. 28(6), 2162-2188, 2006; the
       vector as distributed in D. Nuyens, "The Magic Point Shop of QMC point
       generators and generating vectors" (exod2_base2_m20_CKN).
    .. [2] I. H. Sloan, S. Joe, "Lattice Methods for Multiple Integration", Oxford, 1994
       (the Fibonacci lattice, section 5.4).
    .. [3] R. Cranley, T. N. L. Patterson, "Randomization of number theoretic methods for
       multiple integration", SIAM J. Numer. Anal. 13(6), 1976.
    .. [4] F. J. Hickernell, "Obtaining O(N^-2+eps) convergence for lattice quadrature
       rules", Monte Carlo and Quasi-Monte Carlo Methods 2000, 2002 (the tent transform).

    Examples
    --------
    >>> p = lattice(13, shift=None)                  # the Fibonacci lattice, z = (1, 8)
    >>> (p[1] * 13).round().tolist()
    [1.0, 8.0]
    >>> q = lattice(16, 3, rng=0)
    >>> sorted((q[:, 1] * 16).astype(int).tolist()) == list(range(16))
    True
    """
    return _sampler("lattice", lattice_table, n, dim, rng, batch, shift, tent)


def kronecker(n, dim=2, *, rng=None, batch=None, shift="random"):
    """Kronecker (additive recurrence) points, randomly shifted: x_i = {i alpha + Delta}.

    alpha is Roberts' R_d, alpha_j = g^-j with g the positive root of x^(d+1) = x + 1
    (in 1D the golden ratio's conjugate 0.618...), so the sequence is extensible in n
    with no preferred counts. ``shift='random'`` adds one uniform shift per pattern;
    ``shift=None`` gives the sequence from the origin.

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1``.
    dim : int, optional
        Dimensions, ``dim >= 1``.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of the shifts.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.
    shift : {'random', None}, optional

    Returns
    -------
    ndarray
        ``(n, dim)`` float64 in [0, 1), or ``(batch, n, dim)``.

    References
    ----------
    .. [1] M. Roberts, "The unreasonable effectiveness of quasirandom sequences",
       extremelearning.com.au, 2018 (R_d).
    .. [2] H. Weyl, "Ueber die Gleichverteilung von Zahlen mod. Eins", Math. Ann. 77,
       1916.

    Examples
    --------
    >>> p = kronecker(5, 1, shift=None)
    >>> [round(float(x), 4) for x in p[:, 0]]
    [0.0, 0.618, 0.2361, 0.8541, 0.4721]
    """
    return _sampler("kronecker", kronecker_table, n, dim, rng, batch, shift, False)


def _draws(name):
    def draw(gen, count, n, dim):
        _check(n, dim, count, name, "random", False)
        return shift_draws(gen, count, n, dim)
    return draw


def _build(table_of):
    def build(draws, n, dim):
        return shifted_points(table_of(n, dim), draws)
    return build


def _shifted_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's shifted table (``tables[0]``, the sampler's unshifted points as 53-bit
    integers), built by `shifted_points`: dimension d moves by the 53-bit
    ``w0 << 21 | w1 >> 11`` of the words of the counter (0, pixel, purpose, d)."""
    shifts = np.empty((len(pixels), dim), dtype=np.uint64)
    for d in range(dim):
        words = stream_words(key, pixels, 1, purpose, d)
        shifts[:, d] = (words[0, :, 0] << np.uint64(21)) | (words[1, :, 0] >> np.uint64(11))
    return shifted_points(tables[0].view(np.uint64), shifts)


def _tables(table_of, name):
    def tables(n, dim):
        """ints (n, dim): the unshifted points (53-bit integers), or None where the
        sampler refuses (n, dim)."""
        try:
            _check(n, dim, None, name, "random", False)
        except ValueError:
            return None
        return table_of(n, dim).astype(np.int64), NO_TABLES[1]
    return tables


LATTICE_FORM = CompiledForm(
    _draws("lattice"), _build(lattice_table),
    pattern=StreamPattern("samplers.families.lattice_kernel:shifted_pattern", _shifted_pattern,
                          _tables(lattice_table, "lattice")))
KRONECKER_FORM = CompiledForm(
    _draws("kronecker"), _build(kronecker_table),
    pattern=StreamPattern("samplers.families.lattice_kernel:shifted_pattern", _shifted_pattern,
                          _tables(kronecker_table, "kronecker")))
