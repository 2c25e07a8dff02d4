"""How far a 2D point set is from the lowest star discrepancy known for its size.

`BEST_KNOWN_STAR_2D` holds the optimal L-infinity star discrepancies of n = 1 .. 20
points in the unit square computed by Clement, Doerr, Klamroth and Paquete (2023) with
nonlinear programmes solved to proven optimality, and for n = 30 .. 280 in steps of 10
the star discrepancy of the sets the same authors published in 2025 (not proven
optimal); `best_known_star` looks one up, `compare_star` and `star_ratio` compare a set
with it. `optimal_star_set` is a small optimiser for the lecture: for n <= 5 it tries
every relative order of the points and solves each as a smooth programme (scipy's
SLSQP), reaching the published optima (tested for n <= 4).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from samplers import check_int

from .discrepancy import star_discrepancy_2d

CDKP_2023 = ("F. Clement, C. Doerr, K. Klamroth, L. Paquete, \"Constructing optimal "
             "L-infinity star discrepancy sets\", arXiv:2311.17463 (2023)")
# the 4-decimal values of the paper's 2D optima as reproduced in the README of
# github.com/hockeyguy123/openevolve-star-discrepancy (its column "Known optimal
# star-discrepancy values ... from Clement et al."); the paper's own table was not in
# reach when this was written, and n = 1 .. 5 are recomputed here by `optimal_star_set`
_OPTIMA = (0.6180, 0.3660, 0.2847, 0.2500, 0.2000, 0.1667, 0.1500, 0.1328, 0.1235, 0.1111,
           0.1030, 0.0952, 0.0889, 0.0837, 0.0782, 0.0739, 0.0699, 0.0666, 0.0634, 0.0604)
OPTIMAL_STAR_2D = {n: value for n, value in enumerate(_OPTIMA, start=1)}
CDKP_2025 = ("F. Clement, C. Doerr, K. Klamroth, L. Paquete, \"Searching permutations for "
             "constructing uniformly distributed point sets\", PNAS 122(14) e2424464122 (2025), "
             "sets in github.com/frclement/LowDiscPermu")
# beyond n = 20, the star discrepancy (`z`, as their solver reports it) of the published
# permutation-model sets for n = 30 .. 280 (files Fibo_Shift_N_res_b.txt): upper bounds
# on the optimum, each set's exact D* recomputed 8-10e-7 above z (tests, n = 20, 30, 50)
_PERMUTATION_SETS = {
    30: 0.04308908834153764, 40: 0.034269254678728385, 50: 0.027415477747279184,
    60: 0.02288661106206732, 70: 0.020300751879699104, 80: 0.017827284790231764,
    90: 0.01657356019914145, 100: 0.014916203938629668, 110: 0.013869467883438945,
    120: 0.012713675213675245, 130: 0.011735704365140018, 140: 0.010963306726112185,
    150: 0.010293768890941867, 160: 0.009650402509339052, 170: 0.009243241596122213,
    180: 0.009010600706754404, 190: 0.008536368390504876, 200: 0.00810939321654517,
    210: 0.007723372034325933, 220: 0.007372321367415932, 230: 0.007076463246049398,
    240: 0.006932476803279764, 250: 0.006655176547880531, 260: 0.006399216539340087,
    270: 0.006188877981743956, 280: 0.006091979972408636}
BEST_KNOWN_STAR_2D = {**OPTIMAL_STAR_2D, **_PERMUTATION_SETS}
TABULATED = "n = 1 .. 20 (optimal) and 30 .. 280 in steps of 10 (best published sets)"
DIGITS = 4
OPTIMISER_MAX_N = 5


def best_known_star(n):
    """The lowest known 2D star discrepancy of ``n`` points, or None where none is
    tabulated: ``{"n", "value", "optimal", "digits", "source"}``.

    Examples
    --------
    >>> best_known_star(1)["value"], best_known_star(21), best_known_star(100)["optimal"]
    (0.618, None, False)
    """
    n = check_int(n, "n")
    if n in OPTIMAL_STAR_2D:
        return {"n": n, "value": OPTIMAL_STAR_2D[n], "optimal": True, "digits": DIGITS,
                "source": CDKP_2023}
    if n in _PERMUTATION_SETS:
        return {"n": n, "value": _PERMUTATION_SETS[n], "optimal": False, "digits": 6,
                "source": CDKP_2025}
    return None


def compare_star(star, n):
    """A star discrepancy ``star`` of ``n`` points against the best known for n:
    ``{"n", "star", "best_known", "ratio", "optimal", "source"}`` (the last four None
    where no value is tabulated).

    A ratio below 1 is impossible for a proven optimum beyond its rounding (the table
    has four decimals: 0.99995 / value at worst); past n = 20 it would be a set better
    than the best published one.

    Examples
    --------
    >>> compare_star(0.1478, 16)["ratio"]
    2.0
    """
    best = best_known_star(n) if n >= 1 else None
    return {"n": n, "star": star,
            "best_known": None if best is None else best["value"],
            "ratio": None if best is None else star / best["value"],
            "optimal": None if best is None else best["optimal"],
            "source": None if best is None else best["source"]}


def star_ratio(points):
    """The exact star discrepancy of a 2D set compared with the best known for its size
    (`compare_star`)."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"points must be (n, 2) for the best-known comparison, got {p.shape}")
    return compare_star(star_discrepancy_2d(p), len(p))


