"""The scrambled Faure sequence: a (0, s)-sequence in a prime base b >= s, randomised by
Matousek's linear scramble and a digital shift in base b."""

from __future__ import annotations

from functools import lru_cache
from math import comb

import numpy as np

from .._pattern import StreamPattern
from .._source import CompiledForm
from .._streams import bounded, stream_words
from .._validate import as_generator, check_batch, check_int, finish

#: the most dimensions `faure` takes (base 53; the base, and with it the digits a
#: point needs before its structure shows, grows with the dimension)
MAX_DIM = 50
# digits a coordinate carries: the fewest M with b^M >= 2^53, so its last digit lies
# below a double's resolution in [0.5, 1) (53 in base 2, 34 in base 3, 10 in base 53)
_PRECISION = 2.0 ** 53


def _check_dim(dim):
    if dim > MAX_DIM:
        raise ValueError(f"dim must be an integer from 1 to {MAX_DIM} for sampler 'faure' "
                         f"(its base is the smallest prime >= dim), got {dim}")


@lru_cache(maxsize=None)
def faure_base(dim):
    """The base of the Faure sequence in ``dim`` dimensions: the smallest prime >= dim
    (2 for dim <= 2)."""
    base = max(int(dim), 2)
    while any(base % p == 0 for p in range(2, int(base ** 0.5) + 1)):
        base += 1
    return base


@lru_cache(maxsize=None)
def faure_digits(n, dim):
    """(b, M, m): the base, the digits M of each coordinate (the fewest with
    b^M >= 2^53) and the digits m of the indices below n (the fewest with b^m >= n,
    one at least); ValueError past `MAX_DIM` dimensions."""
    _check_dim(dim)
    base = faure_base(dim)
    precision, index = 1, 1
    while base ** precision < _PRECISION:
        precision += 1
    while base ** index < n:
        index += 1
    return base, max(precision, index), index


@lru_cache(maxsize=64)
def generator_matrices(base, dim, m):
    """Faure's generator matrices C_j = P^j mod b, j < dim, truncated to m x m, int64
    (dim, m, m), read-only: (P^j)[r, c] = binomial(c, r) j^(c - r) mod b (C_0 = I)."""
    out = np.zeros((dim, m, m), dtype=np.int64)
    for j in range(dim):
        for c in range(m):
            for r in range(c + 1):
                out[j, r, c] = comb(c, r) * pow(j, c - r, base) % base
    out.setflags(write=False)
    return out


@lru_cache(maxsize=64)
def _weights(base, digits):
    """The integer digit weights b^(M-1-r), int64 (M,), read-only, and the scale b^-M:
    a coordinate is the integer sum z_r b^(M-1-r) of its digits (exact: b^M < 2^63 for
    every base here), times b^-M."""
    weights = np.array([base ** (digits - 1 - r) for r in range(digits)], dtype=np.int64)
    weights.setflags(write=False)
    return weights, 1.0 / float(base ** digits)


