"""Exact pixel integrals of fronto-parallel static rectangles through a round lens.

For a fixed lens point l = (lx, ly) the film points whose ray hits a fronto-parallel
rectangle form an axis-aligned rectangle, so the fraction of a pixel that sees every
member of a set of rectangles is a product o_x(lx) o_y(ly) of two 1D overlaps, each
piecewise linear in its lens coordinate (its kinks are crossings of straight lines).
Writing each as a sum of ramps, o(x) = A + B x + sum_k c_k (x - x_k)_+, the mean over
the disk |l| <= R needs only three closed forms,

    int_D 1 = pi R^2,   J(a) = int_D (x - a)_+,   I(a, b) = int_D (x - a)_+ (y - b)_+,

the odd terms vanishing by symmetry. Occlusion is inclusion-exclusion over the nearer
rectangles, as for the square lens (`_rectangles`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ._rectangles import film_axis, first_hit_terms, member_optics


def ramp_integral(a, radius):
    """J(a) = integral over the disk of radius R of (x - a)_+ (vectorised over a)."""
    a = np.asarray(a, dtype=np.float64)
    r2 = radius * radius
    inside = np.clip(a, -radius, radius)
    root = np.sqrt(np.maximum(r2 - inside * inside, 0.0))
    # int_a^R (x - a) 2 sqrt(R^2 - x^2) dx
    value = (2.0 / 3.0) * root**3 - inside * (0.5 * math.pi * r2 - inside * root
                                              - r2 * np.arcsin(inside / radius))
    return np.where(a >= radius, 0.0, np.where(a <= -radius, -a * math.pi * r2, value))


def _corner_integral_positive(a, b, radius):
    """I(a, b) for a, b >= 0: int_a^X (x - a) (sqrt(R^2 - x^2) - b)^2 / 2 dx, X^2 = R^2 - b^2."""
    r2 = radius * radius
    live = a * a + b * b < r2
    a = np.where(live, a, 0.0)
    b = np.where(live, b, 0.0)
    x_end = np.sqrt(r2 - b * b)

    def poly(x):                      # int (x - a)(R^2 + b^2 - x^2) dx
        return (r2 + b * b) * (0.5 * x * x - a * x) - (0.25 * x**4 - a * x**3 / 3.0)

    def root_part(x, root):           # int (x - a) sqrt(R^2 - x^2) dx
        return -(root**3) / 3.0 - 0.5 * a * (x * root + r2 * np.arcsin(np.clip(x / radius, -1.0, 1.0)))

    root_a = np.sqrt(np.maximum(r2 - a * a, 0.0))
    value = 0.5 * (poly(x_end) - poly(a)) - b * (root_part(x_end, b) - root_part(a, root_a))
    return np.where(live, value, 0.0)


def corner_integral(a, b, radius):
    """I(a, b) = integral over the disk of (x - a)_+ (y - b)_+, any signs (vectorised).

    (x - a)_+ = (x - a) + (a - x)_+ and the disk's symmetry reduce negative a or b:
    I(a, b) = -a J(b) + I(-a, b) for a < 0, and I(a, b) = -b J(a) + I(a, -b) for b < 0.
    """
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    total = np.zeros(a.shape)
    flip_a = a < 0
    total += np.where(flip_a, -a * ramp_integral(b, radius), 0.0)
    a = np.abs(a)
    flip_b = b < 0
    total += np.where(flip_b, -b * ramp_integral(a, radius), 0.0)
    b = np.abs(b)
    return total + _corner_integral_positive(a, b, radius)


def _overlap_ramps(lo_pixel, hi_pixel, lines_lo, lines_hi, radius):
    """o(l) = max(0, min(hi) - max(lo)) / width on [-R, R] as ramps, per pixel line.

    ``lo_pixel``, ``hi_pixel`` (count,) are the pixel's edges; ``lines_lo`` and
    ``lines_hi`` lists of (a, b) for the members' film edges a + b l. Returns A (count,),
    and knots, coefficients (count, K) with o = A + B l + sum c (l - knot)_+ (B is not
    needed: its terms integrate to 0 over the disk).
    """
    count = len(lo_pixel)
    width = hi_pixel - lo_pixel
    los = [(lo_pixel, 0.0)] + list(lines_lo)
    his = [(hi_pixel, 0.0)] + list(lines_hi)
    knots = [np.full(count, -radius), np.full(count, radius)]
    for (a1, b1), (a2, b2) in itertools.combinations(los + his, 2):
        if b1 == b2:
            continue                                  # parallel: never cross
        at = (np.asarray(a2, float) - a1) / (b1 - b2) * np.ones(count)
        knots.append(np.where((at > -radius) & (at < radius), at, -radius))
    knots = np.sort(np.stack(knots, axis=1), axis=1)    # (count, K + 2)

    def overlap(l):                                   # l: (count, knots)
        lo = np.max(np.stack([np.reshape(a, (-1, 1)) + b * l for a, b in los]), axis=0)
        hi = np.min(np.stack([np.reshape(a, (-1, 1)) + b * l for a, b in his]), axis=0)
        return np.clip(hi - lo, 0.0, None) / width[:, None]

    values = overlap(knots)
    gaps = np.diff(knots, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        slopes = np.where(gaps > 1e-15 * radius, np.diff(values, axis=1) / gaps, np.nan)
    # zero-width gaps (repeated knots) take the slope before them, leading ones the first
    slopes = _fill_nan(slopes)
    a0 = values[:, 0] + slopes[:, 0] * radius          # A = o(-R) + s0 R
    coefficients = np.diff(slopes, axis=1)              # at the interior knots
    return a0, knots[:, 1:-1], coefficients


def _fill_nan(x):
    """Forward-fill NaNs along axis 1, then back-fill the leading ones (0 if all NaN)."""
    x = x.copy()
    valid = ~np.isnan(x)
    index = np.where(valid, np.arange(x.shape[1]), 0)
    np.maximum.accumulate(index, axis=1, out=index)
    x = np.take_along_axis(x, index, axis=1)
    first = np.argmax(valid, axis=1)
    lead = np.take_along_axis(x, first[:, None], axis=1)
    x = np.where(np.isnan(x), lead, x)
    return np.nan_to_num(x)


def _axis_ramps(camera, rects, members, axis):
    """`_overlap_ramps` for every column (axis 0) or row (axis 1) of the film."""
    count, step, start, direction = film_axis(camera, axis)
    lo = start if direction > 0 else start - step              # each pixel line's low edge
    lines_lo, lines_hi = [], []
    for centre, half, alpha, beta in member_optics(camera, rects, members, axis):
        # hit = beta f + alpha l inside [centre - half, centre + half]
        lines_lo.append(((centre - half) / beta, -alpha / beta))
        lines_hi.append(((centre + half) / beta, -alpha / beta))
    return _overlap_ramps(lo, lo + step, lines_lo, lines_hi, camera.lens_radius_m)


def _disk_mean(x_ramps, y_ramps, radius):
    """(rows, columns) mean over the disk of o_x(column) o_y(row)."""
    ax, kx, cx = x_ramps
    ay, ky, cy = y_ramps
    area = math.pi * radius * radius
    jx = (cx * ramp_integral(kx, radius)).sum(axis=1)          # (columns,)
    jy = (cy * ramp_integral(ky, radius)).sum(axis=1)          # (rows,)
    total = np.outer(ay, ax) * area + np.outer(ay, jx) + np.outer(jy, ax)
    # kink x kink terms: only knots with a non-zero coefficient matter
    col_i, col_k = np.nonzero(np.abs(cx) > 1e-15)
    row_i, row_k = np.nonzero(np.abs(cy) > 1e-15)
    if len(col_i) and len(row_i):
        for start in range(0, len(row_i), 512):
            part = slice(start, start + 512)
            i = corner_integral(kx[col_i, col_k][None, :], ky[row_i[part], row_k[part]][:, None], radius)
            weighted = cy[row_i[part], row_k[part]][:, None] * i * cx[col_i, col_k][None, :]
            block = np.zeros((total.shape[0], weighted.shape[1]))
            np.add.at(block, row_i[part], weighted)
            np.add.at(total.T, col_i, block.T)
    return total / area


def rectangles_disk(camera, world, rects):
    """Exact image of static fronto-parallel rectangles through a round thin lens."""
    image = np.full((camera.rows, camera.columns), float(world.background))
    radius = camera.lens_radius_m
    for rect, members, sign in first_hit_terms(rects):
        x_ramps = _axis_ramps(camera, rects, members, 0)
        y_ramps = _axis_ramps(camera, rects, members, 1)
        image += sign * (rect["value"] - world.background) * _disk_mean(x_ramps, y_ramps, radius)
    return image
