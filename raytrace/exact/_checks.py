"""Sums over the checks of pixel footprints: value x film area and film area.

`sum_checks` is the numpy reference (every check of the footprint's bounding box,
clipped where the footprint cuts it); `sum_checks_compiled` the same through the
row-by-row kernel of `_checks_kernel` (tested equal).
"""

from __future__ import annotations

import numpy as np

from ..geometry import clip_convex, polygon_area
from ._board import _eye_frame, _film_to_plane, _plane_to_film


def footprint_cells(camera, world, poly, count):
    """Each footprint's bounding box in checks: (lo (P, 2), cells (P, 2), pairs (P,))."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ab = _film_to_plane(camera, world, poly)
    used = (np.arange(poly.shape[1]) < count[:, None])[..., None]
    lattice = np.array(world.lattice)
    lo = np.floor(np.where(used, ab, np.inf).min(axis=1) + lattice)
    hi = np.floor(np.where(used, ab, -np.inf).max(axis=1) + lattice)
    empty = count < 3
    lo[empty], hi[empty] = 0, -1
    if world.finite:
        amin, amax, bmin, bmax = world.limits
        lo = np.maximum(lo, np.floor(np.array([amin, bmin]) + lattice))
        hi = np.minimum(hi, np.ceil(np.array([amax, bmax]) + lattice) - 1)
    cells = np.maximum(hi - lo + 1, 0).astype(np.int64)
    return lo, cells, cells[:, 0] * cells[:, 1]


def touched_checks(camera, world, poly, count):
    """About how many checks the footprints touch: area plus perimeter, in checks."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ab = np.nan_to_num(_film_to_plane(camera, world, poly), nan=0.0, posinf=0.0, neginf=0.0)
    V = poly.shape[1]
    nxt = np.where(np.arange(V)[None, :] + 1 < count[:, None], np.arange(V)[None, :] + 1, 0)
    used = (np.arange(V)[None, :] < count[:, None]) & (count[:, None] >= 3)
    step = np.abs(np.take_along_axis(ab, nxt[..., None], axis=1) - ab).sum(-1)
    return float(polygon_area(ab, count).sum() + np.where(used, step, 0.0).sum() + len(poly))


def sum_checks_compiled(camera, world, near_poly, near_count):
    """`sum_checks` by the compiled row-by-row kernel (`_checks_kernel`)."""
    from ._checks_kernel import sum_checks_rows

    c = world.check_size_m
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        footprint = _film_to_plane(camera, world, near_poly)
    frame = _eye_frame(camera, world)
    jacobian = camera.film_distance_m**2 * abs(world.k) * c * c
    value_sum, area_sum = np.zeros(len(near_poly)), np.zeros(len(near_poly))
    used = (np.arange(footprint.shape[1])[None, :] < near_count[:, None])[..., None]
    footprint = np.where(used, footprint, 0.0)          # unused slots may map to infinity
    count = np.where(np.isfinite(footprint).all(axis=(1, 2)), near_count, 0)
    sum_checks_rows(np.ascontiguousarray(np.nan_to_num(footprint)), count.astype(np.int64), frame,
                    camera.film_distance_m, jacobian, float(world.values[0]), float(world.values[1]),
                    np.array(world.limits, dtype=np.float64), np.array(world.lattice, dtype=np.float64),
                    value_sum, area_sum)
    return value_sum, area_sum


def sum_checks(camera, world, near_poly, near_count, lo, cells, pairs, chunk=1 << 19):
    """Per pixel: sum of value x film area of every check piece, and their total area.

    Checks wholly inside a pixel's footprint are measured directly (their four
    corners mapped to the film, one shoelace); checks wholly outside are skipped;
    only checks cut by the footprint's boundary are clipped.
    """
    P, V = near_poly.shape[:2]
    value_sum, area_sum = np.zeros(P), np.zeros(P)
    owner_all = np.repeat(np.arange(P), pairs)
    local_all = np.arange(len(owner_all)) - np.repeat(np.cumsum(pairs) - pairs, pairs)
    amin, amax, bmin, bmax = world.limits
    with np.errstate(divide="ignore", invalid="ignore"):
        footprint = _film_to_plane(camera, world, near_poly)                # (P, V, 2)
    # Edge k runs from vertex k to the next; a point z is inside when
    # e_x z_y - e_y z_x - k_e >= 0 for every edge (orientation folded into e and k).
    used = np.arange(V)[None, :] < near_count[:, None]
    nxt = np.where(np.arange(V)[None, :] + 1 < near_count[:, None], np.arange(V)[None, :] + 1, 0)
    ends = np.take_along_axis(footprint, nxt[..., None], axis=1)
    orientation = np.sign(((footprint[..., 0] * ends[..., 1] - ends[..., 0] * footprint[..., 1])
                           * used).sum(1))[:, None]
    edge_x = np.where(used, orientation * (ends[..., 0] - footprint[..., 0]), 0.0)
    edge_y = np.where(used, orientation * (ends[..., 1] - footprint[..., 1]), 0.0)
    edge_k = np.where(used, edge_x * footprint[..., 1] - edge_y * footprint[..., 0], -1.0)
    for start in range(0, len(owner_all), chunk):
        owner = owner_all[start:start + chunk]
        local = local_all[start:start + chunk]
        i = lo[owner, 0] + local // cells[owner, 1]
        j = lo[owner, 1] + local % cells[owner, 1]
        a0 = np.maximum(i - world.lattice[0], amin)
        a1 = np.minimum(i + 1 - world.lattice[0], amax)
        b0 = np.maximum(j - world.lattice[1], bmin)
        b1 = np.minimum(j + 1 - world.lattice[1], bmax)
        corners = np.stack([np.stack([a0, b0], -1), np.stack([a1, b0], -1),
                            np.stack([a1, b1], -1), np.stack([a0, b1], -1)], axis=1)   # (C, 4, 2)
        # The side function is affine in alpha and in beta, so its extremes over the
        # cell's corners come from the extremes of each term: (C, V), not (C, V, 4).
        ex, ey, k = edge_x[owner], edge_y[owner], edge_k[owner]
        by0, by1 = ex * b0[:, None], ex * b1[:, None]
        ax0, ax1 = ey * a0[:, None], ey * a1[:, None]
        low = np.minimum(by0, by1) - np.maximum(ax0, ax1) - k
        high = np.maximum(by0, by1) - np.minimum(ax0, ax1) - k
        inside = np.all(low >= 0, axis=1)
        outside = np.any(high <= 0, axis=1) & ~inside
        area = np.zeros(len(owner))
        film = _plane_to_film(camera, world, corners[inside])
        area[inside] = polygon_area(film, np.full(len(film), 4))
        cut = np.flatnonzero(~inside & ~outside)
        ab, count = footprint[owner[cut]], near_count[owner[cut]]
        for normal, offset in (((-1.0, 0.0), -a0[cut]), ((1.0, 0.0), a1[cut]),
                               ((0.0, -1.0), -b0[cut]), ((0.0, 1.0), b1[cut])):
            ab, count = clip_convex(ab, count, np.array(normal), offset)
        with np.errstate(divide="ignore", invalid="ignore"):
            film = _plane_to_film(camera, world, ab)
        area[cut] = polygon_area(np.nan_to_num(film), count)
        value = np.where((i + j) % 2 == 0, world.values[0], world.values[1])
        value_sum += np.bincount(owner, weights=area * value, minlength=P)
        area_sum += np.bincount(owner, weights=area, minlength=P)
    return value_sum, area_sum
