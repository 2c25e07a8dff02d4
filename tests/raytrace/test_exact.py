"""Exact references against brute force, and the exact routes against each other."""

import copy
import math
import tomllib

import numpy as np
import pytest

import raytrace
from raytrace import reference, render, scene_from_dict
from raytrace.scene import SCENE_DIR


def data_of(name):
    return tomllib.loads((SCENE_DIR / f"{name}.toml").read_text())


def tiny(name, columns=6, rows=4, **camera):
    data = data_of(name)
    data["camera"]["resolution"] = [columns, rows]
    data["camera"].update(camera)
    return scene_from_dict(data)


def brute_force(scene, spp=1 << 14, repeats=12):
    """Mean and standard error of independent jittered renders (unbiased).

    The SE itself comes from 12 renders, so the tests allow 6 SE (Student t, 11 dof).
    """
    images = np.stack([render(scene, "jittered", spp, rng=seed) for seed in range(repeats)])
    return images.mean(0), images.std(0, ddof=1) / math.sqrt(repeats)


@pytest.mark.parametrize("name, method", [
    ("checker-front", "exact-checkerboard"), ("checker-tilted", "exact-checkerboard"),
    ("checker-pinhole", "exact-checkerboard"), ("nonsquare", "exact-checkerboard"),
    ("rect-focus", "exact-rectangles"), ("rect-defocus", "exact-rectangles"),
    ("stereo-left", "exact-rectangles"), ("motion", "exact-moving-rectangles"),
    ("rect-disk", "exact-rectangles-disk"),
])
def test_reference_agrees_with_brute_force_within_its_bound(name, method):
    scene = tiny(name)
    ref = reference(scene)
    # a bounded result is not named exact- (a pixel reaching the horizon is truncated)
    assert ref.method == (method if ref.exact else method.replace("exact-", "bounded-"))
    mean, se = brute_force(scene)
    assert np.all(np.abs(ref.image - mean) <= ref.bound + 6 * se + 1e-12)
    assert ref.exact == (method != "sobol-estimate" and ref.max_bound == 0)


def test_horizon_rows_carry_a_bound_and_the_rest_is_exact():
    ref = reference(tiny("checker-pinhole", 12, 8))
    assert not ref.exact
    rows_with_bound = np.flatnonzero(ref.bound.max(axis=1) > 0)
    assert len(rows_with_bound) >= 1 and np.all(ref.bound[rows_with_bound.max() + 1:] == 0)
    assert ref.bound.max() <= 1e-3


def one_check_board_and_its_rectangle(**camera):
    """A finite board whose checks all share one value is a rectangle: two exact routes
    overlap (the board still goes through cell clipping and its edge limits)."""
    board = data_of("checker-front")
    board["camera"].update({"resolution": [12, 8], **camera})
    board["world"].update({"origin": [0.05, -0.02, -2.0], "check_size_m": 0.17,
                           "half_extent_m": 0.3, "values": [0.2, 0.2], "background": 0.1})
    rect = data_of("rect-focus")
    rect["camera"] = copy.deepcopy(board["camera"])
    rect["world"] = {"kind": "rectangles", "background": 0.1, "rectangles": [
        {"center": [0.05, -0.02, -2.0], "half_u": [0.3, 0.0, 0.0], "half_v": [0.0, 0.3, 0.0],
         "value": 0.2}]}
    return scene_from_dict(board), scene_from_dict(rect)


def test_checkerboard_and_rectangle_routes_agree_to_1e12():
    board, rect = one_check_board_and_its_rectangle()
    a, b = reference(board), reference(rect)
    assert a.method == "exact-checkerboard" and b.method == "exact-rectangles"
    assert np.max(np.abs(a.image - b.image)) < 1e-12
    assert np.ptp(a.image) > 0.05                     # the board is in view


def test_square_lens_of_radius_zero_equals_the_pinhole_route():
    lens = reference(tiny("rect-focus", 12, 8, aperture="square"))
    data = data_of("rect-focus")
    data["camera"].update({"resolution": [12, 8], "f_number": 0.0})
    pin = reference(scene_from_dict(data))
    tiny_lens = copy.deepcopy(data)
    tiny_lens["camera"].pop("f_number")
    tiny_lens["camera"].update({"aperture_radius_mm": 1e-12, "aperture": "square"})
    almost = reference(scene_from_dict(tiny_lens))
    assert np.max(np.abs(pin.image - almost.image)) < 1e-12
    assert np.max(np.abs(pin.image - lens.image)) > 1e-4      # the real lens does blur


def test_moving_route_at_zero_speed_equals_the_static_route():
    data = data_of("motion")
    data["camera"]["resolution"] = [12, 8]
    for r in data["world"]["rectangles"]:
        r["velocity"] = [1e-13, 0.0, 0.0]
    moving = reference(scene_from_dict(data))
    assert moving.method == "exact-moving-rectangles"
    for r in data["world"]["rectangles"]:
        r["velocity"] = [0.0, 0.0, 0.0]
    static = reference(scene_from_dict(data))
    assert static.method == "exact-rectangles"
    assert np.max(np.abs(moving.image - static.image)) < 1e-9


def test_depth_motion_and_tilted_rectangles_fall_back_to_a_bounded_estimate():
    data = data_of("motion")
    data["camera"]["resolution"] = [6, 4]
    data["world"]["rectangles"][0]["velocity"] = [0.2, 0.0, 0.3]
    ref = reference(scene_from_dict(data), estimate_spp=64, scrambles=4)
    assert ref.method == "sobol-estimate" and not ref.exact and ref.max_bound > 0


@pytest.mark.parametrize("name, extent", [("checker-tilted", None), ("checker-front", 0.7),
                                          ("checker-pinhole", None), ("checker-pinhole", 3.0),
                                          ("nonsquare", None)])
def test_compiled_check_sums_equal_the_numpy_reference(name, extent):
    """The row-by-row kernel (`_checks_kernel`) against `_sum_checks`, which clips every
    check of the footprint's bounding box."""
    from raytrace.camera import ThinLensCamera
    from raytrace.exact._checkerboard import checkerboard_pinhole

    data = data_of(name)
    data["camera"].update({"resolution": [12, 8]})
    data["camera"].pop("f_number", None)
    data["camera"].pop("aperture_radius_mm", None)
    if extent is not None:
        data["world"]["half_extent_m"] = extent
    scene = scene_from_dict(data)
    camera = ThinLensCamera(scene.camera)
    budget = 300_000
    a = checkerboard_pinhole(camera, scene.world, budget, compiled=True)
    b = checkerboard_pinhole(camera, scene.world, budget, compiled=False)
    exact = (a.bound == 0) & (b.bound == 0)
    assert exact.sum() >= 0.75 * exact.size
    assert np.max(np.abs(a.image - b.image)[exact]) <= 1e-12
    # at the horizon the two budgets may truncate at different depths: both hold
    assert np.all(np.abs(a.image - b.image) <= a.bound + b.bound + 1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("resolution", [(48, 32), (384, 256), (96, 160)])
def test_the_horizon_bound_stays_small_at_any_resolution(resolution):
    """Issue 14: the horizon band's bound was 0.0043 at 48 x 32, 0.135 at 256 x 256 and
    0.445 at 384 x 256 (a fixed pair budget); per-pixel truncation keeps it under 1e-3."""
    ref = reference(tiny("checker-pinhole", *resolution))
    assert 0 < ref.max_bound <= 1e-3 and ref.confidence is None
    rows = np.flatnonzero(ref.bound.max(axis=1) > 0)
    assert len(rows) <= 3                          # only the rows at the horizon
