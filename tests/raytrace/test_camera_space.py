"""Camera-space shading (the fast path) agrees with world-space shading ray for ray."""

import numpy as np
import pytest

import raytrace
from raytrace import ThinLensCamera
from raytrace.worlds import shade, world_in_camera


@pytest.mark.parametrize("name", ["checker-pinhole", "checker-tilted", "rect-defocus",
                                  "rect-disk", "motion", "stereo-left"])
def test_camera_space_and_world_space_rays_see_the_same_values(name):
    scene = raytrace.load_scene(name)
    cam = ThinLensCamera(scene.camera)
    rng = np.random.default_rng(0)
    n = 20000
    x, y = rng.random(n) * cam.columns, rng.random(n) * cam.rows
    lens = rng.random((n, 2)) if not cam.pinhole else None
    times = rng.random(n) if scene.world.moving else None
    world_o, world_d = cam.rays(x, y, lens)
    cam_o, cam_d = cam.camera_rays(x, y, lens)
    a = shade(scene.world, world_o, world_d, times)
    b = shade(world_in_camera(scene.world, cam), cam_o, cam_d, times)
    # Rounding differs between the two frames, so a ray within ~1e-15 of an edge could
    # flip; among 20,000 random rays none does.
    assert np.array_equal(a, b)


def test_camera_rays_are_the_world_rays_in_the_camera_basis():
    scene = raytrace.load_scene("rect-defocus")
    cam = ThinLensCamera(scene.camera)
    rng = np.random.default_rng(1)
    x, y, lens = rng.random(50) * 48, rng.random(50) * 32, rng.random((50, 2))
    world_o, world_d = cam.rays(x, y, lens)
    cam_o, cam_d = cam.camera_rays(x, y, lens)
    basis = np.stack([cam.u, cam.v, cam.w])                     # rows: camera axes
    back_o = cam.eye[:, None] + basis.T @ np.stack(np.broadcast_arrays(*cam_o, x))[:3]
    back_d = basis.T @ np.stack(np.broadcast_arrays(*cam_d, x))[:3]
    assert np.allclose(back_o, world_o, atol=1e-14) and np.allclose(back_d, world_d, atol=1e-14)
