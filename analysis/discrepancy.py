"""Discrepancies of point sets: scipy's L2 family (in O(n log n) where d <= 2) and the
exact 2D star discrepancy (in O(n log^2 n))."""

from __future__ import annotations

import math

import numpy as np

from ._discrepancy_kernels import (abs_difference_pair_sums, abs_product_pair_sum,
                                   min_product_sum_2d, star_kinetic, star_sweep)

# samplab name -> scipy.stats.qmc.discrepancy method
L2_METHODS = {"l2-star": "L2-star", "centered": "CD", "wrap-around": "WD", "mixture": "MD"}

# For d > 2 only scipy's pairwise sums are known, O(n^2 d): `discrepancies` runs them up
# to this many point pairs times coordinates, n^2 d = 2^26 (4096 points in 4D, 4729 in
# 3D), the four together about 0.5 s a point set on a 2-core AMD EPYC (1-4 ns per pair
# and coordinate), so 32 trials stay near 15 s; above it they are left out (NaN).
# d <= 2 has no limit.
QUADRATIC_LIMIT = 2**26

# scipy's closed forms, coordinate by coordinate (a = |x - 1/2|): the leading term is
# sign * base^d, each single-point factor single0 + single1 a + single2 a^2 (none for
# WD), each pair factor alpha + beta (a_i + a_j) + gamma |x_i - x_j| + delta (x_i - x_j)^2.
_CLOSED_FORMS = {
    "CD": {"sign": 1.0, "base": 13 / 12, "single": (1.0, 0.5, -0.5),
           "alpha": 1.0, "beta": 0.5, "gamma": -0.5, "delta": 0.0},
    "WD": {"sign": -1.0, "base": 4 / 3, "single": None,
           "alpha": 1.5, "beta": 0.0, "gamma": -1.0, "delta": 1.0},
    "MD": {"sign": 1.0, "base": 19 / 12, "single": (5 / 3, -0.25, -0.25),
           "alpha": 15 / 8, "beta": -0.25, "gamma": -0.75, "delta": 0.5},
}


def _as_points(points, dim=None) -> np.ndarray:
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or len(points) == 0:
        raise ValueError(f"points must have shape (n, d) with n >= 1, got {points.shape}")
    if dim is not None and points.shape[1] != dim:
        raise ValueError(f"points must have {dim} columns, got {points.shape[1]}")
    if points.min() < 0.0 or points.max() > 1.0:
        raise ValueError("points must lie in the unit cube [0, 1]^d")
    return points


def l2_discrepancy(points, method="l2-star"):
    """One of scipy's closed-form L2 discrepancies (``scipy.stats.qmc.discrepancy``).

    Returned as scipy returns them: the centred, wrap-around and mixture values are
    Hickernell's closed forms of the *squared* discrepancy (one point at the centre of
    the square: (13/12)**2 - 2 + 1 = 0.1736 centred), the L2-star value is the root.
    For d <= 2 all four take O(n log n) (`centred_family_discrepancy`,
    `l2_star_discrepancy`); for d > 2 scipy's O(n^2 d) pairwise sums, whatever n (see
    `discrepancies` and `QUADRATIC_LIMIT` for the size above which samplab's reports
    leave them out).

    Parameters
    ----------
    points : array_like, shape (n, d)
    method : {'l2-star', 'centered', 'wrap-around', 'mixture'}

    References
    ----------
    .. [1] F. J. Hickernell, "A generalized discrepancy and quadrature error bound",
       Math. Comp. 67, 1998 (centred and wrap-around); Y. Zhou, K. Fang, J. Ning,
       "Mixture discrepancy for quasi-random point sets", J. Complexity 29, 2013.

    Examples
    --------
    >>> round(l2_discrepancy([[0.5, 0.5]], "centered"), 6)
    0.173611
    """
    if method not in L2_METHODS:
        raise ValueError(f"method must be one of {list(L2_METHODS)}, got {method!r}")
    if method == "l2-star":
        return l2_star_discrepancy(points)
    p = _as_points(points)
    if p.shape[1] <= 2:
        return centred_family_discrepancy(p, L2_METHODS[method])
    return _scipy_discrepancy(p, L2_METHODS[method])


def _scipy_discrepancy(points, method):
    """scipy's O(n^2 d) pairwise sum; scipy.stats is imported here, not with the module:
    it takes a second or two, which the O(n log n) forms for d <= 2 do not need."""
    from scipy.stats import qmc  # on use: scipy.stats costs 0.7 s to import

    return float(qmc.discrepancy(points, method=method))


def _fsum(values) -> float:
    return math.fsum(np.asarray(values, dtype=np.float64).ravel().tolist())


