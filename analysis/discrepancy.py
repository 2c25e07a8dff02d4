"""Discrepancies of point sets: scipy's L2 family (L2-star by a sort where d <= 2) and
the exact 2D star discrepancy."""

from __future__ import annotations

import numpy as np
from scipy.stats import qmc

# samplab name -> scipy.stats.qmc.discrepancy method
L2_METHODS = {"l2-star": "L2-star", "centered": "CD", "wrap-around": "WD", "mixture": "MD"}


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
    return float(qmc.discrepancy(_as_points(points), method=L2_METHODS[method]))


def star_discrepancy_2d(points):
    """Exact L-infinity star discrepancy of a 2D point set: O(n^2) time, O(n) memory.

    ``D* = sup |#(P in [0,a) x [0,b)) / n - a b|`` over anchored boxes. The supremum is
    approached at box corners built from the points' coordinates (and 1): from below
    by open boxes ``[0, x_(i)) x [0, y_(j))`` (too few points: ``a b - count/n``) and
    from above by closed boxes ``[0, x_(i)] x [0, y_(j)]`` (too many: ``count/n - a b``).
    A line sweeps the distinct x coordinates holding one count per y coordinate, so
    65,536 points take seconds and a few megabytes.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Points in [0, 1]^2.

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

    Examples
    --------
    >>> star_discrepancy_2d([[0.0, 0.0], [0.5, 0.5]])
    0.75
    """
    from ._discrepancy_kernels import star_sweep

    p = _as_points(points, dim=2)
    n = len(p)
    # the distinct coordinates below 1, then 1: a point on the far side x = 1 or y = 1
    # lies in no box [0, a) x [0, b) with a, b <= 1 and takes the last rank, never counted
    xs = np.concatenate([np.unique(p[p[:, 0] < 1.0, 0]), [1.0]])
    ys = np.concatenate([np.unique(p[p[:, 1] < 1.0, 1]), [1.0]])
    x_rank = np.searchsorted(xs[:-1], p[:, 0])
    y_rank = np.searchsorted(ys[:-1], p[:, 1])
    order = np.argsort(x_rank, kind="stable")
    return float(star_sweep(xs, ys, x_rank[order], y_rank[order], float(n)) / n)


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
        return float(qmc.discrepancy(p, method="L2-star"))
    from ._discrepancy_kernels import min_product_sum_2d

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


def discrepancies(points):
    """Every discrepancy samplab reports, as a dict (star only for 2D points)."""
    p = _as_points(points)
    out = {name: l2_discrepancy(p, name) for name in L2_METHODS}
    if p.shape[1] == 2:
        out["star"] = star_discrepancy_2d(p)
    return out
