"""The far band of a pixel that reaches the horizon: its bound, and the truncation
depth per pixel that keeps the bound small within a budget of pixel-check pairs."""

from __future__ import annotations

import math

import numpy as np

from ..geometry import clip_convex, polygon_area
from ._board import _film_to_plane
from ._checks import footprint_cells, touched_checks


def far_band_bound(camera, world, hit_poly, hit_count, film_normal, film_offset, h, k):
    """Bound on |film integral of s(alpha) s(beta)| over each pixel's far band 0 < g < h.

    On the plane (check coordinates alpha, beta) the film area element is
    w = d1^2 |k| c^2 / z^3 with z the depth, affine on the plane. On every line of
    constant beta the band's section is one interval [a, b] (the band is convex) along
    which w is monotone, so integrating by parts with the bounded antiderivative of the
    square wave gives |int_a^b s(alpha) w dalpha| <= max(w(a), w(b)) <= w(a) + w(b).
    Integrated over beta, the bound is the line integral of w |dbeta| along the band's
    boundary, in closed form per edge: |dbeta| (z0 + z1) / (2 z0^2 z1^2) times the
    constant; alpha and beta exchanged gives a second bound, and the smaller holds. The
    sliver 0 < g < eps next to the horizon (where the plane coordinates would be
    infinite) is bounded by its film area. Unlike |v0 - v1| / 2 times the band's area,
    this falls like 1 / D^2 with the truncation depth D: the many checks of the far
    band average out.
    """
    d1, c = camera.film_distance_m, world.check_size_m
    h = np.broadcast_to(h, (len(hit_poly),))
    band, band_count = clip_convex(hit_poly, hit_count, -film_normal, -(film_offset - h))
    eps = h * 1e-9
    inner, inner_count = clip_convex(band, band_count, film_normal, film_offset - eps)
    sliver = np.maximum(polygon_area(band, band_count) - polygon_area(inner, inner_count), 0.0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ab = _film_to_plane(camera, world, inner)
    g = -(inner @ film_normal - film_offset)                   # (P, V): g >= eps inside
    V = inner.shape[1]
    used = np.arange(V)[None, :] < inner_count[:, None]
    nxt = np.where(np.arange(V)[None, :] + 1 < inner_count[:, None], np.arange(V)[None, :] + 1, 0)
    # reciprocal depths r = 1 / z = g / (|k| d1): (z0 + z1) / (2 z0^2 z1^2) is
    # (r0 + r1) r0 r1 / 2, which cannot overflow
    r0 = np.where(used, np.maximum(g, eps[:, None]), 0.0) / (abs(k) * d1)
    r1 = np.take_along_axis(r0, nxt, axis=1)
    with np.errstate(invalid="ignore", over="ignore"):
        step = np.abs(np.take_along_axis(ab, nxt[..., None], axis=1) - ab)     # (P, V, 2)
    weight = 0.5 * (r0 + r1) * r0 * r1
    weight = np.where(used & (inner_count[:, None] >= 3), weight, 0.0)
    with np.errstate(invalid="ignore", over="ignore"):
        along = np.nan_to_num((weight[..., None] * step).sum(axis=1), nan=np.inf)  # (P, 2)
    line = d1 * d1 * abs(k) * c * c * along.min(axis=1)
    return line * (1.0 + 1e-9) + sliver


def spread_target(world, target):
    """The far band's bound (film area of |s s|) that gives a pixel error of ``target``."""
    spread = 0.5 * abs(world.values[0] - world.values[1])
    return math.inf if spread == 0 else target / spread


def horizon_depths(camera, world, hit_poly, hit_count, film_normal, film_offset, k, wanted,
                    pair_budget, deepest, compiled):
    """Per deep pixel, the band offset h = |k| d1 / D of its truncation depth D: the
    largest h (shallowest D) on a ladder of depths whose far-band bound is below
    ``wanted``, or ``deepest`` (no truncation) where that is larger; then, while the
    pixel-check pairs exceed ``pair_budget``, no deeper than a common cap that rises
    step by step (the deepest truncations give way first)."""
    d1, c = camera.film_distance_m, world.check_size_m
    scale = abs(k) * d1 / c                         # h of the depth of one check size
    ladder = scale / 2.0 ** np.arange(2, 48, 0.5)   # D from 4 checks to 2**47 checks
    # binary search per pixel for the first rung that meets ``wanted`` (the bound falls
    # with depth); a pixel no rung satisfies takes the deepest
    low, high = np.zeros(len(hit_poly), dtype=np.int64), np.full(len(hit_poly), len(ladder) - 1)
    while np.any(low < high):
        middle = (low + high) // 2
        meets = far_band_bound(camera, world, hit_poly, hit_count, film_normal, film_offset,
                                np.maximum(ladder[middle], deepest), k) <= wanted
        high = np.where(meets, middle, high)
        low = np.where(meets, low, np.minimum(middle + 1, high))
    first = high
    for cap in range(int(first.max()), -1, -1):
        h = np.maximum(ladder[np.minimum(first, cap)], deepest)
        poly, count = clip_convex(hit_poly, hit_count, film_normal, film_offset - h)
        pairs = (touched_checks(camera, world, poly, count) if compiled
                 else footprint_cells(camera, world, poly, count)[2].sum())
        if pairs <= pair_budget:
            break
    return h