def index_digits(n, base, m):
    """The base-b digits a_0 .. a_{m-1} (least significant first) of 0 .. n-1, int64 (n, m)."""
    index = np.arange(n, dtype=np.int64)
    return np.stack([(index // base ** c) % base for c in range(m)], axis=1)


def faure(n, dim=2, *, rng=None, batch=None):
    """The scrambled Faure sequence: Matousek's random linear scramble and a digital
    shift of Faure's (0, s)-sequence in base b, the smallest prime >= dim.

    Point i (base-b digits a_0, a_1, ... least significant first) has coordinate j
    (j < dim) with digits y = L_j C_j a + e_j mod b, x_j = sum_r y_r b^-(r+1), where
    C_j = P^j mod b is Faure's generator matrix (P the upper-triangular Pascal matrix,
    (P^j)[r, c] = binomial(c, r) j^(c - r); C_0 = I, van der Corput in base b), L_j a
    random lower-triangular matrix (uniform digits below the diagonal, uniform nonzero
    digits on it) and e_j uniform random digits, independent per coordinate and pattern.

    Each point is then uniform in [0, 1)^dim (unbiased estimates), and the net
    property survives: every block of b^m consecutive points starting at a multiple of
    b^m is a (0, m, dim)-net in base b (each elementary interval of volume b^-m holds
    one point). L_j has M rows, M the fewest digits with b^M >= 2^53 (53 in base 2, 34
    in base 3, 23 in base 5), and as many columns as the indices below n have digits
    (m, with b^m >= n): the rows below digit m mix the index's digits into the deep
    digits, so each point has its own random place inside its elementary interval (a
    shift alone there would give every point the same one); e_j has M digits. The
    coordinate is the integer sum_r y_r b^(M-1-r), exact in int64, times b^-M, then
    clipped by ``ONE_MINUS``.

    In 2D the base is 2, and the generator matrices (I and Pascal) are those of the first
    two Sobol dimensions: a scrambled (0, 2)-sequence in base 2.

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1``: the first n points of the sequence (nets at
        powers of b).
    dim : int, optional
        Dimensions, ``1 <= dim <= 50``; the base grows with it (53 at 48 to 50).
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
    .. [1] H. Faure, "Discrepance de suites associees a un systeme de numeration (en
       dimension s)", Acta Arithmetica 41, 1982.
    .. [2] J. Matousek, "On the L2-discrepancy for anchored boxes", J. Complexity
       14(4), 1998 (random linear scrambling).

    Examples
    --------
    >>> p = faure(9, 3, rng=0)
    >>> sorted((p[:, 2] * 9).astype(int).tolist()) == list(range(9))
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    _check_dim(dim)
    gen = as_generator(rng)
    points = faure_build(_faure_draws(gen, batch or 1, n, dim), n, dim)
    return points[0] if batch is None else points


def _faure_draws(gen, count, n, dim):
    """A batch's draws: per pattern and dimension, the digits below the scramble's
    diagonal (count, dim, M, m; entries on and above it unread), its diagonal's
    nonzero digits (count, dim, m), then the shift's digits (count, dim, M)."""
    base, digits, m = faure_digits(n, dim)
    lower = gen.integers(0, base, size=(count, dim, digits, m))
    diagonal = gen.integers(1, base, size=(count, dim, m))
    shift = gen.integers(0, base, size=(count, dim, digits))
    return lower, diagonal, shift


def faure_build(draws, n, dim):
    """`faure`'s points (count, n, dim) from its draws (`_faure_draws`): per dimension j
    the scrambled generator matrix G = L_j C_j mod b (M x m), then point i's digits
    z = G a_i + e_j mod b and its coordinate sum_r z_r b^(M-1-r) (int64, exact) times
    b^-M. With zero digits below the diagonal, ones on it and a zero shift (`unscrambled`)
    this is Faure's own sequence."""
    lower, diagonal, shift = (np.asarray(d, dtype=np.int64) for d in draws)
    count = len(lower)
    base, digits, m = faure_digits(n, dim)
    weights, scale = _weights(base, digits)
    row, column = np.arange(digits)[:, None], np.arange(m)[None, :]
    scramble = np.where(row > column, lower, 0)
    scramble[..., np.arange(m), np.arange(m)] = diagonal
    generators = (scramble @ generator_matrices(base, dim, m)) % base      # (count, dim, M, m)
    a = index_digits(n, base, m)
    points = np.empty((count, n, dim))
    for j in range(dim):
        value = np.zeros((count, n), dtype=np.int64)
        for r in range(digits):
            z = (generators[:, j, r, :] @ a.T + shift[:, j, r, None]) % base
            value += z * weights[r]
        points[..., j] = value.astype(np.float64) * scale
    return finish(points, count)


def unscrambled(n, dim):
    """The first n points of Faure's unscrambled sequence in dim dimensions (n, dim): the
    construction of `faure` with L_j = I and e_j = 0."""
    _, digits, m = faure_digits(n, dim)
    draws = (np.zeros((1, dim, digits, m), dtype=np.int64), np.ones((1, dim, m), dtype=np.int64),
             np.zeros((1, dim, digits), dtype=np.int64))
    return faure_build(draws, n, dim)[0]


def _stream_words_needed(base, digits, m):
    """Counters a dimension's pattern draws: base 2, m (column k's 53 bits from words
    0, 1 of counter k, the shift's from words 2, 3 of counter 0); else one digit a
    word, four words a counter, for column k's M - k digits from its diagonal down and
    the shift's M."""
    if base == 2:
        return m
    return (m * digits - m * (m - 1) // 2 + digits + 3) // 4


def _faure_pattern(key, pixels, spp, dim, purpose, tables):
    """A render's scrambled Faure points, built by `faure_build`. Dimension d draws from
    the counters (t, pixel, purpose, d). Base 2: column k of its scramble takes the bits
    under its diagonal from the 53-bit draw w0 << 21 | w1 >> 11 of counter k (bit
    52 - r is row r), its shift the 53 bits w2 << 21 | w3 >> 11 of counter 0. A larger
    base: word t is word t % 4 of counter t // 4; column k takes words from its
    diagonal down (the diagonal 1 + bounded(w, b - 1), the rest bounded(w, b)), the
    columns in turn, then the shift's M digits bounded(w, b)."""
    base, digits, m = faure_digits(spp, dim)
    count = len(pixels)
    lower = np.zeros((count, dim, digits, m), dtype=np.int64)
    diagonal = np.ones((count, dim, m), dtype=np.int64)
    shift = np.empty((count, dim, digits), dtype=np.int64)
    below = (digits - 1 - np.arange(digits)).astype(np.uint64)              # bit of row r
    for d in range(dim):
        words = stream_words(key, pixels, _stream_words_needed(base, digits, m), purpose, d)
        if base == 2:
            columns = (words[0] << np.uint64(21)) | (words[1] >> np.uint64(11))   # (P, m)
            lower[:, d] = (columns[:, None, :] >> below[None, :, None]) & np.uint64(1)
            bits = (words[2][:, 0] << np.uint64(21)) | (words[3][:, 0] >> np.uint64(11))
            shift[:, d] = (bits[:, None] >> below[None, :]) & np.uint64(1)
            continue
        flat = words.transpose(1, 2, 0).reshape(count, -1)                   # word t at [:, t]
        t = 0
        for k in range(m):
            diagonal[:, d, k] = 1 + bounded(flat[:, t], base - 1)
            rows = digits - 1 - k
            lower[:, d, k + 1:, k] = bounded(flat[:, t + 1:t + 1 + rows], base)
            t += 1 + rows
        shift[:, d] = bounded(flat[:, t:t + digits], base)
    return faure_build((lower, diagonal, shift), spp, dim)


def _faure_tables(n, dim):
    """ints (dim, 3 + M + m^2): each dimension's base b, digits M, index digits m, the
    digit weights b^(M-1-r) and its generator matrix C_d row by row; floats (1, 1):
    the scale b^-M. None past `MAX_DIM` dimensions."""
    if dim > MAX_DIM:
        return None
    base, digits, m = faure_digits(n, dim)
    weights, scale = _weights(base, digits)
    matrices = generator_matrices(base, dim, m).reshape(dim, m * m)
    head = np.tile(np.array([base, digits, m], dtype=np.int64), (dim, 1))
    ints = np.concatenate([head, np.tile(weights, (dim, 1)), matrices], axis=1)
    return ints, np.array([[scale]])


FAURE_FORM = CompiledForm(_faure_draws, faure_build,
                          pattern=StreamPattern("samplers.families.faure_kernel:faure_pattern",
                                                _faure_pattern, _faure_tables))
