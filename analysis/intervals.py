"""Confidence intervals from R independent replicates, and how often they hold.

A randomised estimator run R times with independent randomisations gives R
independent, identically distributed estimates; their mean's Student-t interval is
the error bar rendering and QMC users report. Whether it holds (covers the truth in
95 % of cases) is an empirical question: it fails when the replicates are not
independent (a shared scramble), when R is tiny and the estimates skewed, and when a
pixel's estimates take only a few distinct values (all equal: an interval of width 0).
`interval_coverage` measures it against an exact reference.
"""

from __future__ import annotations

import math

import numpy as np

from samplers import check_int

LEVEL = 0.95
RESAMPLES = 999


def _replicates(estimates, name="estimates"):
    x = np.asarray(estimates, dtype=np.float64)
    if x.ndim < 1 or x.shape[0] < 2:
        raise ValueError(f"{name} must hold R >= 2 replicates along its first axis, got shape "
                         f"{x.shape}")
    return x


def _check_level(level):
    if not isinstance(level, (int, float)) or not 0.0 < level < 1.0:
        raise ValueError(f"level must be a confidence level strictly between 0 and 1 (e.g. 0.95), "
                         f"got {level!r}")
    return float(level)


def t_interval(estimates, level=LEVEL):
    """The Student-t interval of the mean of R replicates (the first axis).

    ``mean +- t_{R-1, (1+level)/2} s / sqrt(R)`` with ``s`` the sample standard
    deviation (ddof 1); replicates that are all equal give the interval of width 0.

    Parameters
    ----------
    estimates : array_like, shape (R, ...)
        R >= 2 independent replicates of one estimator (of every pixel, say).
    level : float
        Nominal coverage, in (0, 1).

    Returns
    -------
    low, high : ndarray, shape (...)

    Examples
    --------
    >>> low, high = t_interval([1.0, 2.0, 3.0])
    >>> round(float(low), 4), round(float(high), 4)
    (-0.4841, 4.4841)
    """
    from scipy.special import stdtrit      # the t quantile, without scipy.stats' 0.8 s import

    x = _replicates(estimates)
    level = _check_level(level)
    r = x.shape[0]
    mean = x.mean(axis=0)
    half = float(stdtrit(r - 1, 0.5 + level / 2)) * _spread(x) / math.sqrt(r)
    return mean - half, mean + half


def _spread(x):
    """The sample standard deviation (ddof 1) over the first axis, exactly 0 where the
    replicates are all equal (their mean can differ from them in the last bit, which
    would otherwise give rounding noise a width)."""
    return np.where(np.all(x == x[:1], axis=0), 0.0, x.std(axis=0, ddof=1))


def bootstrap_t_interval(estimates, level=LEVEL, *, resamples=RESAMPLES, rng=None):
    """The bootstrap-t (studentized bootstrap) interval of the mean of R replicates.

    Each of ``resamples`` resamples draws R of the replicates with replacement (the
    same draws for every column, so a whole image costs two matrix products) and gives
    ``t* = (mean* - mean) / se*``; the interval is ``[mean - q_hi se, mean - q_lo se]``
    with ``q_lo, q_hi`` the ``(B + 1) a`` and ``(B + 1)(1 - a)`` order statistics of
    ``t*``, ``a = (1 - level) / 2``, ``B = resamples`` (Davison and Hinkley, section
    5.2). A resample whose replicates are all equal has ``se* = 0``: its ``t*`` is 0
    when its mean equals the estimate and +-infinity otherwise, so an interval built
    from too few distinct values comes out infinite rather than falsely short.
    scipy.stats.bootstrap offers percentile, basic and BCa intervals, not this one.

    Parameters
    ----------
    estimates : array_like, shape (R, ...)
    level : float
    resamples : int or array_like of int, shape (B, R)
        B, at least 19; ``(B + 1) a`` should be an integer (999 for 95 %). Or the
        resamples themselves: row b lists the replicates (indices in 0 .. R-1) that
        resample b draws.
    rng : {None, int, SeedSequence, Generator}

    Returns
    -------
    low, high : ndarray, shape (...)

    References
    ----------
    .. [1] B. Efron, R. J. Tibshirani, "An Introduction to the Bootstrap", Chapman &
       Hall 1993, chapter 12.5.
    .. [2] A. C. Davison, D. V. Hinkley, "Bootstrap Methods and their Application",
       Cambridge University Press 1997, section 5.2.

    Examples
    --------
    >>> low, high = bootstrap_t_interval(np.arange(10.0), rng=0)
    >>> bool(low < 4.5 < high)
    True
    """
    x = _replicates(estimates)
    level = _check_level(level)
    r, shape = x.shape[0], x.shape[1:]
    if np.ndim(resamples) == 0:
        resamples = check_int(resamples, "resamples", minimum=19)
        indices = np.random.default_rng(rng).integers(0, r, (resamples, r))
    else:
        indices = np.asarray(resamples)
        if (indices.ndim != 2 or indices.shape[1] != r or len(indices) < 19
                or not np.issubdtype(indices.dtype, np.integer)
                or indices.min() < 0 or indices.max() >= r):
            raise ValueError(f"resamples must be an int >= 19 or integer indices (B >= 19, "
                             f"R = {r}) in 0..{r - 1}, got shape {indices.shape}")
        resamples = len(indices)
    flat = x.reshape(r, -1)
    mean = flat.mean(axis=0)
    se = _spread(flat) / math.sqrt(r)
    # how often each replicate is drawn in each resample: means and variances by products
    counts = np.zeros((resamples, r))
    np.add.at(counts, (np.arange(resamples)[:, None], indices), 1.0)
    alpha = (1.0 - level) / 2
    lo_rank = max(int(math.floor((resamples + 1) * alpha)) - 1, 0)
    hi_rank = min(int(math.ceil((resamples + 1) * (1 - alpha))) - 1, resamples - 1)
    low = np.empty_like(mean)
    high = np.empty_like(mean)
    weights = counts.T / r                               # (R, B)
    for start in range(0, flat.shape[1], 2048):      # (2048, B) float64 blocks: 16 MB
        cols = slice(start, start + 2048)
        # centred on the replicates' mean: the resample variance loses no digits
        centred = (flat[:, cols] - mean[cols]).T                     # (columns, R)
        m_star = centred @ weights
        se_star = (centred * centred) @ weights
        se_star -= m_star * m_star
        np.maximum(se_star, 0.0, out=se_star)
        np.sqrt(se_star, out=se_star)
        se_star *= math.sqrt(1.0 / (r - 1))          # sqrt(var* / R), var* with ddof 1
        with np.errstate(divide="ignore", invalid="ignore"):
            # m*/0 is +-inf with the sign of m*, and 0/0 (a resample at the mean) is 0
            t_star = np.divide(m_star, se_star, out=m_star)
        t_star[np.isnan(t_star)] = 0.0
        t_star.partition((lo_rank, hi_rank), axis=1)
        q_lo, q_hi = t_star[:, lo_rank], t_star[:, hi_rank]
        s = se[cols]
        with np.errstate(invalid="ignore"):
            low[cols] = np.where(s > 0, mean[cols] - q_hi * s, mean[cols])
            high[cols] = np.where(s > 0, mean[cols] - q_lo * s, mean[cols])
    return low.reshape(shape), high.reshape(shape)


