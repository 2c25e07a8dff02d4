"""The fallback reference: Owen-scrambled Sobol samples, several independent scrambles.

Its bound has two parts, added per pixel:

- statistical: a Student t interval of the mean of the ``scrambles`` independent
  scrambles at the two-sided confidence `CONFIDENCE` (0.999: 5.4 standard errors with
  8 scrambles, 7 degrees of freedom), valid if the scramble means are normal, and at
  least one sample's share of the value range (scrambled nets count a small region's
  samples almost alike in every scramble, so the scrambles can agree where the truth
  differs by that much); 0 only where every ray of the pixel provably sees one value
  (a static rectangle covering the pixel through the whole lens with no other near,
  or background with no rectangle near);
- deterministic, for geometry that no sample saw: every rectangle whose conservative
  film footprint (`footprints`: over the whole lens and shutter) touches a pixel but
  that no sample of that pixel hit adds the footprint's share of the pixel times the
  range of the scene's values, so a sliver missed by every scramble cannot leave a
  small bound. This part is loose where a defocused edge's blur only just reaches a
  pixel.
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np

from samplers import REFERENCE_SAMPLER, as_generator, check_int

from ..geometry import clip_convex, polygon_area
from ._result import Reference

CONFIDENCE = 0.999
CHUNK_PIXELS = 256


def standard_errors(scrambles, confidence=CONFIDENCE):
    """Standard errors of a mean of ``scrambles`` normal values that a two-sided
    Student t interval at ``confidence`` spans (scrambles - 1 degrees of freedom)."""
    from scipy.stats import t

    return float(t.ppf(0.5 + confidence / 2.0, scrambles - 1))


def estimate(scene, *, spp=256, scrambles=8, rng=0, progress=None):
    """Mean of ``scrambles`` independent scrambled-Sobol estimates and its bound.

    ``progress`` draws a tqdm bar on stderr (None: only on a terminal).

    Each pixel gets its own Owen-scrambled (hash-based, `samplers.sobol_owen`) joint
    Sobol set over every used dimension, per scramble. See the module docstring for
    the bound, which is statistical (``Reference.confidence``).
    """
    from ..camera import ThinLensCamera
    from ..renderer import trace_pixels
    from ..worlds import world_in_camera

    spp = check_int(spp, "spp")
    scrambles = check_int(scrambles, "scrambles", minimum=2)
    gen = as_generator(rng)
    camera = ThinLensCamera(scene.camera)
    world = world_in_camera(scene.world, camera)
    rectangles = scene.world.kind == "rectangles"
    if rectangles:     # the same world, each rectangle valued by its index + 1
        ids = world_in_camera(replace(scene.world, background=0.0, rectangles=tuple(
            replace(r, value=float(i + 1)) for i, r in enumerate(scene.world.rectangles))), camera)
    P = camera.rows * camera.columns
    means = np.empty((scrambles, P))
    seen = np.zeros((P, len(scene.world.rectangles) + 1 if rectangles else 1), dtype=bool)
    import sys

    from tqdm import tqdm

    bar = tqdm(total=scrambles * -(-P // CHUNK_PIXELS), desc="samplab reference (estimate)",
               file=sys.stderr, delay=0.5, leave=False, dynamic_ncols=True,
               disable=None if progress is None else not progress)
    for s in range(scrambles):
        for start in range(0, P, CHUNK_PIXELS):
            bar.update()
            pixels = np.arange(start, min(start + CHUNK_PIXELS, P))
            twin = copy.deepcopy(gen)           # the same samples for the id pass
            values = trace_pixels(scene, camera, world, pixels, REFERENCE_SAMPLER, spp, "joint", gen)
            means[s, pixels] = values.mean(axis=1)
            if rectangles:
                hit = trace_pixels(scene, camera, ids, pixels, REFERENCE_SAMPLER, spp, "joint", twin)
                hit = hit.astype(np.int64)
                for index in np.unique(hit):
                    seen[pixels, index] |= (hit == index).any(axis=1)
    bar.close()
    values = _values(scene.world)
    spread = max(values) - min(values)
    bound = np.maximum(standard_errors(scrambles) * means.std(axis=0, ddof=1) / math.sqrt(scrambles),
                       spread / spp)
    if rectangles:
        shares, covered = footprint_shares(scene, camera)
        touched = shares > 0
        only_background = seen[:, 0] & (seen.sum(axis=1) == 1) & ~touched.any(axis=1)
        only_one = (covered & (touched.sum(axis=1) == 1)[:, None]).any(axis=1)
        bound = np.where(only_background | only_one, 0.0, bound)
        # a rectangle no sample of the pixel hit may still cover its footprint's share
        bound = bound + (shares * ~seen[:, 1:]).sum(axis=1) * spread
    shape = (camera.rows, camera.columns)
    return Reference(means.mean(axis=0).reshape(shape), bound.reshape(shape), False,
                     "sobol-estimate", CONFIDENCE)


def _values(world):
    if world.kind == "rectangles":
        return [r.value for r in world.rectangles] + [world.background]
    if world.kind == "checkerboard":
        return [*world.values, world.background]
    return [*world.face_values, world.background]


def footprints(scene, camera):
    """Per rectangle, (outer, inner) film half-planes (K, 3), rows (nx, ny, b) meaning
    nx x + ny y + b <= 0: outer holds every film point whose ray can hit it through any
    lens point during the shutter (the convex hull of its projected corners at both
    shutter ends, pushed out by the largest defocus blur d1 R |1/d0 - 1/z|; None: the
    whole film, where a corner comes near or behind the lens plane); inner, for a
    rectangle that does not move, the film points whose every ray hits it (the hull
    pulled in by the blur), else None; and the rectangle's depth range (zmin, zmax)
    over the shutter (None where the film is whole)."""
    from scipy.spatial import ConvexHull, QhullError

    d1, d0 = camera.film_distance_m, camera.focus_distance_m
    radius = camera.lens_radius_m * (math.sqrt(2.0) if scene.camera.aperture == "square" else 1.0)
    t_open, t_close = scene.camera.shutter
    out = []
    for r in scene.world.rectangles:
        corners = np.array([r.center + t * r.velocity + a * r.half_u + b * r.half_v
                            for t in (t_open, t_close) for a in (-1, 1) for b in (-1, 1)])
        q = corners - camera.eye
        depth = -(q @ camera.w)
        if np.any(depth <= 1e-9 * (np.abs(q).max() + 1e-300)):
            out.append((None, None, None))
            continue
        film = d1 * np.stack([q @ camera.u, q @ camera.v], axis=-1) / depth[:, None]
        # a lens point l moves a point's film image by d1 l (1 / d0 - 1 / z): at most
        blur = d1 * radius * np.abs((0.0 if math.isinf(d0) else 1.0 / d0) - 1.0 / depth).max()
        slack = blur + 1e-9 * np.abs(film).max()
        try:
            rows = ConvexHull(film).equations.copy()          # unit normals: n . x + b <= 0
        except QhullError:                                    # edge-on: a box instead
            rows = np.array([[-1.0, 0.0, film[:, 0].min()], [1.0, 0.0, -film[:, 0].max()],
                             [0.0, -1.0, film[:, 1].min()], [0.0, 1.0, -film[:, 1].max()]])
        outer, inner = rows.copy(), rows.copy()
        outer[:, 2] -= slack
        inner[:, 2] += slack
        still = not np.any(r.velocity) or t_close == t_open
        out.append((outer, inner if still else None, (depth.min(), depth.max())))
    return out


def footprint_shares(scene, camera):
    """(P, rectangles) each: the share of each pixel inside each rectangle's outer
    `footprints` where nothing hides it, and whether the pixel lies wholly inside its
    inner one (every ray through the pixel hits it). A rectangle is hidden in a pixel
    that a rectangle wholly nearer covers: every ray's depth grows along it, so it meets
    the nearer one first."""
    from ._board import _pixel_polygons

    pixels = _pixel_polygons(camera)
    area_pixel = camera.pixel_m[0] * camera.pixel_m[1]
    n = len(scene.world.rectangles)
    shares, covered = np.ones((len(pixels), n)), np.zeros((len(pixels), n), dtype=bool)
    found = footprints(scene, camera)
    for index, (outer, inner, _) in enumerate(found):
        for rows, is_outer in ((outer, True), (inner, False)):
            if rows is None:
                continue
            poly, count = pixels, np.full(len(pixels), 4)
            for nx, ny, b in rows:
                poly, count = clip_convex(poly, count, np.array([nx, ny]), -b)
            share = polygon_area(poly, count) / area_pixel
            if is_outer:
                shares[:, index] = share
            else:
                covered[:, index] = share >= 1.0 - 1e-9
    for front, (_, _, near) in enumerate(found):
        for back, (_, _, far) in enumerate(found):
            if near is not None and far is not None and near[1] < far[0]:
                shares[covered[:, front], back] = 0.0
    return shares, covered
