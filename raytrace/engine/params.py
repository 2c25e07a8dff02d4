"""The camera and the analytic worlds as the float64 vectors the kernels read
(`raytrace.engine.kernel`)."""

from __future__ import annotations

import math

import numpy as np


APERTURES = {"pinhole": 0, "square": 1, "concentric": 2, "polar": 3}


def camera_parameters(camera):
    """The camera as the float64 vector the kernels read."""
    xmin, _, _, ymax = camera.window_m
    dx, dy = camera.pixel_m
    if camera.pinhole:
        aperture = APERTURES["pinhole"]
    elif camera.spec.aperture == "square":
        aperture = APERTURES["square"]
    else:
        aperture = APERTURES[camera.spec.disk_map]
    return np.array([xmin, ymax, dx, dy, camera.focus_scale, camera.film_distance_m,
                     camera.lens_radius_m, float(math.isfinite(camera.focus_distance_m)),
                     float(aperture)])


def checkerboard_parameters(world):
    """A camera-space checkerboard (`worlds.world_in_camera`) as a float64 vector."""
    size = world.check_size_m
    # x / size is x * (1 / size) exactly when size is a power of two: two divisions a
    # ray saved with no change to any result
    inverse = 1.0 / size if math.frexp(size)[0] == 0.5 else 0.0
    return np.array([world.origin @ world.normal, *world.normal, *world.axis,
                     world.origin @ world.axis, *world.second, world.origin @ world.second,
                     size, world.values[0], world.values[1], world.half_extent_m, inverse])


def rectangle_parameters(world):
    """Camera-space rectangles as rows (n, hu, hv, c.n, c.hu, c.hv, v.n, v.hu, v.hv, value),
    from the frame `worlds.shade_rectangles` uses."""
    from ..worlds import rectangle_frame

    rows = []
    for rect in world.rectangles:
        n, hu, hv = rectangle_frame(rect)
        rows.append([*n, *hu, *hv, rect.center @ n, rect.center @ hu, rect.center @ hv,
                     rect.velocity @ n, rect.velocity @ hu, rect.velocity @ hv, rect.value])
    return np.array(rows, dtype=np.float64).reshape(-1, 16)
