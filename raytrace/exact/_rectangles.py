"""Fronto-parallel rectangles: the camera-space description every rectangle route
uses, and the static route through a pinhole or a square aperture.

A ray hits a rectangle when an x condition on (film x, lens x) and a y condition on
(film y, lens y) both hold, so every probability is an x area times a y area, each a
unit square clipped by straight lines. Occlusion is exact by inclusion-exclusion over
the nearer rectangles.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..geometry import square_halfplanes_area
from ..worlds import DEPTH_TIE
from ._result import Reference

MAX_OCCLUSION_RECTANGLES = 12


def camera_rectangles(camera, world, shutter):
    """Rectangles in camera coordinates if every one is fronto-parallel with edges along
    u and v and moves parallel to the film; else None (no exact route)."""
    out = []
    for index, r in enumerate(world.rectangles):
        spans = []
        for axis in (camera.u, camera.v):
            a, b = abs(r.half_u @ axis), abs(r.half_v @ axis)
            if min(a, b) > 1e-12 * max(a, b, 1e-300):
                return None                   # an edge is not along u or v
            spans.append(max(a, b))
        if abs(r.half_u @ camera.w) > 1e-12 * np.linalg.norm(r.half_u) or \
                abs(r.half_v @ camera.w) > 1e-12 * np.linalg.norm(r.half_v):
            return None
        if abs(r.velocity @ camera.w) > 1e-12 * np.linalg.norm(r.velocity):
            return None                       # moving in depth: the image scales as 1/z
        # position at the shutter's opening time; velocity in camera coordinates
        q = r.center + shutter[0] * r.velocity - camera.eye
        out.append({"index": index, "x": q @ camera.u, "y": q @ camera.v, "z": -(q @ camera.w),
                    "ex": spans[0], "ey": spans[1], "value": r.value,
                    "vx": float(r.velocity @ camera.u) * (shutter[1] - shutter[0]),
                    "vy": float(r.velocity @ camera.v) * (shutter[1] - shutter[0])})
    visible = [r for r in out if r["z"] > 0]
    if len(visible) > MAX_OCCLUSION_RECTANGLES:
        return None
    # nearest first; equal depth (to the tracer's DEPTH_TIE): the one listed first wins
    ordered = sorted(visible, key=lambda r: (r["z"], r["index"]))
    swapped = True
    while swapped:
        swapped = False
        for i in range(len(ordered) - 1):
            a, b = ordered[i], ordered[i + 1]
            if b["index"] < a["index"] and b["z"] * (1.0 - DEPTH_TIE) <= a["z"]:
                ordered[i], ordered[i + 1] = b, a
                swapped = True
    return ordered


def first_hit_terms(rects):
    """For every rectangle k: the subsets S of nearer ones with sign (-1)^|S|, so that
    P(k is the first hit) = sum sign * P(all of S + {k} are hit)."""
    for k, rect in enumerate(rects):
        for size in range(k + 1):
            for subset in itertools.combinations(range(k), size):
                yield rect, subset + (k,), (-1) ** size


def film_axis(camera, axis):
    """Pixel lines along film x (axis 0: columns) or y (axis 1: rows): (count, step,
    start, direction), start the film coordinate where the pixel parameter p is 0 (a
    column's left edge, a row's top edge) and direction its sign as p grows."""
    if axis == 0:
        count, step = camera.columns, camera.pixel_m[0]
        return count, step, camera.window_m[0] + step * np.arange(count), 1.0
    count, step = camera.rows, camera.pixel_m[1]
    return count, step, camera.window_m[3] - step * np.arange(count), -1.0


def member_optics(camera, rects, members, axis):
    """(centre, half-size, alpha, beta) of each member along the axis: the ray from film
    coordinate f through lens coordinate l meets the member's plane at beta f + alpha l."""
    d1, d0 = camera.film_distance_m, camera.focus_distance_m
    for j in members:
        r = rects[j]
        centre, half = (r["x"], r["ex"]) if axis == 0 else (r["y"], r["ey"])
        alpha = 1.0 if math.isinf(d0) else 1.0 - r["z"] / d0
        yield centre, half, alpha, r["z"] / d1


def _axis_fraction(camera, rects, members, axis):
    """P(every rectangle in ``members`` is hit along one axis) per column (axis 0) or row.

    In (film, lens) unit-square coordinates (p, q) the condition for rectangle j is
    lo_j <= beta_j * step * p + 2 R alpha_j q <= hi_j, two half-planes each.
    """
    R = camera.lens_radius_m
    count, step, start, direction = film_axis(camera, axis)
    normals, offsets = [], []
    for centre, half, alpha, beta in member_optics(camera, rects, members, axis):
        a = beta * step * direction
        b = 2.0 * R * alpha
        base = beta * start - R * alpha                             # value at p = q = 0
        normals += [(a, b), (-a, -b)]
        offsets += [centre + half - base, -(centre - half - base)]
    normals = np.broadcast_to(np.array(normals), (count, len(normals), 2))
    offsets = np.stack(offsets, axis=1)
    return square_halfplanes_area(normals, offsets)


def rectangles_static(camera, world, rects):
    shape = (camera.rows, camera.columns)
    image = np.full(shape, float(world.background))
    for rect, members, sign in first_hit_terms(rects):
        fx = _axis_fraction(camera, rects, members, 0)
        fy = _axis_fraction(camera, rects, members, 1)
        image += sign * (rect["value"] - world.background) * np.outer(fy, fx)
    return Reference(image, np.zeros(shape), True, "exact-rectangles")
