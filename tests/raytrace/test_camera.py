"""Ray generation against hand-computed rays, and the thin-lens focus property."""

import copy
import math
import tomllib

import numpy as np
import pytest

import raytrace
from raytrace import ThinLensCamera, scene_from_dict
from raytrace.scene import SCENE_DIR

BASE = tomllib.loads((SCENE_DIR / "rect-focus.toml").read_text())


def camera(**changes):
    data = copy.deepcopy(BASE)
    data["camera"].update({"resolution": [36, 24], "aperture": "disk"})
    for key, value in changes.items():
        if value is None:
            data["camera"].pop(key, None)
        else:
            data["camera"][key] = value
    return ThinLensCamera(scene_from_dict(data).camera)


def test_pinhole_rays_by_hand():
    cam = camera(f_number=None, focus_distance_m="inf")       # 1 mm pixels, d1 = F = 50 mm
    origins, dirs = cam.generate_rays(np.array([[0.0, 0.0], [18.0, 12.0], [36.0, 24.0]]))
    assert np.allclose(origins, 0.0)
    assert np.allclose(dirs, [[-0.018, 0.012, -0.05], [0.0, 0.0, -0.05], [0.018, -0.012, -0.05]])


def test_basis_follows_the_conventions_with_a_tilted_up():
    data = copy.deepcopy(BASE)
    data["camera"].update({"look_from": [1.0, 2.0, 3.0], "look_at": [1.0, 2.0, 0.0],
                           "up": [0.3, 1.0, 0.5]})
    cam = ThinLensCamera(scene_from_dict(data).camera)
    assert np.allclose(cam.w, [0, 0, 1])
    assert np.allclose(cam.u, np.cross([0.3, 1.0, 0.5], cam.w) / np.linalg.norm(np.cross([0.3, 1.0, 0.5], cam.w)))
    assert np.allclose(cam.v, np.cross(cam.w, cam.u))


def test_lens_ray_by_hand():
    cam = camera()                                  # f/8, focus 2 m, d1 = 100/1.95 mm
    d1 = 0.05 * 2.0 / 1.95
    R = 0.05 / 16
    origin, direction = cam.generate_rays(np.array([[18.0, 12.0]]), np.array([[1.0, 0.5]]))
    assert np.allclose(origin, [[R, 0.0, 0.0]])      # concentric map: (1, 0.5) -> (1, 0)
    assert np.allclose(direction, [[-R, 0.0, -2.0]])
    assert cam.film_distance_m == pytest.approx(d1)


@pytest.mark.parametrize("aperture", ["disk", "square"])
def test_rays_from_one_film_point_meet_at_the_focus_point(aperture):
    cam = camera(aperture=aperture)
    rng = np.random.default_rng(0)
    raster = np.tile([[7.3, 5.9]], (50, 1))
    origins, dirs = cam.generate_rays(raster, rng.random((50, 2)))
    t = 2.0 / -dirs[:, 2]                    # depth d0 = 2 m along -w = -z
    meet = origins + t[:, None] * dirs
    assert np.allclose(meet, meet[0], atol=1e-12)
    chief_o, chief_d = cam.generate_rays(raster[:1])
    assert np.allclose(chief_o + (2.0 / -chief_d[0, 2]) * chief_d, meet[0])


def test_radius_zero_is_the_pinhole():
    lens = camera(f_number=None, aperture_radius_mm=0.0)
    pin = camera(f_number=None)
    raster = np.random.default_rng(1).random((20, 2)) * 20
    lens_uv = np.random.default_rng(2).random((20, 2))
    o1, d1 = lens.generate_rays(raster, lens_uv)
    o2, d2 = pin.generate_rays(raster)
    assert np.array_equal(o1, o2) and np.allclose(d1 / d1[:, 2:], d2 / d2[:, 2:], rtol=0, atol=1e-15)


def test_off_centre_stereo_windows_line_up_at_the_focus_plane():
    left = ThinLensCamera(raytrace.load_scene("stereo-left").camera)
    right = ThinLensCamera(raytrace.load_scene("stereo-right").camera)
    hits = []
    for cam in (left, right):
        o, d = cam.generate_rays(np.array([[0.0, 0.0], [48.0, 32.0]]))
        hits.append(o + (2.0 / -d[:, 2:]) * d)
    assert np.allclose(hits[0], hits[1], atol=1e-8)    # window shifts written to 1 nm


def test_non_square_pixels():
    cam = ThinLensCamera(raytrace.load_scene("nonsquare").camera)
    assert cam.pixel_m == pytest.approx((0.00075, 0.0015))
    assert math.isinf(cam.focus_distance_m)
