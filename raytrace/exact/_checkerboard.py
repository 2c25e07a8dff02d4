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
from ._board import Board, _pixel_polygons, local_board
from ._checks import footprint_cells, sum_checks, sum_checks_compiled
from ._far_band import far_band_bound, horizon_depths, spread_target
from ._result import Reference

TARGET_BOUND = 2e-4          # far-band bound aimed at, in pixel value units
COMPILED_PAIRS = 10**9       # pixel-check pairs the compiled check sums may take
NUMPY_PAIRS = 4 * 10**6      # ... and the numpy ones


def checkerboard_pinhole(camera, world, pair_budget=None, target=TARGET_BOUND, compiled=None):
    """The pinhole checkerboard reference; see the module docstring.

    A finite board is exact: its farthest corner bounds the depth of everything it can
    show, and beyond that depth there is only background. On an infinite board, a pixel
    whose footprint stays nearer than the horizon is exact; a pixel that reaches the
    horizon is exact to its own truncation depth D, chosen so that the far band's bound
    (`_far_band.far_band_bound`, given the mean check value) meets ``target`` unless the
    pixel-check pairs would exceed ``pair_budget`` (default: 10**9 for the compiled
    check sums, 4 * 10**6 for the numpy ones). ``compiled`` picks the check sums:
    numba's row-by-row kernel (default, where numba is installed) or the numpy
    reference `_checks.sum_checks`.
    """
    from samplers.kernels import available

    compiled = available() if compiled is None else bool(compiled)
    if pair_budget is None:
        pair_budget = COMPILED_PAIRS if compiled else NUMPY_PAIRS
    board = local_board(camera, world)
    n, d1 = world.normal, camera.film_distance_m
    k = board.k
    shape = (camera.rows, camera.columns)
    background = np.full(shape, float(world.background))
    if k == 0.0:                     # the eye lies in the plane: rays graze it, measure 0
        return Reference(background, np.zeros(shape), True, "exact-checkerboard")
    # a plane a hair from the eye: an infinite one by its limit, whose bound is honest
    # (the general route loses the check edges near the eye's foot there), a finite one
    # by the general route unless it is within 1e-100 checks
    distance = abs((world.origin - camera.eye) @ world.normal)
    if distance < (1e-100 if math.isfinite(world.half_extent_m) else 1e-9) * world.check_size_m:
        return _eye_on_plane(camera, board, distance)
    sigma = math.copysign(1.0, k)
    # g(f) = sigma n . D(f) > 0 on the film where rays hit the plane; depth = |k| d1 / g.
    film_normal = -sigma * np.array([n @ camera.u, n @ camera.v])
    film_offset = -sigma * d1 * (n @ camera.w)
    pixels = _pixel_polygons(camera)
    P = len(pixels)
    area_pixel = camera.pixel_m[0] * camera.pixel_m[1]
    hit_poly, hit_count = clip_convex(pixels, np.full(P, 4), film_normal, film_offset)
    area_hit = polygon_area(hit_poly, hit_count)
    g_corner = -(hit_poly @ film_normal - film_offset)
    used = np.arange(hit_poly.shape[1])[None, :] < hit_count[:, None]
    g_min = np.where(used, g_corner, np.inf).min(axis=1)       # inf: the pixel misses the plane

    finite = math.isfinite(world.half_extent_m)
    far = np.zeros(P, dtype=bool)
    if finite:
        e = world.half_extent_m
        corners = np.array([world.origin + sa * e * world.axis + sb * e * world.second
                            for sa in (-1, 1) for sb in (-1, 1)])
        # depth is affine on the plane: the farthest corner bounds every board point's
        depth_max = float(-((corners - camera.eye) @ camera.w).min())
        if depth_max <= 0:           # the whole board is behind the camera
            return Reference(background, np.zeros(shape), True, "exact-checkerboard")
        h = np.full(P, abs((world.origin - camera.eye) @ n) * d1 / (depth_max * (1.0 + 1e-9)))
    else:
        # exact to its deepest point where that is shallow enough; otherwise (and where
        # the footprint reaches the horizon) truncated at a depth of its own
        deepest = np.where(np.isfinite(g_min), g_min / (1.0 + 1e-9), 0.0)
        h = deepest.copy()
        scale = abs(k) * d1 / board.check_size_m            # g at the depth of one check
        deep = (hit_count >= 3) & (g_min < scale / 4.0)
        if deep.any():
            h[deep] = horizon_depths(camera, board, hit_poly[deep], hit_count[deep], film_normal,
                                      film_offset, k, spread_target(world, target) * area_pixel,
                                      pair_budget, deepest[deep], compiled)
        far = h > deepest
    near_poly, near_count = clip_convex(hit_poly, hit_count, film_normal, film_offset - h)
    area_near = polygon_area(near_poly, near_count)
    if compiled:
        covered_value, covered_area = sum_checks_compiled(camera, board, near_poly, near_count)
    else:
        lo, cells, pairs = footprint_cells(camera, board, near_poly, near_count)
        covered_value, covered_area = sum_checks(camera, board, near_poly, near_count, lo, cells, pairs)
    area_far = np.maximum(area_hit - area_near, 0.0)
    # beyond the truncation depth: a finite board shows background, an infinite one is
    # given its mean check value and the far band's bound
    far_value = world.background if finite else 0.5 * (world.values[0] + world.values[1])
    total = (covered_value + world.background * (area_near - covered_area)
             + far_value * area_far + world.background * (area_pixel - area_hit))
    image = (total / area_pixel).reshape(shape)
    bound = np.zeros(P)
    if far.any():
        spread = 0.5 * abs(world.values[0] - world.values[1])
        far_error = far_band_bound(camera, board, hit_poly[far], hit_count[far], film_normal,
                                    film_offset, h[far], k)
        bound[far] = spread * np.minimum(far_error, area_far[far]) / area_pixel
        bound = np.where(bound > 0, bound + 1e-12, 0.0)
    bound = bound.reshape(shape)
    return _bounded_or_exact(image, bound)


