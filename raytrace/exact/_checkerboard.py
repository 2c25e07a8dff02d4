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
from dataclasses import dataclass

import numpy as np

from ..geometry import clip_convex, polygon_area
from ._result import Reference

TARGET_BOUND = 2e-4          # far-band bound aimed at, in pixel value units
COMPILED_PAIRS = 10**9       # pixel-check pairs the compiled check sums may take
NUMPY_PAIRS = 4 * 10**6      # ... and the numpy ones


@dataclass(frozen=True)
class Board:
    """The checkerboard in plane coordinates (alpha, beta, in checks) measured from the
    eye's foot on the plane, so that coordinates near the eye stay small and precise (a
    plane passing 1e-16 m from the eye keeps its digits). Check (i, j) covers
    [i - lattice[0], i + 1 - lattice[0]] x [j - lattice[1], j + 1 - lattice[1]], its
    value ``values[(i + j) % 2]`` (swapped from the world's when the lattice moved by an
    odd count); ``k`` = (origin - eye) . normal; ``limits`` the board's edges (alpha
    min, alpha max, beta min, beta max; infinite for an infinite board)."""

    normal: np.ndarray
    axis: np.ndarray
    second: np.ndarray
    check_size_m: float
    values: tuple
    background: float
    k: float
    lattice: tuple
    limits: tuple

    @property
    def finite(self):
        return math.isfinite(self.limits[1])


def local_board(camera, world):
    """The `Board` of ``world`` seen from ``camera``."""
    c = world.check_size_m
    relative = camera.eye - world.origin
    alpha, beta = relative @ world.axis / c, relative @ world.second / c
    shift_a, shift_b = float(np.round(alpha)), float(np.round(beta))
    values = tuple(world.values) if (shift_a + shift_b) % 2 == 0 else tuple(world.values[::-1])
    half = world.half_extent_m / c
    k = float(-(relative @ world.normal))
    # lengths in units of |k|: the image is the same at any scale, and products of four
    # depths can no longer underflow when the plane passes 1e-100 m from the eye
    scale = abs(k) if k != 0.0 else 1.0
    return Board(world.normal, world.axis, world.second, c / scale, values, world.background,
                 k / scale, (alpha - shift_a, beta - shift_b),
                 (-half - alpha, half - alpha, -half - beta, half - beta))


def _film_to_plane(camera, board, film):
    """Film points (..., 2) in metres -> plane coordinates in check units (..., 2)."""
    d = film[..., :1] * camera.u + film[..., 1:2] * camera.v - camera.film_distance_m * camera.w
    t = board.k / (d @ board.normal) / board.check_size_m
    return np.stack([t * (d @ board.axis), t * (d @ board.second)], axis=-1)


def _eye_frame(camera, board):
    """The affine maps of plane coordinates (alpha, beta) to the camera-space components
    (u, v, depth) of the point relative to the eye: three coefficients each."""
    c = board.check_size_m
    rows = []
    for direction, sign in ((camera.u, 1.0), (camera.v, 1.0), (camera.w, -1.0)):
        a, b = sign * c * (board.axis @ direction), sign * c * (board.second @ direction)
        rows += [sign * board.k * (board.normal @ direction), a, b]
    return np.array(rows)


def _plane_to_film(camera, board, ab):
    """Plane coordinates (check units) -> film points in metres."""
    f = _eye_frame(camera, board)
    a, b = ab[..., 0], ab[..., 1]
    depth = f[6] + f[7] * a + f[8] * b
    return camera.film_distance_m * np.stack([f[0] + f[1] * a + f[2] * b,
                                              f[3] + f[4] * a + f[5] * b], axis=-1) / depth[..., None]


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


