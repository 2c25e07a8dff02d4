"""Exact pixel integrals where mathematics allows, a bounded estimate elsewhere.

``reference(scene)`` returns the image a box filter over pixel x aperture x shutter
would give with infinitely many samples, with a per-pixel error bound
(`Reference.bound`, `bound_kind`, `confidence`):

1. pinhole checkerboard of any orientation (`_checkerboard`): every pixel's footprint
   on the plane is a convex polygon; each check it touches is clipped against it (or,
   whole, measured in closed form) and its film area summed. A finite board is exact;
   on an infinite one, a pixel reaching the horizon is exact to a depth D of its own
   and the band beyond carries a deterministic bound that falls like 1/D^2.
2. pinhole rectangles of any orientation (`_polygons`): film half-planes and
   inclusion-exclusion over the ones that overlap on the film, exact.
3. fronto-parallel static rectangles (`_rectangles`: square aperture or pinhole; `_disk`:
   round aperture) and pinhole rectangles sliding parallel to the film (`_moving`):
   exact closed forms.

Anything else is estimated (`_estimate`) with Owen-scrambled Sobol samples over all
used dimensions, several independent scrambles per pixel, with a statistical bound
(``confidence`` 0.999 per pixel) plus a deterministic term for rectangles no sample
saw; ``exact=False``. docs/scene-format.md lists every route.

One module per route; this facade only picks the route.
"""

from __future__ import annotations

import numpy as np

from ..camera import ThinLensCamera
from ._checkerboard import checkerboard_pinhole
from ._disk import rectangles_disk
from ._estimate import estimate
from ._moving import rectangles_moving
from ._polygons import rectangles_pinhole
from ._rectangles import camera_rectangles, rectangles_static
from ._result import Reference

__all__ = ["Reference", "estimate", "reference"]


def reference(scene, *, pair_budget=None, estimate_spp=256, scrambles=8, rng=0, progress=None):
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
    progress : bool, optional
        Progress bar of the fallback estimate on stderr (default: only on a terminal).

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
        exact = _exact_rectangles(scene, camera, world)
        if exact is not None:
            return exact
    return estimate(scene, spp=estimate_spp, scrambles=scrambles, rng=rng, progress=progress)


def _exact_rectangles(scene, camera, world):
    """The exact reference of a rectangles scene where one route gives it, else None."""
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
        if camera.pinhole:
            return rectangles_moving(camera, world, rects, shutter)
    if camera.pinhole and still:
        return rectangles_pinhole(camera, world, shutter[0])
    return None