def centred_family_discrepancy(points, method):
    """scipy's centred (CD), wrap-around (WD) or mixture (MD) discrepancy of a 1D or
    2D point set in O(n log n), the value ``scipy.stats.qmc.discrepancy`` returns.

    The closed forms (squared discrepancies, ``a = |x - 1/2|``, products over the d
    coordinates, sums over all ordered pairs i, j including i = j):

    - CD: ``(13/12)^d - (2/n) sum_i prod (1 + a/2 - a^2/2)
      + (1/n^2) sum_ij prod (1 + a_i/2 + a_j/2 - |x_i - x_j|/2)``;
    - WD: ``-(4/3)^d + (1/n^2) sum_ij prod (3/2 - |x_i - x_j| + |x_i - x_j|^2)``;
    - MD: ``(19/12)^d - (2/n) sum_i prod (5/3 - a/4 - a^2/4)
      + (1/n^2) sum_ij prod (15/8 - a_i/4 - a_j/4 - 3|x_i - x_j|/4 + |x_i - x_j|^2/2)``.

    Each factor is ``A_ij + gamma |dx_ij|`` with A a polynomial that separates: in the
    centred coordinate ``c = x - 1/2``, ``A_ij = g_i + g_j + h c_i c_j`` with
    ``g = alpha/2 + beta a + delta c^2`` and ``h = -2 delta``. The product of the two
    coordinates' factors, ``A B + gamma (|dx| B + |dy| A) + gamma^2 |dx| |dy|``, then
    needs three kinds of sums: ``sum_ij A B`` from the moments (sums over i of
    products of g, c and their y twins); ``sum_ij |dx| B`` from one sort by x and
    running sums (likewise ``|dy| A`` by y); ``sum_ij |dx| |dy|`` from the sort by x
    and Fenwick trees over the y ranks. Sums carry their rounding errors, so the
    result is good to a few units of 1e-16 in absolute terms (scipy's own sum of n^2
    terms drifts by about n 1e-16).

    Parameters
    ----------
    points : array_like, shape (n, d), d in {1, 2}
    method : {'CD', 'WD', 'MD'}

    Returns
    -------
    float

    References
    ----------
    .. [1] F. J. Hickernell, "A generalized discrepancy and quadrature error bound",
       Math. Comp. 67, 1998 (CD and WD).
    .. [2] Y. Zhou, K. Fang, J. Ning, "Mixture discrepancy for quasi-random point
       sets", J. Complexity 29, 2013 (MD).
    .. [3] S. Heinrich, "Efficient algorithms for computing the L2-discrepancy",
       Math. Comp. 65, 1996 (sums over pairs by sorting and dominance counting).

    Examples
    --------
    >>> round(centred_family_discrepancy([[0.5, 0.5]], "CD"), 6)
    0.173611
    >>> round(centred_family_discrepancy([[0.25], [0.75]], "WD"), 6)
    0.041667
    """
    if method not in _CLOSED_FORMS:
        raise ValueError(f"method must be one of {list(_CLOSED_FORMS)}, got {method!r}")
    form = _CLOSED_FORMS[method]
    p = _as_points(points)
    n, d = p.shape
    if d > 2:
        raise ValueError(f"the O(n log n) form needs d <= 2, got d = {d}")
    centred = p - 0.5
    a = np.abs(centred)
    gamma, h = form["gamma"], -2.0 * form["delta"]
    g = form["alpha"] / 2 + form["beta"] * a + form["delta"] * centred**2
    terms = [form["sign"] * form["base"] ** d]
    if form["single"] is not None:
        s0, s1, s2 = form["single"]
        terms.append(-2.0 / n * _fsum(np.prod(s0 + s1 * a + s2 * a**2, axis=1)))
    pair_terms = []            # pieces of sum_ij prod_k (A + gamma |dx|), before / n^2
    cx, gx = centred[:, 0], g[:, 0]
    by_x = np.argsort(cx, kind="stable")
    if d == 1:
        # sum_ij (g_i + g_j + h c_i c_j + gamma |dx_ij|)
        pair_terms += [2.0 * n * _fsum(gx), h * _fsum(cx) ** 2]
        distance, _ = abs_difference_pair_sums(cx[by_x], np.full(n, 0.5), np.zeros(n))
        pair_terms.append(2.0 * gamma * distance)
    else:
        cy, gy = centred[:, 1], g[:, 1]
        by_y = np.argsort(cy, kind="stable")
        # sum_ij A B with A = g_i + g_j + h c_i c_j, B = gy_i + gy_j + h cy_i cy_j
        pair_terms += [2.0 * n * _fsum(gx * gy), 2.0 * _fsum(gx) * _fsum(gy),
                       2.0 * h * _fsum(gx * cy) * _fsum(cy), 2.0 * h * _fsum(cx * gy) * _fsum(cx),
                       h * h * _fsum(cx * cy) ** 2]
        # gamma sum_ij |dx| B: twice the pairs j < i in x order, where |dx| = dx
        first, second = abs_difference_pair_sums(cx[by_x], gy[by_x], cy[by_x])
        pair_terms += [2.0 * gamma * first, 2.0 * gamma * h * second]
        first, second = abs_difference_pair_sums(cy[by_y], gx[by_y], cx[by_y])
        pair_terms += [2.0 * gamma * first, 2.0 * gamma * h * second]
        # gamma^2 sum_ij |dx| |dy|
        y_rank = np.searchsorted(np.sort(cy), cy, side="left")
        both = abs_product_pair_sum(cx[by_x].copy(), cy[by_x].copy(), y_rank[by_x].copy())
        pair_terms.append(2.0 * gamma * gamma * both)
    terms += [t / n**2 for t in pair_terms]
    return math.fsum(terms)


