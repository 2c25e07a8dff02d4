"""Pinhole checkerboard of any orientation: checks clipped against pixel footprints.

Every pixel's footprint on the plane is a convex polygon (the film pixel first clipped
to the half-plane of rays that hit the plane within a depth D); each check inside its
bounding box is clipped against it, mapped back to the film (a homography keeps
polygons polygons) and measured by the shoelace formula. The band between depth D and
the horizon is given the mean check value, with a bound; above the horizon is
background, exactly.
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import clip_convex, polygon_area
from ._result import Reference


def _film_to_plane(camera, world, film):
    """Film points (..., 2) in metres -> plane coordinates in check units (..., 2)."""
    d = film[..., :1] * camera.u + film[..., 1:2] * camera.v - camera.film_distance_m * camera.w
    t = ((world.origin - camera.eye) @ world.normal) / (d @ world.normal)
    rel = camera.eye + t[..., None] * d - world.origin
    return np.stack([rel @ world.axis, rel @ world.second], axis=-1) / world.check_size_m


def _plane_to_film(camera, world, ab):
    """Plane coordinates (check units) -> film points in metres."""
    p = world.origin + world.check_size_m * (ab[..., :1] * world.axis + ab[..., 1:2] * world.second)
    q = p - camera.eye
    depth = -(q @ camera.w)
    return camera.film_distance_m * np.stack([q @ camera.u, q @ camera.v], axis=-1) / depth[..., None]


def _pixel_polygons(camera):
    """Every pixel as a film-space square (P, 4, 2) in metres, row-major."""
    xmin, _, _, ymax = camera.window_m
    dx, dy = camera.pixel_m
    c, r = np.meshgrid(np.arange(camera.columns), np.arange(camera.rows))
    x0 = (xmin + c * dx).ravel()
    y1 = (ymax - r * dy).ravel()
    corners = np.stack([np.stack([x0, y1 - dy], -1), np.stack([x0 + dx, y1 - dy], -1),
                        np.stack([x0 + dx, y1], -1), np.stack([x0, y1], -1)], axis=1)
    return corners


def checkerboard_pinhole(camera, world, pair_budget):
    n, d1 = world.normal, camera.film_distance_m
    k = (world.origin - camera.eye) @ n
    shape = (camera.rows, camera.columns)
    if abs(k) < 1e-15:               # the eye lies in the plane: rays graze it, measure 0
        return Reference(np.full(shape, world.background), np.zeros(shape), True, "exact-checkerboard")
    sigma = math.copysign(1.0, k)
    # g(f) = sigma n . D(f) > 0 on the film where rays hit the plane; depth = |k| d1 / g.
    film_normal = -sigma * np.array([n @ camera.u, n @ camera.v])
    film_offset = -sigma * d1 * (n @ camera.w)
    pixels = _pixel_polygons(camera)
    P = len(pixels)
    count4 = np.full(P, 4)
    area_pixel = camera.pixel_m[0] * camera.pixel_m[1]
    hit_poly, hit_count = clip_convex(pixels, count4, film_normal, film_offset)
    area_hit = polygon_area(hit_poly, hit_count)

    finite = math.isfinite(world.half_extent_m)
    if finite:
        e = world.half_extent_m
        corners = np.array([world.origin + sa * e * world.axis + sb * e * world.second
                            for sa in (-1, 1) for sb in (-1, 1)])
        depth_max = max(float(-((corners - camera.eye) @ camera.w).max()), 0.0)
    else:
        window = pixels[[0, camera.columns - 1, P - camera.columns, P - 1]].reshape(-1, 2)
        g = sigma * (window @ (np.array([n @ camera.u, n @ camera.v]))) - sigma * d1 * (n @ camera.w)
        depth_max = float(abs(k) * d1 / g.min()) if np.all(g > 0) else math.inf
    if math.isinf(depth_max):       # the horizon is in view: truncate at a depth D
        depth_max = 2.0**20 * world.check_size_m        # then halve until the pairs fit
    depth_max *= 1.0 + 1e-9
    while True:
        h = abs(k) * d1 / depth_max
        near_poly, near_count = clip_convex(hit_poly, hit_count, film_normal, film_offset - h)
        with np.errstate(divide="ignore", invalid="ignore"):
            ab = _film_to_plane(camera, world, near_poly)
        used = (np.arange(near_poly.shape[1]) < near_count[:, None])[..., None]
        lo = np.floor(np.where(used, ab, np.inf).min(axis=1))
        hi = np.floor(np.where(used, ab, -np.inf).max(axis=1))
        empty = near_count < 3
        lo[empty], hi[empty] = 0, -1
        if finite:
            limit = world.half_extent_m / world.check_size_m
            lo = np.maximum(lo, np.floor(-limit))
            hi = np.minimum(hi, np.ceil(limit) - 1)
        cells = np.maximum(hi - lo + 1, 0).astype(np.int64)
        pairs = cells[:, 0] * cells[:, 1]
        if pairs.sum() <= pair_budget or finite:
            break
        depth_max /= 2.0
    area_near = polygon_area(near_poly, near_count)
    weighted = _sum_checks(camera, world, near_poly, near_count, lo, cells, pairs)
    covered_value, covered_area = weighted
    mean_value = 0.5 * (world.values[0] + world.values[1])
    area_far = np.maximum(area_hit - area_near, 0.0)
    total = (covered_value + world.background * (area_near - covered_area)
             + mean_value * area_far + world.background * (area_pixel - area_hit))
    image = (total / area_pixel).reshape(shape)
    spread = 0.5 * abs(world.values[0] - world.values[1])
    far_error = np.minimum(area_far, _aligned_far_bound(camera, world, pixels, k, sigma, h))
    bound = (spread * far_error / area_pixel).reshape(shape)
    bound = np.where(bound > 1e-12, bound + 1e-12, 0.0)
    return Reference(image, bound, bool(np.all(bound == 0)), "exact-checkerboard")


def _aligned_far_bound(camera, world, pixels, k, sigma, g_far):
    """Bound on |integral of s(alpha) s(beta)| over each pixel's far band (0 < g < g_far).

    When one check axis is horizontal in the plane (perpendicular to the view
    direction, as on a ground plane seen by an unrolled camera), the film lines of
    constant depth run along it: on each such line beta is constant and alpha is
    affine in the film coordinate xi with slope |k| c / (g s), so the integral of the
    +-1 square wave s(alpha) along the line is at most g s / (|k| c) in magnitude.
    Integrating over g (film distance dg / |gamma|) gives
    s (G2^2 - G1^2) / (2 |k| c |gamma|) for the band's g-range [G1, G2] in the pixel.
    Otherwise returns infinity (the caller keeps the band's area as the bound).
    """
    n = world.normal
    across = np.cross(n, camera.w)
    if np.linalg.norm(across) < 1e-12:
        return np.full(len(pixels), np.inf)
    across /= np.linalg.norm(across)
    c_a, c_b = abs(across @ world.axis), abs(across @ world.second)
    if min(c_a, c_b) > 1e-9:
        return np.full(len(pixels), np.inf)
    c = max(c_a, c_b)
    gamma = sigma * np.array([n @ camera.u, n @ camera.v])
    g = pixels @ gamma - sigma * camera.film_distance_m * (n @ camera.w)     # (P, 4) corners
    g1 = np.clip(g.min(axis=1), 0.0, g_far)
    g2 = np.clip(g.max(axis=1), 0.0, g_far)
    return world.check_size_m * (g2**2 - g1**2) / (2.0 * abs(k) * c * np.linalg.norm(gamma))


def _sum_checks(camera, world, near_poly, near_count, lo, cells, pairs, chunk=1 << 19):
    """Per pixel: sum of value x film area of every check piece, and their total area.

    Checks wholly inside a pixel's footprint are measured directly (their four
    corners mapped to the film, one shoelace); checks wholly outside are skipped;
    only checks cut by the footprint's boundary are clipped.
    """
    P, V = near_poly.shape[:2]
    value_sum, area_sum = np.zeros(P), np.zeros(P)
    owner_all = np.repeat(np.arange(P), pairs)
    local_all = np.arange(len(owner_all)) - np.repeat(np.cumsum(pairs) - pairs, pairs)
    limit = world.half_extent_m / world.check_size_m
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
        a0, a1 = np.maximum(i, -limit), np.minimum(i + 1, limit)
        b0, b1 = np.maximum(j, -limit), np.minimum(j + 1, limit)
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
