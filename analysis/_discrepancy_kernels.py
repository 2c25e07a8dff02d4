"""Compiled sweeps behind `analysis.discrepancy`: exact 2D star in O(n) memory, L2-star
in O(n log n) for one and two dimensions.

Kept apart from `discrepancy` because importing it imports numba (through
`samplers.kernels.jit`), which a caller of the scipy forms alone need not pay for.
"""

from __future__ import annotations

import numpy as np

from samplers.kernels import jit


@jit(inline=True)
def _largest(sign, a, ys, counts):
    """max over j of sign * (a * ys[j] - counts[j]), sign +-1, with eight running
    maxima: one would make every element wait for the comparison before it."""
    m0 = m1 = m2 = m3 = m4 = m5 = m6 = m7 = -np.inf
    size = len(ys)
    stop = size - size % 8
    for j in range(0, stop, 8):
        m0 = max(m0, sign * (a * ys[j] - counts[j]))
        m1 = max(m1, sign * (a * ys[j + 1] - counts[j + 1]))
        m2 = max(m2, sign * (a * ys[j + 2] - counts[j + 2]))
        m3 = max(m3, sign * (a * ys[j + 3] - counts[j + 3]))
        m4 = max(m4, sign * (a * ys[j + 4] - counts[j + 4]))
        m5 = max(m5, sign * (a * ys[j + 5] - counts[j + 5]))
        m6 = max(m6, sign * (a * ys[j + 6] - counts[j + 6]))
        m7 = max(m7, sign * (a * ys[j + 7] - counts[j + 7]))
    for j in range(stop, size):
        m0 = max(m0, sign * (a * ys[j] - counts[j]))
    return max(max(max(m0, m1), max(m2, m3)), max(max(m4, m5), max(m6, m7)))


@jit
def star_sweep(xs, ys, x_rank, y_rank, n):
    """Largest n * local discrepancy over the critical anchored boxes, sweeping x.

    ``xs`` (length mx + 1) and ``ys`` (length my + 1) are the distinct coordinates below
    1 with 1.0 appended; ``x_rank``, ``y_rank`` give each point's index in them (a
    coordinate 1 takes the last, which no box counts), points sorted by ``x_rank``. ``below[j]`` counts the points left of the sweep line with y rank
    <= j, so the open box [0, xs[i]) x [0, ys[j]) holds ``below[j - 1]`` points and,
    once the points on the line are added, the closed box [0, xs[i]] x [0, ys[j]]
    holds ``below[j]``. One array of my + 1 counts: memory O(n), time O(n^2), each
    pass over j a branch-free max.
    """
    mx = len(xs) - 1
    my = len(ys) - 1
    below = np.zeros(my + 1)
    # loops start at index 0 of views: an index the compiler knows is non-negative
    # needs no wrap-around check, and the count update vectorises
    left, top, interior = below[:-1], ys[1:], ys[:-1]
    best = 0.0
    k = 0
    for i in range(mx + 1):
        a = n * xs[i]
        best = max(best, a * ys[0], _largest(1.0, a, top, left))
        if i == mx:
            break
        while k < len(x_rank) and x_rank[k] == i:
            tail = below[y_rank[k]:]
            for j in range(len(tail)):
                tail[j] += 1.0
            k += 1
        best = max(best, _largest(-1.0, a, interior, below))
    return best


@jit
def _fenwick_add(tree, index, value):
    index += 1
    while index < len(tree):
        tree[index] += value
        index += index & -index


@jit
def _fenwick_prefix(tree, index):
    """Sum of the first ``index`` entries."""
    total = 0.0
    while index > 0:
        total += tree[index]
        index -= index & -index
    return total


@jit
def min_product_sum_2d(u, v, v_rank):
    """sum over all ordered pairs (i, j) of min(u_i, u_j) * min(v_i, v_j).

    Points sorted by u ascending, so a pair i < j takes u_i; the inner sum over j > i
    of min(v_i, v_j) is (sum of v_j below v_i) + v_i * (count of v_j at or above v_i),
    read from two Fenwick trees over the v ranks (``v_rank[i]`` = number of v values
    strictly below v_i) filled from the end. O(n log n).
    """
    n = len(u)
    sums = np.zeros(n + 1)
    counts = np.zeros(n + 1)
    total = 0.0
    filled = 0
    for i in range(n - 1, -1, -1):
        lower_sum = _fenwick_prefix(sums, v_rank[i])
        lower_count = _fenwick_prefix(counts, v_rank[i])
        inner = lower_sum + v[i] * (filled - lower_count)
        total += u[i] * (v[i] + 2.0 * inner)
        _fenwick_add(sums, v_rank[i], v[i])
        _fenwick_add(counts, v_rank[i], 1.0)
        filled += 1
    return total
