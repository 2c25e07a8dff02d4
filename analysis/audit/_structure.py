"""Stratification read off the points: Latin hypercube per dimension, the t-value of
base-2 2D projections, and the progressive (t, s)-sequence structure."""

from __future__ import annotations

import itertools

import numpy as np

import samplers


def latin(points):
    """One bool per dimension: every interval [k/n, (k+1)/n) holds exactly one point."""
    n = len(points)
    cells = np.floor(points * n).astype(np.int64)
    return [bool(np.array_equal(np.sort(np.clip(column, 0, n - 1)), np.arange(n)))
            for column in cells.T]


def _digits(points, m):
    """The first m binary digits of each coordinate, as integers below 2^m."""
    return np.clip(np.floor(points * 2.0**m).astype(np.int64), 0, 2**m - 1)


def net_t(x, y, m):
    """The smallest t for which the 2^m points (digits x, y below 2^m) form a
    (t, m, 2)-net in base 2: every elementary interval of area 2^(t - m),
    [a 2^-i, (a+1) 2^-i) x [b 2^-j, (b+1) 2^-j) with i + j = m - t, holds 2^t points."""
    for t in range(m + 1):
        if all(np.all(np.bincount((x >> (m - i)) << (m - t - i) | (y >> (m - (m - t - i))),
                                  minlength=2 ** (m - t)) == 2**t)
               for i in range(m - t + 1)):
            return t
    return m                                          # pragma: no cover - t = m always holds


def t_values(points):
    """{"i,j": t} for every pair of dimensions of 2^m points (None if n is not a power
    of two)."""
    n, d = points.shape
    m = n.bit_length() - 1
    if n != 2**m:
        return None
    digits = _digits(points, m)
    return {f"{i},{j}": net_t(digits[:, i], digits[:, j], m)
            for i, j in itertools.combinations(range(d), 2)}


def progressive(points, t=0, dims=(0, 1)):
    """{"prefixes", "blocks"}: whether every power-of-two prefix, and every aligned
    power-of-two block [k 2^m, (k+1) 2^m), of the sequence is a (t, m, 2)-net in the
    two dimensions ``dims`` (a (t, 2)-sequence has both)."""
    n = len(points)
    x_all, y_all = points[:, dims[0]], points[:, dims[1]]
    prefixes = blocks = True
    m = 0
    while 2**m <= n:
        size = 2**m
        for start in range(0, n - size + 1, size):
            x = _digits(x_all[start:start + size], m)
            y = _digits(y_all[start:start + size], m)
            good = net_t(x, y, m) <= t
            if start == 0:
                prefixes &= good
            blocks &= good
        m += 1
    return {"prefixes": bool(prefixes), "blocks": bool(blocks)}


def grid_occupancy(points, cells):
    """Whether the grid of ``cells`` (one count per dimension, product n) holds exactly
    one point in each cell, and the largest count in a cell."""
    cells = np.asarray(cells, dtype=np.int64)
    index = np.clip(np.floor(points * cells).astype(np.int64), 0, cells - 1)
    flat = np.ravel_multi_index(index.T, tuple(cells))
    counts = np.bincount(flat, minlength=int(np.prod(cells)))
    return bool(np.all(counts == 1)), int(counts.max())


def declared_grid(points, declared):
    """{"cells", "one_per_cell", "max_count"} for the grid a sampler declares:
    'balanced' (the most even grid of n cells, `samplers.balanced_factors`, as jittered
    uses) or 'pairs' (an s x s grid in every pair of dimensions, s^2 = n, as an
    orthogonal array of strength 2 gives)."""
    n, dim = points.shape
    if declared == "balanced":
        cells = samplers.balanced_factors(n, dim)
        one, most = grid_occupancy(points, cells)
        return {"cells": list(cells), "one_per_cell": one, "max_count": most}
    if declared == "pairs":
        s = int(round(np.sqrt(n)))
        results = [grid_occupancy(points[:, [i, j]], (s, s))
                   for i, j in itertools.combinations(range(dim), 2)] or [(True, 1)]
        return {"cells": [s, s], "one_per_cell": all(r[0] for r in results),
                "max_count": max(r[1] for r in results)}
    raise ValueError(f"grid must be 'balanced' or 'pairs', got {declared!r}")


def lattice_closed_fraction(points, triples=512, rng=0, tol=1e-9):
    """Fraction of random triples (i, j, k), i != j != k, of a pattern whose x_i - x_j + x_k
    (mod 1) is again one of its points, within ``tol`` on the torus. A rank-1 lattice
    is a group mod 1, so every difference of two points is a point, and a shifted
    lattice (x + Delta) still closes every triple; a prefix of a Kronecker sequence
    closes only the triples whose index i - j + k stays in range, random points none."""
    from scipy.spatial import cKDTree  # on use: scipy.spatial costs 0.26 s

    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    if n < 2:
        return None
    tree = cKDTree(np.mod(points, 1.0), boxsize=1.0)
    gen = np.random.default_rng(rng)
    i = gen.integers(0, n, size=triples)
    j = (i + gen.integers(1, n, size=triples)) % n              # j != i
    k = (j + gen.integers(1, n, size=triples)) % n              # k != j: x_i itself
    candidates = np.mod(points[i] - points[j] + points[k], 1.0)
    candidates[candidates >= 1.0] = 0.0                          # -tiny mod 1 rounds to 1
    distance, _ = tree.query(candidates, p=np.inf)
    return float(np.mean(distance <= tol))