def _footprint_cells(camera, world, poly, count, finite):
    """Each footprint's bounding box in checks: (lo (P, 2), cells (P, 2), pairs (P,))."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ab = _film_to_plane(camera, world, poly)
    used = (np.arange(poly.shape[1]) < count[:, None])[..., None]
    lattice = np.array(world.lattice)
    lo = np.floor(np.where(used, ab, np.inf).min(axis=1) + lattice)
    hi = np.floor(np.where(used, ab, -np.inf).max(axis=1) + lattice)
    empty = count < 3
    lo[empty], hi[empty] = 0, -1
    if finite:
        amin, amax, bmin, bmax = world.limits
        lo = np.maximum(lo, np.floor(np.array([amin, bmin]) + lattice))
        hi = np.minimum(hi, np.ceil(np.array([amax, bmax]) + lattice) - 1)
    cells = np.maximum(hi - lo + 1, 0).astype(np.int64)
    return lo, cells, cells[:, 0] * cells[:, 1]


def _touched_checks(camera, world, poly, count):
    """About how many checks the footprints touch: area plus perimeter, in checks."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ab = np.nan_to_num(_film_to_plane(camera, world, poly), nan=0.0, posinf=0.0, neginf=0.0)
    V = poly.shape[1]
    nxt = np.where(np.arange(V)[None, :] + 1 < count[:, None], np.arange(V)[None, :] + 1, 0)
    used = (np.arange(V)[None, :] < count[:, None]) & (count[:, None] >= 3)
    step = np.abs(np.take_along_axis(ab, nxt[..., None], axis=1) - ab).sum(-1)
    return float(polygon_area(ab, count).sum() + np.where(used, step, 0.0).sum() + len(poly))


def _sum_checks_compiled(camera, world, near_poly, near_count):
    """`_sum_checks` by the compiled row-by-row kernel (`_checks_kernel`)."""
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


def _far_band_bound(camera, world, hit_poly, hit_count, film_normal, film_offset, h, k):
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


