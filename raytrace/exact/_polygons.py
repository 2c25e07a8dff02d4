"""Pinhole, static rectangles of any orientation: exact polygon clipping on the film.

Through a pinhole, the film points whose ray meets a rectangle at t > 0 form a convex
region, the intersection of five half-planes that are affine in the film point f: the
ray D(f) = (x, y, -d1) (camera coordinates) hits the rectangle's plane in front when
sigma n.D(f) > 0 (sigma the sign of c.n), and inside it when |A(f)| <= sigma n.D(f) and
|B(f)| <= sigma n.D(f), with A, B the hit's local coordinates times n.D(f). A corner
behind the camera needs no care: its region is still these half-planes, unbounded if
need be. Rectangle j is nearer than rectangle k at f when
|c_j.n_j| sigma_k n_k.D(f) < |c_k.n_k| sigma_j n_j.D(f), another affine half-plane
(at equal depth, to the tracer's DEPTH_TIE, the one listed first wins). The area of a
pixel where k is seen is then, by inclusion-exclusion over the others, a signed sum
of areas of pixels clipped by half-planes, each exact to rounding.
"""

from __future__ import annotations

import numpy as np

from ..geometry import clip_convex, polygon_area
from ..worlds import DEPTH_TIE, edge_on_through_eye, rectangle_normal
from ._board import _pixel_polygons
from ._result import Reference

MAX_SUBSETS = 1 << 14        # inclusion-exclusion terms whose region meets the film


def _affine(vector, d1):
    """The coefficients (px, py, q) of vector . D(f) = px x + py y + q."""
    return np.array([vector[0], vector[1], -d1 * vector[2]])


def film_halfplanes(camera, world, time):
    """Per rectangle: its five half-planes (5, 3) rows (px, py, q) meaning
    px x + py y + q <= 0, the affine front function sigma n.D (3,) and |c.n|, in
    camera coordinates at ``time``; None for a rectangle whose plane holds the eye."""
    d1 = camera.film_distance_m
    out = []
    for rect in world.rectangles:
        if edge_on_through_eye(rect, camera.eye, (time, time)):
            out.append(None)                  # exactly edge-on: hit by no ray from the eye
            continue
        c = camera.to_camera(rect.center + time * rect.velocity)
        hu, hv = camera.vector_to_camera(rect.half_u), camera.vector_to_camera(rect.half_v)
        n = rectangle_normal(hu, hv)
        cn = c @ n
        if cn == 0.0:
            out.append(None)                  # edge-on through the eye: hit by no ray
            continue
        sigma = np.sign(cn)
        front = sigma * _affine(n, d1)         # > 0 where the ray meets the plane in front
        rows = [-front]
        for h in (hu, hv):
            local = (cn * _affine(h, d1) - (c @ h) * _affine(n, d1)) / (h @ h)
            rows += [local - front, -local - front]
        out.append((np.array(rows), front, abs(cn)))
    return out


def _nearer(planes, j, k):
    """Half-plane (px, py, q) where rectangle j is seen in front of k, by the tracer's
    rule: nearer by more than DEPTH_TIE, or listed first and not farther by more than
    it; 'all' / 'none' where the rule is the same everywhere."""
    (_, front_j, cn_j), (_, front_k, cn_k) = planes[j], planes[k]
    # t_j < t_k (1 - tie) for j listed after k; t_j <= t_k / (1 - tie) for j before
    factor = (1.0 - DEPTH_TIE) if j > k else 1.0 / (1.0 - DEPTH_TIE)
    row = cn_j * front_k - factor * cn_k * front_j
    if np.all(np.abs(row) <= 1e-12 * (np.abs(cn_j * front_k).max() + np.abs(cn_k * front_j).max())):
        return "all" if j < k else "none"
    return row


def _clip_rows(poly, count, rows):
    for px, py, q in rows:
        poly, count = clip_convex(poly, count, np.array([px, py]), -q)
    return poly, count


def rectangles_pinhole(camera, world, time, max_subsets=MAX_SUBSETS):
    """Exact image of static rectangles of any orientation through a pinhole, or None
    when the rectangles overlap on the film so much that inclusion-exclusion would take
    more than ``max_subsets`` terms (any number of rectangles that overlap little is
    fine: a subset whose region misses the film window is never expanded)."""
    pixels = _pixel_polygons(camera)
    P = len(pixels)
    area_pixel = camera.pixel_m[0] * camera.pixel_m[1]
    xmin, ymin, xmax, ymax = camera.window_m
    window = np.array([[[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]]])
    planes = film_halfplanes(camera, world, time)
    image = np.full(P, float(world.background))
    budget = [max_subsets]
    for k, plane in enumerate(planes):
        if plane is None:
            continue
        others = []
        for j, other in enumerate(planes):
            if j == k or other is None:
                continue
            nearer = _nearer(planes, j, k)
            if isinstance(nearer, str):
                if nearer == "all":
                    others.append(other[0])
                continue
            others.append(np.vstack([other[0], nearer]))
        weight = float(world.rectangles[k].value) - float(world.background)
        visible = _visible_area(pixels, window, plane[0], others, budget)
        if visible is None:
            return None
        image += weight * visible / area_pixel
    shape = (camera.rows, camera.columns)
    return Reference(image.reshape(shape), np.zeros(shape), True, "exact-rectangles-polygon")


def _visible_area(pixels, window, own, others, budget):
    """Area of each pixel inside ``own`` and outside every region of ``others``, by
    inclusion-exclusion; subsets whose region misses the film window are skipped with
    all their supersets. None once more than ``budget[0]`` terms were needed."""
    P = len(pixels)
    total = np.zeros(P)
    stack = [((), own)]
    while stack:
        subset, rows = stack.pop()
        probe, probe_count = _clip_rows(window.copy(), np.array([4]), rows)
        if probe_count[0] < 3 or polygon_area(probe, probe_count)[0] == 0.0:
            continue
        budget[0] -= 1
        if budget[0] < 0:
            return None
        poly, count = _clip_rows(pixels, np.full(P, 4), rows)
        total += (-1.0) ** len(subset) * polygon_area(poly, count)
        start = subset[-1] + 1 if subset else 0
        for j in range(start, len(others)):
            stack.append((subset + (j,), np.vstack([rows, others[j]])))
    return total