def _box_constraints(order, n):
    """The critical boxes of points sorted by x whose y ranks are ``order``: for every
    corner (x_i or 1, y_j or 1), the points a closed box [0, x_i] x [0, y_j] holds and
    an open box [0, a) x [0, b) holds (coordinates distinct, as some optimum has)."""
    y_rank = np.asarray(order)
    closed, opened = [], []
    for i in range(n + 1):                      # i = n: the side x = 1
        for j in range(n + 1):                  # j = n: the side y = 1
            below = (np.arange(n) < i) & (y_rank < j)
            if i < n and j < n:
                at = (np.arange(n) <= i) & (y_rank <= j)
                closed.append((i, j, int(at.sum())))
            opened.append((i, j, int(below.sum())))
    return closed, opened


def _solve_order(order, n, starts, gen):
    """The lowest D* found for points with x ranks 0..n-1 and y ranks ``order``: SLSQP
    on (x, y, D), minimising D under ``count/n - x_i y_j <= D`` (closed boxes) and
    ``a b - count/n <= D`` (open boxes), from ``starts`` random feasible orders."""
    from scipy.optimize import minimize  # on use: scipy.optimize costs 0.3 s

    closed, opened = _box_constraints(order, n)
    inverse = np.argsort(order)                 # the point with y rank k

    def coords(v):
        return np.append(v[:n], 1.0), np.append(v[n:2 * n], 1.0)

    # the y coordinate of the point with y rank j is y[inverse[j]]; rank n is the side 1
    y_of_rank = np.append(inverse, n)
    ci, cj, cc = (np.array(column) for column in zip(*closed))
    oi, oj, oc = (np.array(column) for column in zip(*opened))

    def constraint(v):
        x, y = coords(v)
        d = v[-1]
        return np.concatenate([d - (cc / n - x[ci] * y[y_of_rank[cj]]),
                               d - (x[oi] * y[y_of_rank[oj]] - oc / n)])

    ordering = []                               # x increasing in index, y increasing in rank
    for k in range(n - 1):
        ordering.append((k + 1, k))
        ordering.append((n + inverse[k + 1], n + inverse[k]))
    cons = [{"type": "ineq", "fun": constraint},
            {"type": "ineq", "fun": lambda v: np.array([v[a] - v[b] for a, b in ordering])}]
    best = None
    for _ in range(starts):
        x0 = np.sort(gen.random(n))
        y0 = np.empty(n)
        y0[inverse] = np.sort(gen.random(n))
        v0 = np.concatenate([x0, y0, [1.0]])
        fit = minimize(lambda v: v[-1], v0, jac=lambda v: np.eye(2 * n + 1)[-1],
                       method="SLSQP", constraints=cons, bounds=[(0.0, 1.0)] * (2 * n + 1),
                       options={"maxiter": 500, "ftol": 1e-13})
        if best is None or fit.fun < best.fun:
            best = fit
    x, y = best.x[:n], best.x[n:2 * n]
    return np.column_stack([x, y])


def optimal_star_set(n, *, starts=8, rng=None):
    """A 2D set of ``n <= 5`` points of (near-)optimal star discrepancy, and its D*.

    Every relative order of the points (a permutation of the y ranks against the x
    ranks; an order and its inverse are mirror images, so one of each pair) is solved as
    a smooth programme from ``starts`` random starts; the best set found is checked with
    the exact `analysis.discrepancy.star_discrepancy_2d`, which is what is returned.
    For n = 1 the optimum is ((sqrt 5 - 1)/2, (sqrt 5 - 1)/2) with D* = (sqrt 5 - 1)/2:
    the box [0, x) x [0, 1) holds no point and [0, x] x [0, y] holds one, so
    D* = max(x, y, 1 - x y), smallest at x = y = t with t = 1 - t^2.

    Parameters
    ----------
    n : int
        1 .. 5 (n! / 2 orders; 5 takes a few seconds).
    starts : int
        Random starts per order.
    rng : {None, int, SeedSequence, Generator}

    Returns
    -------
    points : ndarray, shape (n, 2)
    star : float

    References
    ----------
    .. [1] F. Clement, C. Doerr, K. Klamroth, L. Paquete, "Constructing optimal
       L-infinity star discrepancy sets", arXiv:2311.17463, 2023 (the programme over
       orders, and that an optimum with distinct coordinates exists in 2D).
    .. [2] B. E. White, "On optimal extreme-discrepancy point sets in the square",
       Numerische Mathematik 27, 1977 (optima for n <= 6).

    Examples
    --------
    >>> points, star = optimal_star_set(1, rng=0)
    >>> round(star, 6), round((math.sqrt(5) - 1) / 2, 6)
    (0.618034, 0.618034)
    """
    n = check_int(n, "n")
    if n > OPTIMISER_MAX_N:
        raise ValueError(f"n must be at most {OPTIMISER_MAX_N} for this exhaustive optimiser "
                         f"(n! orders), got {n}; best_known_star(n) has the published values "
                         f"for {TABULATED}")
    starts = check_int(starts, "starts")
    gen = np.random.default_rng(rng)
    best_points, best_star = None, math.inf
    for order in itertools.permutations(range(n)):
        if tuple(np.argsort(order)) < order:     # its mirror image was solved already
            continue
        points = np.clip(_solve_order(order, n, starts, gen), 0.0, np.nextafter(1.0, 0.0))
        star = star_discrepancy_2d(points)
        if star < best_star:
            best_points, best_star = points, star
    return best_points, best_star