def checkerboard_pinhole(camera, world, pair_budget=None, target=TARGET_BOUND, compiled=None):
    """The pinhole checkerboard reference; see the module docstring.

    A finite board is exact: its farthest corner bounds the depth of everything it can
    show, and beyond that depth there is only background. On an infinite board, a pixel
    whose footprint stays nearer than the horizon is exact; a pixel that reaches the
    horizon is exact to its own truncation depth D, chosen so that the far band's bound
    (`_far_band_bound`, given the mean check value) meets ``target`` unless the
    pixel-check pairs would exceed ``pair_budget`` (default: 10**9 for the compiled
    check sums, 4 * 10**6 for the numpy ones). ``compiled`` picks the check sums:
    numba's row-by-row kernel (default, where numba is installed) or the numpy
    reference `_sum_checks`.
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
    if abs((world.origin - camera.eye) @ world.normal) < 1e-9 * world.check_size_m:
        beside = _eye_on_plane(camera, board, abs((world.origin - camera.eye) @ world.normal))
        if beside.max_bound <= target:
            return beside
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
            h[deep] = _horizon_depths(camera, board, hit_poly[deep], hit_count[deep], film_normal,
                                      film_offset, k, spread_target(world, target) * area_pixel,
                                      pair_budget, deepest[deep], compiled)
        far = h > deepest
    near_poly, near_count = clip_convex(hit_poly, hit_count, film_normal, film_offset - h)
    area_near = polygon_area(near_poly, near_count)
    if compiled:
        covered_value, covered_area = _sum_checks_compiled(camera, board, near_poly, near_count)
    else:
        lo, cells, pairs = _footprint_cells(camera, board, near_poly, near_count, finite)
        covered_value, covered_area = _sum_checks(camera, board, near_poly, near_count, lo, cells, pairs)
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
        far_error = _far_band_bound(camera, board, hit_poly[far], hit_count[far], film_normal,
                                    film_offset, h[far], k)
        bound[far] = spread * np.minimum(far_error, area_far[far]) / area_pixel
        bound = np.where(bound > 0, bound + 1e-12, 0.0)
    bound = bound.reshape(shape)
    return Reference(image, bound, bool(np.all(bound == 0)), "exact-checkerboard")


def _eye_on_plane(camera, board, distance):
    """The plane passes ``distance`` (under 1e-9 checks) from the eye: a ray that meets
    it at g = sigma n . D does so within distance (|D| / g + 1) of the eye's foot, so
    beside the foot on the side of each check edge through the foot that the ray points
    to, unless g is so small that it reaches the next check edge or board edge, at
    rho checks from the foot. That film band next to the horizon is the bound (times
    the range of the values)."""
    n, d1 = board.normal, camera.film_distance_m
    sigma = math.copysign(1.0, board.k)
    pixels = _pixel_polygons(camera)
    P = len(pixels)
    area_pixel = camera.pixel_m[0] * camera.pixel_m[1]
    hit, hit_count = clip_convex(pixels, np.full(P, 4), -sigma * np.array([n @ camera.u, n @ camera.v]),
                                 -sigma * d1 * (n @ camera.w))
    total = board.background * (area_pixel - polygon_area(hit, hit_count))
    rho = [1.0 if x == 0.0 else min(abs(x - math.floor(x)), abs(math.ceil(x) - x)) or 1.0
           for x in board.lattice]
    rho += [abs(x) for x in board.limits if math.isfinite(x) and x != 0.0]
    xmin, ymin, xmax, ymax = camera.window_m
    longest = math.sqrt(max(abs(xmin), abs(xmax))**2 + max(abs(ymin), abs(ymax))**2 + d1 * d1)
    reach = min(rho) * board.check_size_m * distance          # in metres (board is in units of k)
    g_band = distance * longest / max(reach - distance, 1e-300)
    band, band_count = clip_convex(hit, hit_count, sigma * np.array([n @ camera.u, n @ camera.v]),
                                   sigma * d1 * (n @ camera.w) + g_band)
    values = [*board.values, board.background]
    bound = (max(values) - min(values)) * polygon_area(band, band_count) / area_pixel
    bound = np.where(bound > 0, bound * (1 + 1e-9) + 1e-15, 0.0)
    for sign_a in (1.0, -1.0):
        for sign_b in (1.0, -1.0):
            poly, count = hit, hit_count
            for axis, sign in ((board.axis, sign_a), (board.second, sign_b)):
                # sign * (D . axis) >= 0, with D = (x u + y v - d1 w)
                normal = -sign * np.array([axis @ camera.u, axis @ camera.v])
                poly, count = clip_convex(poly, count, normal, -sign * d1 * (axis @ camera.w))
            total += _foot_value(board, sign_a, sign_b) * polygon_area(poly, count)
    shape = (camera.rows, camera.columns)
    return Reference((total / area_pixel).reshape(shape), bound.reshape(shape),
                     bool(np.all(bound == 0)), "exact-checkerboard")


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


def spread_target(world, target):
    """The far band's bound (film area of |s s|) that gives a pixel error of ``target``."""
    spread = 0.5 * abs(world.values[0] - world.values[1])
    return math.inf if spread == 0 else target / spread


def _horizon_depths(camera, world, hit_poly, hit_count, film_normal, film_offset, k, wanted,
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
        meets = _far_band_bound(camera, world, hit_poly, hit_count, film_normal, film_offset,
                                np.maximum(ladder[middle], deepest), k) <= wanted
        high = np.where(meets, middle, high)
        low = np.where(meets, low, np.minimum(middle + 1, high))
    first = high
    for cap in range(int(first.max()), -1, -1):
        h = np.maximum(ladder[np.minimum(first, cap)], deepest)
        poly, count = clip_convex(hit_poly, hit_count, film_normal, film_offset - h)
        pairs = (_touched_checks(camera, world, poly, count) if compiled
                 else _footprint_cells(camera, world, poly, count, False)[2].sum())
        if pairs <= pair_budget:
            break
    return h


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