def _bounded_or_exact(image, bound):
    """A Reference named for what it is: pixels reaching the horizon are truncated and
    bounded, and such a result was still called "exact-checkerboard"."""
    exact = bool(np.all(bound == 0))
    return Reference(image, bound, exact, "exact-checkerboard" if exact else "bounded-checkerboard")


def _eye_on_plane(camera, board, distance):
    """The plane passes ``distance`` (under 1e-9 checks) from the eye: a ray that meets
    it at g = sigma n . D does so within distance (|D| / g + 1) of the eye's foot, so
    beside the foot on the side of each check edge through the foot that the ray points
    to. The bound covers the rays that fare otherwise: near the horizon (g so small
    that they reach the next check or board edge, rho checks away), and, for an edge
    nearer the foot than the plane's distance (taken as through the foot), the rays
    that travel along its normal less than that; each a film band, times the range of
    the values."""
    n, d1 = board.normal, camera.film_distance_m
    sigma = math.copysign(1.0, board.k)
    pixels = _pixel_polygons(camera)
    P = len(pixels)
    area_pixel = camera.pixel_m[0] * camera.pixel_m[1]
    hit, hit_count = clip_convex(pixels, np.full(P, 4), -sigma * np.array([n @ camera.u, n @ camera.v]),
                                 -sigma * d1 * (n @ camera.w))
    xmin, ymin, xmax, ymax = camera.window_m
    longest = math.sqrt(max(abs(xmin), abs(xmax))**2 + max(abs(ymin), abs(ymax))**2 + d1 * d1)
    near = 1.0 / board.check_size_m            # checks as far as the plane is from the eye
    lattice, limits, bands, rho = list(board.lattice), list(board.limits), [], []
    for axis_index, axis in enumerate((board.axis, board.second)):
        offsets = [(lattice, axis_index)] + [(limits, 2 * axis_index + s) for s in (0, 1)]
        for values, i in offsets:
            x = values[i]
            if not math.isfinite(x):
                continue
            gap = abs(x) if values is limits else abs(x - round(x))
            if gap <= near:                      # as good as through the foot
                values[i] = 0.0 if values is limits else float(round(x))
                if gap > 0:
                    bands.append((axis, gap / near))
                rho.append(1.0 if values is lattice else math.inf)
            else:
                rho.append(gap if values is limits else min(gap, 1.0 - gap))
    foot = Board(board.normal, board.axis, board.second, board.check_size_m, board.values,
                 board.background, board.k, tuple(lattice), tuple(limits))
    reach = min(rho + [1.0]) * board.check_size_m * distance   # in metres
    g_band = distance * longest / max(reach - distance, 1e-300)
    band, band_count = clip_convex(hit, hit_count, sigma * np.array([n @ camera.u, n @ camera.v]),
                                   sigma * d1 * (n @ camera.w) + g_band)
    doubtful = polygon_area(band, band_count)
    for axis, share in bands:                    # |D . axis| <= share * longest
        row = np.array([axis @ camera.u, axis @ camera.v])
        width = share * longest
        strip, strip_count = clip_convex(hit, hit_count, row, width + d1 * (axis @ camera.w))
        strip, strip_count = clip_convex(strip, strip_count, -row, width - d1 * (axis @ camera.w))
        doubtful = doubtful + polygon_area(strip, strip_count)
    values = [*board.values, board.background]
    bound = (max(values) - min(values)) * doubtful / area_pixel
    bound = np.where(bound > 0, bound * (1 + 1e-9) + 1e-15, 0.0)
    total = board.background * (area_pixel - polygon_area(hit, hit_count))
    for sign_a in (1.0, -1.0):
        for sign_b in (1.0, -1.0):
            poly, count = hit, hit_count
            for axis, sign in ((board.axis, sign_a), (board.second, sign_b)):
                # sign * (D . axis) >= 0, with D = (x u + y v - d1 w)
                normal = -sign * np.array([axis @ camera.u, axis @ camera.v])
                poly, count = clip_convex(poly, count, normal, -sign * d1 * (axis @ camera.w))
            total += _foot_value(foot, sign_a, sign_b) * polygon_area(poly, count)
    shape = (camera.rows, camera.columns)
    return _bounded_or_exact((total / area_pixel).reshape(shape), bound.reshape(shape))


def _foot_value(board, sign_a, sign_b):
    """The value just beside the foot (plane coordinates 0, 0) toward (sign_a, sign_b)."""
    index, inside = [], True
    for offset, (low, high), sign in ((board.lattice[0], board.limits[:2], sign_a),
                                      (board.lattice[1], board.limits[2:], sign_b)):
        index.append(math.floor(offset) - (1 if offset == math.floor(offset) and sign < 0 else 0))
        inside &= (low < 0 or (low == 0 and sign > 0)) and (high > 0 or (high == 0 and sign < 0))
    if not inside:
        return board.background
    return board.values[(index[0] + index[1]) % 2]