METHODS = {"t": t_interval, "bootstrap-t": bootstrap_t_interval}


ROUNDING = 1e-12


def covers(low, high, truth):
    """Whether ``truth`` lies in the closed interval [low, high] (elementwise), widened by
    ``1e-12 (1 + |truth|)``: a flat pixel's estimates equal its colour exactly while the
    exact reference, an area integral, may differ from it in the last digits."""
    truth = np.asarray(truth, dtype=np.float64)
    slack = ROUNDING * (1.0 + np.abs(truth))
    return (np.asarray(low) - slack <= truth) & (truth <= np.asarray(high) + slack)


def interval_coverage(estimates, truth, level=LEVEL, *, methods=tuple(METHODS), rng=None,
                      resamples=RESAMPLES, bootstrap_columns=None):
    """Empirical coverage of each interval method over the columns of ``estimates``.

    Parameters
    ----------
    estimates : array_like, shape (R, ...)
        R replicates of many estimators (pixels, or groups of integral estimates).
    truth : float or array_like, shape (...)
        The exact values (a reference image).
    methods : sequence of {'t', 'bootstrap-t'}
    rng : seed of the bootstrap resamples.
    bootstrap_columns : int, optional
        Estimate the bootstrap-t coverage from at most this many columns, drawn at
        random without replacement (its cost is ``resamples`` per column, the t
        interval's one); None: every column.

    Returns
    -------
    dict
        ``{method: fraction of columns whose interval covers the truth}``, plus
        ``"constant"``: the fraction of columns whose R replicates are all equal (their
        t interval has width 0 and covers only an exact hit), ``"constant_missed"``: the
        fraction of columns all equal and off the truth (every replicate missed the same
        detail: no interval from them can hold it) and ``"columns"``.

    Examples
    --------
    >>> x = np.random.default_rng(1).normal(size=(8, 4000))
    >>> c = interval_coverage(x, 0.0, methods=("t",))
    >>> 0.93 < c["t"] < 0.97, c["constant"], c["constant_missed"]
    (True, 0.0, 0.0)
    """
    x = _replicates(estimates)
    truth = np.broadcast_to(np.asarray(truth, dtype=np.float64), x.shape[1:])
    unknown = [m for m in methods if m not in METHODS]
    if unknown:
        raise ValueError(f"methods must be from {list(METHODS)}, got {unknown[0]!r}")
    out = {}
    for method in methods:
        if method == "t":
            low, high = t_interval(x, level)
            out[method] = float(np.mean(covers(low, high, truth)))
            continue
        gen = np.random.default_rng(rng)
        flat, wanted = x.reshape(x.shape[0], -1), truth.reshape(-1)
        if bootstrap_columns is not None and flat.shape[1] > bootstrap_columns:
            keep = np.sort(gen.choice(flat.shape[1], bootstrap_columns, replace=False))
            flat, wanted = flat[:, keep], wanted[keep]
        low, high = bootstrap_t_interval(flat, level, resamples=resamples, rng=gen)
        out[method] = float(np.mean(covers(low, high, wanted)))
    constant = np.all(x == x[:1], axis=0)
    out["constant"] = float(np.mean(constant))
    out["constant_missed"] = float(np.mean(constant & ~covers(x[0], x[0], truth)))
    out["columns"] = int(np.prod(x.shape[1:], dtype=np.int64))
    return out


def grouped(values, replicates):
    """``values`` (T, ...) as ``(replicates, T // replicates, ...)``: disjoint groups of
    ``replicates`` consecutive values, the remainder dropped.

    Examples
    --------
    >>> grouped(np.arange(7), 3).tolist()
    [[0, 3], [1, 4], [2, 5]]
    """
    values = np.asarray(values)
    replicates = check_int(replicates, "replicates", minimum=2)
    groups = values.shape[0] // replicates
    if groups < 1:
        raise ValueError(f"replicates={replicates} needs at least {replicates} trials, got "
                         f"{values.shape[0]}")
    kept = values[:groups * replicates].reshape(groups, replicates, *values.shape[1:])
    return np.moveaxis(kept, 1, 0)