def _star_inputs(points):
    """The sweep's arguments: distinct coordinates below 1 with 1 appended, each
    point's rank in them, points in x-rank order, and n."""
    p = _as_points(points, dim=2)
    # the distinct coordinates below 1, then 1: a point on the far side x = 1 or y = 1
    # lies in no box [0, a) x [0, b) with a, b <= 1 and takes the last rank, never counted
    xs = np.concatenate([np.unique(p[p[:, 0] < 1.0, 0]), [1.0]])
    ys = np.concatenate([np.unique(p[p[:, 1] < 1.0, 1]), [1.0]])
    x_rank = np.searchsorted(xs[:-1], p[:, 0])
    y_rank = np.searchsorted(ys[:-1], p[:, 1])
    order = np.argsort(x_rank, kind="stable")
    return xs, ys, x_rank[order], y_rank[order], float(len(p))


def star_discrepancy_2d(points, method="kinetic"):
    """Exact L-infinity star discrepancy of a 2D point set: O(n log^2 n) time, O(n)
    memory.

    ``D* = sup |#(P in [0,a) x [0,b)) / n - a b|`` over anchored boxes. The supremum is
    approached at box corners built from the points' coordinates (and 1): from below
    by open boxes ``[0, x_(i)) x [0, y_(j))`` (too few points: ``a b - count/n``) and
    from above by closed boxes ``[0, x_(i)] x [0, y_(j)]`` (too many: ``count/n - a b``).
    A line sweeps the distinct x coordinates; at each stop the largest box value over
    the y coordinates is a maximum over lines in ``a`` (slope ``+-y``, intercept the
    count), kept by a kinetic tournament under the counts' suffix updates
    (`analysis._discrepancy_kernels.star_kinetic`; its O(n^2) twin `star_sweep`, one
    pass over the y coordinates per stop, is the reference it is tested against).
    65,536 points take about half a second and a few megabytes.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Points in [0, 1]^2.
    method : {"kinetic", "sweep"}
        The kinetic tournament, O(n log^2 n), or the O(n^2) sweep it replaced (the
        reference it is tested against, and the benchmark's baseline).

    Returns
    -------
    float

    References
    ----------
    .. [1] P. Shirley, "Discrepancy as a quality measure for sample distributions",
       Eurographics 1991; H. Niederreiter, "Random Number Generation and Quasi-Monte
       Carlo Methods", SIAM 1992, for the critical boxes.
    .. [2] D. P. Dobkin, D. Eppstein, D. P. Mitchell, "Computing the discrepancy with
       applications to supersampling patterns", ACM TOG 15(4), 1996 (the sweep).
    .. [3] J. Basch, L. J. Guibas, J. Hershberger, "Data structures for mobile data",
       J. Algorithms 31(1), 1999 (the kinetic tournament).

    Examples
    --------
    >>> star_discrepancy_2d([[0.0, 0.0], [0.5, 0.5]])
    0.75
    """
    if method not in ("kinetic", "sweep"):
        raise ValueError(f"method must be 'kinetic' or 'sweep', got {method!r}")
    xs, ys, x_rank, y_rank, n = _star_inputs(points)
    kernel = star_kinetic if method == "kinetic" else star_sweep
    return float(kernel(xs, ys, x_rank, y_rank, n) / n)


