"""samplab scenes as Mitsuba 3 scene dictionaries (the like-for-like comparison of benchmarks/peers.py).

`scene_dict` is pure Python and numpy, so its geometry is tested without Mitsuba
(tests/house/test_peers.py); `load` turns the result into a Mitsuba scene, with
``mi.ScalarTransform4f`` built from the plain matrices and look-at triples.

Mitsuba's conventions used here (Mitsuba 3 plugin reference): the ``rectangle`` shape
spans [-1, 1]^2 in its local x-y plane with normal +z and uv = (local + 1) / 2; the
``checkerboard`` texture shows ``color0`` where both fractional uv coordinates are on
the same side of 0.5 (defaults 0.4 and 0.2); ``thinlens`` takes the horizontal field
of view of its chief rays, the aperture radius and the focus distance in scene units;
``area`` emitters radiate from the side the normal points to; the ``path`` integrator
with ``max_depth = 1`` returns emitted radiance of the first hit, and the ``box``
reconstruction filter makes a pixel the mean of its samples: a pixel integral, as in
samplab.
"""

from __future__ import annotations

import math

import numpy as np

MITSUBA_SAMPLERS = ("independent", "stratified", "multijitter", "ldsampler", "orthogonal")
VARIANTS = ("llvm_ad_mono", "scalar_rgb")


def sensor_dict(scene, sampler="independent", spp=16):
    """The ``thinlens`` (or ``perspective``) sensor of a samplab camera.

    Mitsuba's film is centred on the optical axis with square pixels, so off-centre
    windows and non-square pixels are refused rather than approximated.
    """
    cam = scene.camera
    xmin, ymin, xmax, ymax = cam.film_window_mm
    cols, rows = cam.resolution
    if not (math.isclose(xmin, -xmax, abs_tol=1e-9) and math.isclose(ymin, -ymax, abs_tol=1e-9)):
        raise ValueError(f"camera.film_window_mm must be centred for Mitsuba, got {cam.film_window_mm}")
    if not math.isclose((xmax - xmin) / cols, (ymax - ymin) / rows, rel_tol=1e-9):
        raise ValueError("Mitsuba's film has square pixels; this camera's are "
                         f"{(xmax - xmin) / cols:g} x {(ymax - ymin) / rows:g} mm")
    if cam.shutter[1] > cam.shutter[0]:
        raise ValueError("the Mitsuba adapter renders static scenes only (camera.shutter is open)")
    if cam.aperture_radius_mm > 0 and cam.aperture != "disk":
        raise ValueError(f"Mitsuba's thin lens is round; camera.aperture is {cam.aperture!r}")
    fov = math.degrees(2.0 * math.atan(xmax / cam.film_distance_mm))
    sensor = {
        "type": "thinlens" if cam.aperture_radius_mm > 0 else "perspective",
        "fov": fov,
        "fov_axis": "x",
        "to_world": ("look_at", tuple(cam.look_from), tuple(cam.look_at), tuple(cam.up)),
        "film": {"type": "hdrfilm", "width": int(cols), "height": int(rows),
                 "rfilter": {"type": "box"}, "pixel_format": "luminance",
                 "component_format": "float32"},
        "sampler": {"type": sampler, "sample_count": int(spp)},
    }
    if cam.aperture_radius_mm > 0:
        sensor["aperture_radius"] = cam.aperture_radius_mm / 1000.0
        sensor["focus_distance"] = float(cam.focus_distance_m)
    return sensor


def rectangle_matrix(center, half_u, half_v):
    """4x4 map of Mitsuba's [-1, 1]^2 rectangle onto center +- half_u +- half_v, with the
    local normal +z sent to half_u x half_v."""
    half_u, half_v = np.asarray(half_u, float), np.asarray(half_v, float)
    normal = np.cross(half_u, half_v)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = half_u, half_v, normal / np.linalg.norm(normal), center
    return m


def _facing(center, half_u, half_v, eye):
    """half_v flipped if needed so the normal half_u x half_v points toward the eye."""
    normal = np.cross(half_u, half_v)
    return half_v if normal @ (np.asarray(eye, float) - center) > 0 else -np.asarray(half_v)


def world_dict(scene):
    """Shapes of a samplab world: an emitting rectangle per samplab rectangle, or one
    finite emitting square carrying the checkerboard texture."""
    world, eye = scene.world, scene.camera.look_from
    if getattr(world, "background", 0.0) != 0.0:
        raise ValueError(f"world.background must be 0 (Mitsuba's empty sky is black), got {world.background}")
    shapes = {}
    if hasattr(world, "rectangles"):
        for i, r in enumerate(world.rectangles):
            if np.any(r.velocity != 0):
                raise ValueError(f"world.rectangles[{i}] moves; the adapter renders static scenes only")
            half_v = _facing(r.center, r.half_u, r.half_v, eye)
            shapes[f"rectangle_{i}"] = {
                "type": "rectangle", "to_world": rectangle_matrix(r.center, r.half_u, half_v),
                "emitter": {"type": "area", "radiance": float(r.value)}}
        return shapes
    extent = world.half_extent_m
    if not math.isfinite(extent):
        raise ValueError("Mitsuba's plane must be finite: set world.half_extent_m")
    ratio = extent / world.check_size_m
    if not math.isclose(ratio, round(ratio), rel_tol=0, abs_tol=1e-9):
        raise ValueError("world.half_extent_m must be a whole number of checks "
                         f"({extent} / {world.check_size_m} = {ratio:g}) to keep check corners at the origin")
    normal = world.normal if world.normal @ (np.asarray(eye) - world.origin) > 0 else -world.normal
    second = np.cross(normal, world.axis)
    # local (s, t) in [-1, 1]^2 -> origin + s E axis + t E second; uv scaled by E / c puts
    # Mitsuba's half-unit checks on samplab's c-metre checks with corners at the origin.
    shapes["checkerboard"] = {
        "type": "rectangle",
        "to_world": rectangle_matrix(world.origin, extent * world.axis, extent * second),
        "emitter": {"type": "area", "radiance": {
            "type": "checkerboard", "color0": float(world.values[0]), "color1": float(world.values[1]),
            "to_uv": ("scale", float(round(ratio)))}}}
    return shapes


def scene_dict(scene, sampler="independent", spp=16):
    """The whole Mitsuba scene dictionary, with transforms as plain data."""
    if sampler not in MITSUBA_SAMPLERS:
        raise ValueError(f"sampler must be one of {MITSUBA_SAMPLERS}, got {sampler!r}")
    return {"type": "scene", "integrator": {"type": "path", "max_depth": 1},
            "sensor": sensor_dict(scene, sampler, spp), **world_dict(scene)}


def _materialise(value, mi):
    if isinstance(value, dict):
        return {k: _materialise(v, mi) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return mi.ScalarTransform4f(value.tolist())
    if isinstance(value, tuple) and value and value[0] == "look_at":
        _, origin, target, up = value
        return mi.ScalarTransform4f().look_at(origin=list(origin), target=list(target), up=list(up))
    if isinstance(value, tuple) and value and value[0] == "scale":
        return mi.ScalarTransform3f().scale(value[1])
    return value


def load(scene, sampler="independent", spp=16):
    """A Mitsuba scene (the variant must already be set with ``mi.set_variant``)."""
    import mitsuba as mi

    return mi.load_dict(_materialise(scene_dict(scene, sampler, spp), mi))
