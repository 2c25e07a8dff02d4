"""Pinhole, fronto-parallel rectangles sliding parallel to the film during the shutter.

The covered fraction of a pixel is a product of two piecewise linear functions of
time; between their breakpoints it is quadratic and Simpson's rule is exact.
"""

from __future__ import annotations

import itertools

import numpy as np

from ._rectangles import first_hit_terms
from ._result import Reference


def _interval_ends(camera, rects, members, axis, tau):
    """Film interval [lo, hi] of the intersection of members' images at times tau."""
    d1 = camera.film_distance_m
    lo, hi = -np.inf, np.inf
    for j in members:
        r = rects[j]
        centre, half, speed = (r["x"], r["ex"], r["vx"]) if axis == 0 else (r["y"], r["ey"], r["vy"])
        scale = d1 / r["z"]
        lo = np.maximum(lo, (centre - half + speed * tau) * scale)
        hi = np.minimum(hi, (centre + half + speed * tau) * scale)
    return lo, hi


def rectangles_moving(camera, world, rects, shutter):
    """Pinhole, rectangles sliding parallel to the film during the shutter."""
    d1 = camera.film_distance_m
    cols, rows = camera.columns, camera.rows
    dx, dy = camera.pixel_m
    xmin, _, _, ymax = camera.window_m
    col_lo = xmin + dx * np.arange(cols)
    row_lo = ymax - dy * (np.arange(rows) + 1)
    edges_x = [((r["x"] + sgn * r["ex"]) * d1 / r["z"], r["vx"] * d1 / r["z"])
               for r in rects for sgn in (-1, 1)]
    edges_y = [((r["y"] + sgn * r["ey"]) * d1 / r["z"], r["vy"] * d1 / r["z"])
               for r in rects for sgn in (-1, 1)]
    # Every kink of a clipped overlap is a crossing of two of these lines (in time).
    tx = _line_crossings(edges_x + [(col_lo, 0.0), (col_lo + dx, 0.0)], cols)
    ty = _line_crossings(edges_y + [(row_lo, 0.0), (row_lo + dy, 0.0)], rows)
    c = np.tile(np.arange(cols), rows)
    r = np.repeat(np.arange(rows), cols)
    breaks = np.concatenate([np.zeros((len(c), 1)), np.ones((len(c), 1)), tx[c], ty[r]], axis=1)
    breaks.sort(axis=1)
    a, b = breaks[:, :-1], breaks[:, 1:]
    nodes = (a, 0.5 * (a + b), b)
    weights = (b - a) / 6.0 * np.array([1.0, 4.0, 1.0])[:, None, None]
    fa_x, fa_y = col_lo[c][:, None], row_lo[r][:, None]

    def covered(members, tau):
        lo, hi = _interval_ends(camera, rects, members, 0, tau)
        fx = np.clip(np.minimum(hi, fa_x + dx) - np.maximum(lo, fa_x), 0.0, None) / dx
        lo, hi = _interval_ends(camera, rects, members, 1, tau)
        fy = np.clip(np.minimum(hi, fa_y + dy) - np.maximum(lo, fa_y), 0.0, None) / dy
        return fx * fy

    image = np.full(len(c), float(world.background))
    for rect, members, sign in first_hit_terms(rects):
        mean = sum((w * covered(members, t)).sum(axis=1) for w, t in zip(weights, nodes))
        image += sign * (rect["value"] - world.background) * mean
    shape = (rows, cols)
    return Reference(image.reshape(shape), np.zeros(shape), True, "exact-moving-rectangles")


def _line_crossings(functions, count):
    """Times in (0, 1) where two linear functions f(t) = a + b t cross, per pixel line.

    ``functions`` is a list of (a, b) with a of shape (count,) or scalar.
    """
    times = []
    for (a1, b1), (a2, b2) in itertools.combinations(functions, 2):
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (np.asarray(a2, float) - a1) / (b1 - b2)
        t = np.broadcast_to(t, (count,))
        times.append(np.where(np.isfinite(t) & (t > 0) & (t < 1), t, 0.0))
    return np.stack(times, axis=1) if times else np.zeros((count, 0))