def l2_star_discrepancy(points):
    """L2-star discrepancy by Warnock's formula, as ``scipy.stats.qmc.discrepancy``
    with ``method='L2-star'`` returns it (the root), in O(n log n) for d <= 2.

    ``D^2 = 3^-d - (2^(1-d) / n) sum_i prod_k (1 - x_ik^2)
    + (1 / n^2) sum_ij prod_k (1 - max(x_ik, x_jk))``. The double sum is the
    quadratic part; with ``u = 1 - x`` it is ``sum_ij min(u_i, u_j) min(v_i, v_j)``,
    which a sort (d = 1) or a sort and Fenwick trees over the second coordinate
    (d = 2) give without visiting pairs. Higher dimensions use scipy's O(n^2) sum.

    Parameters
    ----------
    points : array_like, shape (n, d)

    Returns
    -------
    float

    References
    ----------
    .. [1] T. T. Warnock, "Computational investigations of low-discrepancy point
       sets", in Applications of Number Theory to Numerical Analysis, 1972.
    .. [2] S. Heinrich, "Efficient algorithms for computing the L2-discrepancy",
       Math. Comp. 65, 1996 (the dominance-sum view).

    Examples
    --------
    >>> round(l2_star_discrepancy([[0.5, 0.5]]), 6)
    0.282597
    """
    p = _as_points(points)
    n, d = p.shape
    if d > 2:
        return _scipy_discrepancy(p, "L2-star")
    u = 1.0 - p
    if d == 1:
        u = np.concatenate([u, np.ones((n, 1))], axis=1)    # min(1, 1) = 1
    order = np.argsort(u[:, 0], kind="stable")
    u = np.ascontiguousarray(u[order])
    v_rank = np.searchsorted(np.sort(u[:, 1]), u[:, 1], side="left")
    pairs = min_product_sum_2d(u[:, 0].copy(), u[:, 1].copy(), v_rank)
    single = np.prod(1.0 - p**2, axis=1).sum()
    squared = 3.0**-d - 2.0 ** (1 - d) / n * single + pairs / n**2
    return float(np.sqrt(max(squared, 0.0)))


def quadratic_left_out(n, d, limit=QUADRATIC_LIMIT):
    """Names of the discrepancies `discrepancies` leaves out for n points in d
    dimensions: the L2 family where only scipy's O(n^2 d) pairwise sums exist (d > 2)
    and ``n^2 d`` exceeds ``limit`` (None: no limit). Empty for d <= 2.

    Examples
    --------
    >>> quadratic_left_out(4096, 4), quadratic_left_out(65536, 2)
    ((), ())
    >>> quadratic_left_out(8192, 4)
    ('l2-star', 'centered', 'wrap-around', 'mixture')
    """
    if d <= 2 or limit is None or n * n * d <= limit:
        return ()
    return tuple(L2_METHODS)


def left_out_note(n, d, limit=QUADRATIC_LIMIT):
    """The one line a report prints (on stderr) when `discrepancies` leaves some out
    for n points in d dimensions, else None.

    Examples
    --------
    >>> print(left_out_note(8192, 4))     # one line
    l2-star, centered, wrap-around and mixture discrepancies left out (NaN; null in JSON): ...
    """
    names = quadratic_left_out(n, d, limit)
    if not names:
        return None
    listed = ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else names[0]
    return (f"{listed} discrepancies left out (NaN; null in JSON): {n} points in {d}D need "
            f"scipy's O(n^2 d) pairwise sums, n^2 d = {float(n) * n * d:.3g} > "
            f"analysis.discrepancy.QUADRATIC_LIMIT = {float(limit):.3g}")


def discrepancies(points, *, quadratic_limit=QUADRATIC_LIMIT):
    """Every discrepancy samplab reports, as a dict of floats: the L2 family and, for
    2D points, the exact star discrepancy.

    In d > 2 the L2 family has only scipy's O(n^2 d) pairwise sums; above
    ``quadratic_limit`` pair-coordinates (``n^2 d``, None for no limit) they are left
    out as NaN (`quadratic_left_out`, `left_out_note`). Up to 2D every value is
    computed, in O(n log n) (L2) and O(n log^2 n) (star).

    Examples
    --------
    >>> sorted(discrepancies([[0.5, 0.5]]))
    ['centered', 'l2-star', 'mixture', 'star', 'wrap-around']
    >>> discrepancies(np.full((8193, 4), 0.5))["centered"]
    nan
    """
    p = _as_points(points)
    left_out = quadratic_left_out(*p.shape, limit=quadratic_limit)
    out = {name: math.nan if name in left_out else l2_discrepancy(p, name) for name in L2_METHODS}
    if p.shape[1] == 2:
        out["star"] = star_discrepancy_2d(p)
    return out


def discrepancy_summary(patterns):
    """Mean and standard deviation (ddof 1) over patterns (R, n, d), R >= 2, of each of
    `discrepancies`: ``{name: {"mean", "std"}}``.

    Examples
    --------
    >>> import samplers
    >>> summary = discrepancy_summary(samplers.jittered(16, rng=0, batch=4))
    >>> sorted(summary["star"])
    ['mean', 'std']
    """
    table = [discrepancies(p) for p in patterns]
    return {k: {"mean": float(np.mean([t[k] for t in table])),
                "std": float(np.std([t[k] for t in table], ddof=1))} for k in table[0]}
