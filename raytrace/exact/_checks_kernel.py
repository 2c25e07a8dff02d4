"""The pinhole checkerboard's check sums compiled (numba), row of checks by row.

Same result as `_checkerboard._sum_checks` (the numpy reference, tested equal to
1e-12), at a cost proportional to the checks a footprint touches instead of its
bounding box: each footprint (a convex polygon in check coordinates) is cut into rows
of checks; in a row, the checks wholly inside are measured by the closed form of the
film area of a projected square, and only the few at the row's two ends are clipped.
"""

from __future__ import annotations

import math

import numpy as np

from samplers.kernels import jit

_SLOTS = 32          # vertices a clipped footprint may reach (4 + 2 + 4 + 2 + 2 clips)


@jit(inline=True)
def _clip(xs, ys, count, nx, ny, offset, out_x, out_y):
    """Keep nx x + ny y <= offset (Sutherland-Hodgman as geometry.clip_convex)."""
    m = 0
    for v in range(count):
        w = v + 1 if v + 1 < count else 0
        side = nx * xs[v] + ny * ys[v] - offset
        side_next = nx * xs[w] + ny * ys[w] - offset
        if side <= 0.0:
            out_x[m], out_y[m] = xs[v], ys[v]
            m += 1
        if (side <= 0.0) != (side_next <= 0.0):
            frac = side / (side - side_next)
            out_x[m] = xs[v] + frac * (xs[w] - xs[v])
            out_y[m] = ys[v] + frac * (ys[w] - ys[v])
            m += 1
    return m


@jit(inline=True)
def _section(xs, ys, count, y):
    """(min, max) alpha where the line beta = y meets the polygon."""
    lo, hi = math.inf, -math.inf
    for v in range(count):
        w = v + 1 if v + 1 < count else 0
        if ys[v] == y:
            lo, hi = min(lo, xs[v]), max(hi, xs[v])
        if (ys[v] - y) * (ys[w] - y) < 0.0:
            x = xs[v] + (y - ys[v]) / (ys[w] - ys[v]) * (xs[w] - xs[v])
            lo, hi = min(lo, x), max(hi, x)
    return lo, hi


@jit(inline=True)
def _film_area(xs, ys, count, frame, d1):
    """Film area of a polygon in check coordinates, through the pinhole (shoelace)."""
    total = 0.0
    x0 = y0 = xp = yp = 0.0
    for v in range(count):
        a, b = xs[v], ys[v]
        depth = frame[6] + frame[7] * a + frame[8] * b
        fx = d1 * (frame[0] + frame[1] * a + frame[2] * b) / depth
        fy = d1 * (frame[3] + frame[4] * a + frame[5] * b) / depth
        if v == 0:
            x0, y0 = fx, fy
        else:
            total += xp * fy - fx * yp
        xp, yp = fx, fy
    total += xp * y0 - x0 * yp
    return 0.5 * abs(total)


@jit(inline=True)
def _row_sums(xs, ys, n, j, rows, frame, d1, jacobian, values01, lattice, tx, ty, work):
    """(value x film area, film area) summed over the checks of row j that the clipped
    footprint (xs, ys, n vertices, spanning ``rows`` = (bmin, bmax)) covers; ``tx``,
    ``ty`` and ``work``'s rows are work space."""
    bmin, bmax = rows
    v0, v1 = values01
    xo, yo = lattice[0], lattice[1]
    sx, sy, cx, cy = work[0], work[1], work[2], work[3]
    z0, za, zb = frame[6], frame[7], frame[8]
    y0, y1 = j - yo, j + 1.0 - yo
    m = _clip(xs, ys, n, 0.0, 1.0, y1, tx, ty)
    m = _clip(tx, ty, m, 0.0, -1.0, -y0, sx, sy)
    if m < 3:
        return 0.0, 0.0
    amin, amax = math.inf, -math.inf
    for v in range(m):
        amin, amax = min(amin, sx[v]), max(amax, sx[v])
    left, right = math.inf, -math.inf            # checks [i, i+1] wholly inside
    if bmin <= y0 and y1 <= bmax:
        l0, r0 = _section(xs, ys, n, y0)
        l1, r1 = _section(xs, ys, n, y1)
        left, right = max(l0, l1), min(r0, r1)
    values, areas = 0.0, 0.0
    for i in range(int(math.floor(amin + xo)), int(math.ceil(amax + xo))):
        value = v0 if (i + j) % 2 == 0 else v1
        x0, x1 = i - xo, i + 1.0 - xo
        if left <= x0 and x1 <= right:
            # film area of the projected square: jacobian * int int depth^-3
            z_ac = z0 + za * x0 + zb * y0
            z_ad = z_ac + zb
            z_bc = z_ac + za
            z_bd = z_bc + zb
            area = jacobian * (z_ad + z_bc) / (2.0 * z_ac * z_ad * z_bc * z_bd)
        else:
            k = _clip(sx, sy, m, 1.0, 0.0, x1, cx, cy)
            k = _clip(cx, cy, k, -1.0, 0.0, -x0, tx, ty)
            area = _film_area(tx, ty, k, frame, d1) if k >= 3 else 0.0
        values += value * area
        areas += area
    return values, areas


@jit
def sum_checks_rows(polys, counts, frame, d1, jacobian, v0, v1, limits, lattice, value_sum,
                    area_sum):
    """Per footprint p: value x film area summed over its checks, and the film area.

    ``polys`` (P, V, 2) are the footprints in check coordinates, ``frame`` the affine
    maps of (alpha, beta) to the camera-space point's u, v and depth components (three
    coefficients each), ``jacobian`` = d1^2 |k| c^2, so that a check's film area is
    jacobian times the integral of depth^-3 over it; ``limits`` the board's edges in
    checks (alpha min, alpha max, beta min, beta max; infinite for an infinite board);
    check (i, j) covers [i - lattice[0], i + 1 - lattice[0]] x [j - lattice[1], ...].
    """
    xs, ys = np.empty(_SLOTS), np.empty(_SLOTS)
    tx, ty = np.empty(_SLOTS), np.empty(_SLOTS)
    work = np.empty((4, _SLOTS))                      # the row's and a check's clipped polygons
    xo, yo = lattice[0], lattice[1]
    for p in range(polys.shape[0]):
        n = counts[p]
        if n < 3:
            continue
        for v in range(n):
            xs[v], ys[v] = polys[p, v, 0], polys[p, v, 1]
        if limits[1] < math.inf:                              # the board's edges
            n = _clip(xs, ys, n, 1.0, 0.0, limits[1], tx, ty)
            n = _clip(tx, ty, n, -1.0, 0.0, -limits[0], xs, ys)
            n = _clip(xs, ys, n, 0.0, 1.0, limits[3], tx, ty)
            n = _clip(tx, ty, n, 0.0, -1.0, -limits[2], xs, ys)
            if n < 3:
                continue
        bmin, bmax = math.inf, -math.inf
        for v in range(n):
            bmin, bmax = min(bmin, ys[v]), max(bmax, ys[v])
        values, areas = 0.0, 0.0
        for j in range(int(math.floor(bmin + yo)), int(math.floor(bmax + yo)) + 1):
            row_values, row_areas = _row_sums(xs, ys, n, j, (bmin, bmax), frame, d1, jacobian,
                                              (v0, v1), lattice, tx, ty, work)
            values += row_values
            areas += row_areas
        value_sum[p] = values
        area_sum[p] = areas
