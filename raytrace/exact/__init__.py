"""Exact pixel integrals where mathematics allows, a bounded estimate elsewhere.

``reference(scene)`` returns the image a box filter over pixel x aperture x shutter
would give with infinitely many samples, with a guaranteed per-pixel error bound:

1. pinhole checkerboard of any orientation (to the horizon): every pixel's
   footprint on the plane is a convex polygon (the film pixel is first clipped to
   the half-plane of rays that hit the plane within a depth D); each check
   inside its bounding box is clipped against it, mapped back to the film (a
   homography keeps polygons polygons) and measured by the shoelace formula. The
   band between depth D and the horizon is given the mean check value and its area
   times |v0 - v1| / 2 is the bound; above the horizon is background, exactly.
2. fronto-parallel static rectangles through a square aperture (or a pinhole): a
   ray hits a rectangle when an x condition on (film x, lens x) and a y condition on
   (film y, lens y) both hold, so every probability is an x area times a y area,
   each a unit square clipped by straight lines. Occlusion is exact by
   inclusion-exclusion over the nearer rectangles.
   Through a round lens the same products become piecewise linear functions of the
   lens coordinates, integrated over the disk in closed form (raytrace._disk_exact).
3. pinhole, fronto-parallel rectangles moving parallel to the film: the covered
   fraction of a pixel is a product of two piecewise linear functions of time;
   between their breakpoints it is quadratic and Simpson's rule is exact.

Anything else is estimated with Owen-scrambled Sobol samples over all used dimensions,
several independent scrambles per pixel, with 4 standard errors as the bound and
``exact=False``.

One module per route (`_checkerboard`, `_rectangles`, `_disk`, `_moving`,
`_estimate`); this facade only picks the route.
"""

from __future__ import annotations

import numpy as np

from ..camera import ThinLensCamera
from ._checkerboard import checkerboard_pinhole
from ._disk import rectangles_disk
from ._estimate import estimate
from ._moving import rectangles_moving
from ._polygons import MAX_RECTANGLES, rectangles_pinhole
from ._rectangles import camera_rectangles, rectangles_static
from ._result import Reference

__all__ = ["Reference", "estimate", "reference"]


def reference(scene, *, pair_budget=None, estimate_spp=256, scrambles=8, rng=0):
    """The exact (or bounded) reference image of ``scene``; see the module docstring.

    Parameters
    ----------
    scene : Scene or str
    pair_budget : int, optional
        Most (pixel, check) pairs the pinhole checkerboard route may measure (default
        10**9 with numba, 4 * 10**6 without); where the horizon is in view, the
        truncation depths give way until the pairs fit.
    estimate_spp, scrambles : int, optional
        Samples per pixel and independent scrambles of the fallback estimate.
    rng : {None, int, SeedSequence, Generator}, optional
        Seed of the fallback estimate.

    Returns
    -------
    Reference
    """
    from ..scene import load_scene

    scene = load_scene(scene)
    camera = ThinLensCamera(scene.camera)
    world = scene.world
    if world.kind == "checkerboard" and camera.pinhole:
        return checkerboard_pinhole(camera, world, pair_budget)
    if world.kind == "rectangles":
        shutter = scene.camera.shutter
        rects = camera_rectangles(camera, world, shutter)
        still = not world.moving or shutter[1] == shutter[0]
        if rects is not None:
            moving = any(r["vx"] or r["vy"] for r in rects)
            square = camera.pinhole or scene.camera.aperture == "square"
            if not moving and square:
                return rectangles_static(camera, world, rects)
            if not moving:
                image = rectangles_disk(camera, world, rects)
                return Reference(image, np.zeros(image.shape), True, "exact-rectangles-disk")
            if moving and camera.pinhole:
                return rectangles_moving(camera, world, rects, shutter)
        if camera.pinhole and still and len(world.rectangles) <= MAX_RECTANGLES:
            return rectangles_pinhole(camera, world, shutter[0])
    return estimate(scene, spp=estimate_spp, scrambles=scrambles, rng=rng)
