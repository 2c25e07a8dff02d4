"""The round-lens rectangle route: its closed forms, its terms, and the whole image."""

import math

import numpy as np
import pytest
from scipy import integrate

from raytrace import load_scene, reference, render
from raytrace.exact._disk import _axis_ramps, _disk_mean, corner_integral, ramp_integral
from raytrace.camera import ThinLensCamera
from raytrace.exact._rectangles import camera_rectangles as _camera_rectangles

R = 0.7


def disk_quad(f):
    """A 2D integral over the disk of radius R by scipy (slow but independent)."""
    value, _ = integrate.dblquad(lambda y, x: f(x, y), -R, R, lambda x: -math.sqrt(R * R - x * x),
                                 lambda x: math.sqrt(R * R - x * x), epsabs=1e-12, epsrel=1e-11)
    return value


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@pytest.mark.parametrize("a,b", [(0.23, -0.387), (-0.771, -0.812), (0.179, 0.386), (0.531, -0.835),
                                 (-0.3, 0.5), (0.0, 0.0), (0.6, 0.6), (-1.0, 0.2)])
def test_closed_forms_against_numerical_integration(a, b):
    assert ramp_integral(a, R) == pytest.approx(disk_quad(lambda x, y: max(x - a, 0.0)), abs=1e-8)
    assert corner_integral(a, b, R) == pytest.approx(
        disk_quad(lambda x, y: max(x - a, 0.0) * max(y - b, 0.0)), abs=1e-8)


def test_closed_forms_at_known_points():
    area = math.pi * R * R
    assert ramp_integral(-R, R) == pytest.approx(R * area)          # int (x + R) = R * area
    assert ramp_integral(0.0, R) == pytest.approx(2 * R**3 / 3)
    assert ramp_integral(R, R) == 0.0 and ramp_integral(2 * R, R) == 0.0
    # int (x + R)(y + R) = R^2 area (the odd terms vanish)
    assert corner_integral(-R, -R, R) == pytest.approx(R * R * area)
    assert corner_integral(0.6, 0.6, R) == 0.0                      # a^2 + b^2 > R^2
    a, b = np.random.default_rng(1).uniform(-R, R, (2, 50))
    assert np.allclose(corner_integral(a, b, R), corner_integral(b, a, R), atol=1e-15)


def test_every_inclusion_exclusion_term_against_a_lens_grid():
    """Per pixel, the disk mean of o_x o_y equals its average over a fine lens grid."""
    scene = load_scene("rect-disk")
    camera = ThinLensCamera(scene.camera)
    rects = _camera_rectangles(camera, scene.world, scene.camera.shutter)
    radius, d1, d0 = camera.lens_radius_m, camera.film_distance_m, camera.focus_distance_m
    g = (np.arange(900) + 0.5) / 900 * 2 - 1
    lx, ly = np.meshgrid(g * radius, g * radius)
    keep = lx**2 + ly**2 <= radius**2
    lx, ly = lx[keep], ly[keep]

    def overlap(lo_p, width, members, axis, lens):
        lo, hi = np.full_like(lens, lo_p), np.full_like(lens, lo_p + width)
        for j in members:
            r = rects[j]
            c, h = (r["x"], r["ex"]) if axis == 0 else (r["y"], r["ey"])
            alpha, beta = 1 - r["z"] / d0, r["z"] / d1
            lo, hi = np.maximum(lo, (c - h - alpha * lens) / beta), np.minimum(hi, (c + h - alpha * lens) / beta)
        return np.clip(hi - lo, 0, None) / width

    dx, dy = camera.pixel_m
    for members in [(0,), (1,), (2,), (0, 1), (1, 2), (0, 1, 2)]:
        mean = _disk_mean(_axis_ramps(camera, rects, members, 0), _axis_ramps(camera, rects, members, 1), radius)
        partial = np.argwhere((mean > 1e-6) & (mean < 1 - 1e-6))
        assert len(partial) > 10
        for r, c in partial[:: max(1, len(partial) // 12)]:
            x0 = camera.window_m[0] + dx * c
            y0 = camera.window_m[3] - dy * (r + 1)
            brute = np.mean(overlap(x0, dx, members, 0, lx) * overlap(y0, dy, members, 1, ly))
            assert mean[r, c] == pytest.approx(brute, abs=2e-5)


@pytest.mark.parametrize("name", ["rect-disk", "benchmarks/peer_scenes/rect-lens.toml"])
def test_reference_is_the_limit_of_unbiased_renders(name):
    """Independent uniform renders scatter around the exact image like N(0, 1) / sqrt(T)."""
    scene = load_scene(name)
    ref = reference(scene)
    assert ref.exact and ref.method == "exact-rectangles-disk" and ref.max_bound == 0
    spp = 1024 if name == "rect-disk" else 64
    images = np.stack([render(scene, "uniform", spp, rng=200 + k) for k in range(12)])
    mean, se = images.mean(0), images.std(0, ddof=1) / math.sqrt(12)
    varied = se > 1e-7
    z = (ref.image - mean)[varied] / se[varied]
    assert varied.sum() > 250
    assert abs(z.mean()) < 0.1 and 0.8 < z.std() < 1.3


def test_a_tiny_lens_tends_to_the_pinhole_image():
    import dataclasses
    scene = load_scene("rect-disk")
    pinhole = reference(dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, aperture_radius_mm=0.0)))
    tiny = reference(dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, aperture_radius_mm=1e-4)))
    assert pinhole.method == "exact-rectangles" and tiny.method == "exact-rectangles-disk"
    assert np.max(np.abs(tiny.image - pinhole.image)) < 1e-3
