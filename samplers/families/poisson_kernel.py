"""The compiled Bridson sampler behind `samplers.poisson` (numba, loaded on first use).

Every random number comes from SplitMix64 (Steele, Lea, Flood 2014: a Weyl counter
advanced by 0x9E3779B97F4A7C15, then the `_mix` finaliser), one stream per pattern
started at a 64-bit seed that `samplers.poisson` draws from its numpy Generator. Its
uniforms are the top 53 bits times 2**-53 and its bounded integers Lemire's
multiply-shift of the top 32 bits (bias below m / 2**32). The stream is integer
arithmetic, and in up to four dimensions the kernel's floating point is IEEE sums,
products, quotients, square roots and comparisons only (no fast-math), so it calls no
libm function; from five dimensions on the candidate directions take log, cos and sin
(Box-Muller). Either way a seed gives the same bytes in every process.

A saturated set lives in a background grid of cells of side ``r (1 - 2**-20) /
sqrt(d)`` (Bridson 2007), holding the index of its one point or -1: two points of one
cell are less than r apart, whatever the rounding, so the grid rejects exactly what a
comparison with every point (``mode`` 0) rejects, and both give the same bytes
(tested). ``mode`` -1 takes the grid where the (2 reach + 1)**d cells around a point
are at most max(64, n), so in 1D and 2D always.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import ONE_MINUS
from ..kernels import jit

_U = np.uint64
_GOLDEN, _MIX1, _MIX2 = _U(0x9E3779B97F4A7C15), _U(0xBF58476D1CE4E5B9), _U(0x94D049BB133111EB)
_S11, _S27, _S30, _S31, _S32 = _U(11), _U(27), _U(30), _U(31), _U(32)
_UNIT = 2.0**-53
SAFE = 1.0 - 2.0**-20          # cells a little smaller than r / sqrt(d): one point each
GRID_CELLS = 2**22             # a background grid may always take this many cells, or 64 n


@jit
def _mix(z):
    z = (z ^ (z >> _S30)) * _MIX1
    z = (z ^ (z >> _S27)) * _MIX2
    return z ^ (z >> _S31)


@jit
def _next(state):
    """The next 64 bits of the stream held in ``state[0]``."""
    state[0] += _GOLDEN
    return _mix(state[0])


@jit
def _uniform(state):
    """A uniform in [0, 1): 53 bits of the stream."""
    return float(_next(state) >> _S11) * _UNIT


@jit
def _below(state, m):
    """An integer in [0, m), m < 2**32, by multiply-shift of 32 bits of the stream."""
    return int(((_next(state) >> _S32) * _U(m)) >> _S32)


@jit
def reaches(dim, radius):
    """(cell side, cells per axis, reach for r, reach for 2r): every point closer than
    r (2r) to a point lies within `reach` cells of it along each axis."""
    root = math.sqrt(dim)
    cell = radius * SAFE / root
    side = max(1, int(math.ceil(1.0 / cell)))
    return cell, side, int(math.floor(root / SAFE)) + 1, int(math.floor(2.0 * root / SAFE)) + 1


@jit
def use_grid(mode, dim, side, reach, n):
    """Whether a saturation at this size takes the grid (``mode`` 1), compares with every
    point (0), or picks (-1): the grid when it has at most max(2**22, 64 n) cells and
    its neighbourhood of (2 reach + 1) ** dim cells is smaller than max(64, n)."""
    fits = float(side) ** dim <= max(float(GRID_CELLS), 64.0 * n)
    if mode >= 0 or not fits:
        return mode == 1 and fits
    return float(2 * reach + 1) ** dim <= max(64.0, float(n))


@jit
def _cell(x, dim, cell, side, strides):
    index = 0
    for j in range(dim):
        index += min(int(x[j] / cell), side - 1) * strides[j]
    return index


@jit
def _layout(dim, side, gridded):
    """The empty grid (side**dim cells of -1, or one unused cell) and its strides (the
    first axis fastest)."""
    grid = np.empty(side**dim if gridded else 1, dtype=np.int32)
    for i in range(grid.shape[0]):
        grid[i] = -1
    strides = np.empty(dim, dtype=np.int64)
    strides[0] = 1
    for j in range(1, dim):
        strides[j] = strides[j - 1] * side
    return grid, strides


@jit
def _scan(x, points, count, skip, limit2):
    """(squared distance, index) of the point of ``points[:count]`` but ``skip`` nearest
    ``x``, the lowest index of equals; (inf, -1) when there is none. It stops at the
    first point closer than ``sqrt(limit2)`` (a conflict)."""
    best, found = np.inf, -1
    for q in range(count):
        if q == skip:
            continue
        d2 = 0.0
        for j in range(x.shape[0]):
            t = x[j] - points[q, j]
            d2 += t * t
        if d2 < best:
            best, found = d2, q
            if d2 < limit2:
                break
    return best, found


@jit
def _nearest(x, points, count, skip, limit2, grid, gridded, cell, side, strides, reach, scratch):
    """`_scan`, looking only at the cells within ``reach`` of x's when ``gridded``: the
    same answer whenever the nearest point lies in them."""
    if not gridded:
        return _scan(x, points, count, skip, limit2)
    dim = x.shape[0]
    best, found = np.inf, -1
    lo, hi, at = scratch[0], scratch[1], scratch[2]
    own = 0
    for j in range(dim):
        k = min(int(x[j] / cell), side - 1)
        lo[j], hi[j] = max(k - reach, 0), min(k + reach, side - 1)
        at[j] = lo[j]
        own += k * strides[j]
    q = grid[own]
    if limit2 > 0.0 and q >= 0 and q != skip:      # a point in x's own cell: a conflict
        d2 = 0.0
        for j in range(dim):
            t = x[j] - points[q, j]
            d2 += t * t
        if d2 < limit2:
            return d2, q
    if dim == 2:                    # the same walk as below, unrolled for the plane
        for b in range(lo[1], hi[1] + 1):
            for a in range(lo[0], hi[0] + 1):
                q = grid[a + b * side]
                if q >= 0 and q != skip:
                    t0, t1 = x[0] - points[q, 0], x[1] - points[q, 1]
                    d2 = t0 * t0 + t1 * t1
                    if d2 < best or (d2 == best and q < found):
                        best, found = d2, q
                        if d2 < limit2:
                            return best, found
        return best, found
    while True:
        index = 0
        for j in range(dim):
            index += at[j] * strides[j]
        q = grid[index]
        if q >= 0 and q != skip:
            d2 = 0.0
            for j in range(dim):
                t = x[j] - points[q, j]
                d2 += t * t
            if d2 < best or (d2 == best and q < found):
                best, found = d2, q
                if d2 < limit2:
                    return best, found
        j = 0
        while j < dim:              # the next cell, first axis fastest
            at[j] += 1
            if at[j] <= hi[j]:
                break
            at[j] = lo[j]
            j += 1
        if j == dim:
            return best, found


@jit
def _offset(state, radius, out):
    """A uniform point of the annulus r <= |y| < 2r (by volume) into ``out``: rejection
    from the cube [-2r, 2r)^d up to four dimensions, else a Box-Muller direction and the
    radius ``2r (2**-d + u (1 - 2**-d))**(1/d)``."""
    dim = out.shape[0]
    r2, big2 = radius * radius, 4.0 * radius * radius
    if dim <= 4:
        while True:
            s = 0.0
            for j in range(dim):
                out[j] = (4.0 * _uniform(state) - 2.0) * radius
                s += out[j] * out[j]
            if r2 <= s < big2:
                return
    s = 0.0
    for j in range(0, dim, 2):
        rho = math.sqrt(-2.0 * math.log(1.0 - _uniform(state)))
        angle = 2.0 * math.pi * _uniform(state)
        out[j] = rho * math.cos(angle)
        if j + 1 < dim:
            out[j + 1] = rho * math.sin(angle)
    for j in range(dim):
        s += out[j] * out[j]
    tail = 2.0 ** -dim
    length = 2.0 * radius * (tail + _uniform(state) * (1.0 - tail)) ** (1.0 / dim)
    if s == 0.0:
        out[0], s = 1.0, 1.0
    scale = length / math.sqrt(s)
    for j in range(dim):
        out[j] *= scale


@jit
def saturate(state, radius, dim, candidates, mode, n):
    """Bridson's dart throwing at ``radius``: (points (count, dim), gridded).

    The first point is uniform; then, while the active list is not empty, a random
    active point proposes up to ``candidates`` points of its annulus [r, 2r); the first
    inside [0, 1)^d and at least r from every point is kept and made active, and when
    all fail the active point is retired (Bridson 2007)."""
    cell, side, reach, _ = reaches(dim, radius)
    gridded = use_grid(mode, dim, side, reach, n)
    grid, strides = _layout(dim, side, gridded)
    scratch = np.empty((3, dim), dtype=np.int64)
    points = np.empty((max(16, 2 * n), dim))
    active = np.empty(points.shape[0], dtype=np.int64)
    x, y = np.empty(dim), np.empty(dim)
    r2, none = radius * radius, np.int64(-1)
    for j in range(dim):
        points[0, j] = _uniform(state)
    if gridded:
        grid[_cell(points[0], dim, cell, side, strides)] = 0
    active[0] = 0
    count, live = np.int64(1), np.int64(1)
    while live > 0:
        slot = _below(state, live)
        centre = active[slot]
        found = False
        for _ in range(candidates):
            _offset(state, radius, y)
            inside = True
            for j in range(dim):
                x[j] = points[centre, j] + y[j]
                inside = inside and 0.0 <= x[j] < 1.0
            if not inside:
                continue
            d2, _q = _nearest(x, points, count, none, r2, grid, gridded, cell, side, strides,
                              reach, scratch)
            if d2 >= r2:
                found = True
                break
        if not found:
            live -= 1
            active[slot] = active[live]
            continue
        if count == points.shape[0]:
            grown, more = np.empty((2 * count, dim)), np.empty(2 * count, dtype=np.int64)
            for i in range(count):
                more[i] = active[i]
                for j in range(dim):
                    grown[i, j] = points[i, j]
            points, active = grown, more
        for j in range(dim):
            points[count, j] = x[j]
        if gridded:
            grid[_cell(x, dim, cell, side, strides)] = count
        active[live] = count
        count, live = count + 1, live + 1
    return _rows(points, np.arange(count)), gridded


@jit
def _rows(points, rows):
    """``points[rows]``, by loops (numba compiles fancy indexing slowly)."""
    out = np.empty((rows.shape[0], points.shape[1]))
    for i in range(rows.shape[0]):
        for j in range(points.shape[1]):
            out[i, j] = points[rows[i], j]
    return out


@jit
def _stable_order(keys, items):
    """``items`` sorted by ``keys[items]``, equal keys in their order (a bottom-up merge
    sort: numpy's ``argsort(kind="stable")`` of ``keys[items]``, mapped to items)."""
    size = items.shape[0]
    a, b = items.copy(), np.empty_like(items)
    width = 1
    while width < size:
        for lo in range(0, size, 2 * width):
            mid, hi = min(lo + width, size), min(lo + 2 * width, size)
            i, j = lo, mid
            for k in range(lo, hi):
                if j < hi and (i >= mid or keys[a[j]] < keys[a[i]]):
                    b[k] = a[j]
                    j += 1
                else:
                    b[k] = a[i]
                    i += 1
        a, b = b, a
        width *= 2
    return a


@jit
def thin(points, n, radius, gridded):
    """The n points `samplers.families.poisson.thin_reference` keeps of ``points``: in rounds,
    the closest pairs first, one point of two mutual nearest neighbours per round. The
    nearest neighbour is looked for within 2r in the grid, then among all points."""
    dim = points.shape[1]
    cell, side, _, reach = reaches(dim, radius)
    grid, strides = _layout(dim, side, gridded)
    scratch = np.empty((3, dim), dtype=np.int64)
    far2 = 4.0 * radius * radius
    while points.shape[0] > n:
        count = points.shape[0]
        if gridded:
            for i in range(grid.shape[0]):
                grid[i] = -1
            for i in range(count):
                grid[_cell(points[i], dim, cell, side, strides)] = i
        nearest, dist = np.empty(count, dtype=np.int64), np.empty(count)
        for i in range(count):
            d2, q = _nearest(points[i], points, count, i, 0.0, grid, gridded, cell, side,
                             strides, reach, scratch)
            if gridded and not d2 < far2:
                d2, q = _scan(points[i], points, count, i, 0.0)
            nearest[i], dist[i] = q, math.sqrt(d2)
        chosen = np.empty(count, dtype=np.int64)
        m = 0
        for i in range(count):
            # of two mutual nearest neighbours only the lower index may go this round
            if nearest[nearest[i]] != i or i < nearest[i]:
                chosen[m] = i
                m += 1
        order = _stable_order(dist, chosen[:m])
        keep = np.ones(count, dtype=np.bool_)
        for i in range(max(1, min(count - n, m // 4))):
            keep[order[i]] = False
        rows = np.empty(count, dtype=np.int64)
        m = 0
        for i in range(count):
            if keep[i]:
                rows[m] = i
                m += 1
        points = _rows(points, rows[:m])
    return points


@jit
def poisson_patterns(seeds, n, dim, radius, candidates, mode):
    """`samplers.poisson`'s patterns (count, n, dim), one per seed: saturate (from
    ``radius`` down), thin to n, then a Fisher-Yates shuffle from the pattern's stream."""
    count = seeds.shape[0]
    out = np.empty((count, n, dim))
    state = np.empty(1, dtype=np.uint64)
    order = np.empty(n, dtype=np.int64)
    for p in range(count):
        state[0], used = seeds[p], radius
        while True:                 # shrink by 10 % until n points fit
            points, gridded = saturate(state, used, dim, candidates, mode, n)
            if points.shape[0] >= n:
                break
            used *= 0.9
        points = thin(points, n, used, gridded)
        for i in range(n):
            order[i] = i
        for i in range(n - 1, 0, -1):
            j = _below(state, i + 1)
            order[i], order[j] = order[j], order[i]
        for i in range(n):
            for j in range(dim):
                out[p, i, j] = min(points[order[i], j], ONE_MINUS)
    return out


@jit
def saturated_set(seed, n, dim, radius, candidates, mode):
    """The saturated set (points, radius) `poisson_patterns` thins for ``seed``, the
    radius shrunk as there; with n = 0, one saturation at ``radius``."""
    state = np.empty(1, dtype=np.uint64)
    state[0], used = seed, radius
    while True:
        points, _ = saturate(state, used, dim, candidates, mode, n)
        if points.shape[0] >= n:
            return points, used
        used *= 0.9
