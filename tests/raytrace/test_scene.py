"""Scene files: every field parsed, every mistake named."""

import copy
import math
import tomllib

import pytest

import raytrace
from raytrace.scene import SCENE_DIR, scene_from_dict

BASE = tomllib.loads((SCENE_DIR / "rect-focus.toml").read_text())
CHECKER = tomllib.loads((SCENE_DIR / "checker-front.toml").read_text())


def edited(base, path, value=KeyError):
    data = copy.deepcopy(base)
    *parents, last = path
    node = data
    for key in parents:
        node = node[key]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return data


def test_every_builtin_scene_loads():
    names = raytrace.builtin_scenes()
    assert {"checker-pinhole", "checker-front", "checker-tilted", "rect-focus", "rect-defocus",
            "rect-disk", "motion", "stereo-left", "stereo-right", "nonsquare"} <= set(names)
    for name in names:
        assert raytrace.load_scene(name).name == name


def test_thin_lens_law_and_f_number():
    cam = raytrace.load_scene("rect-focus").camera
    assert cam.film_distance_mm == pytest.approx(50 * 2000 / (2000 - 50))
    assert cam.aperture_radius_mm == pytest.approx(50 / (2 * 8))
    inf = scene_from_dict(edited(BASE, ["camera", "focus_distance_m"], "inf")).camera
    assert inf.film_distance_mm == 50.0 and math.isinf(inf.focus_distance_m)
    d1 = edited(edited(BASE, ["camera", "focus_distance_m"]), ["camera", "film_distance_mm"], 52.0)
    assert scene_from_dict(d1).camera.focus_distance_m == pytest.approx(50 * 52 / 2 / 1000)


@pytest.mark.parametrize("path", [["camera", "look_from"], ["camera", "look_at"],
                                  ["camera", "focal_length_mm"], ["camera", "film_window_mm"],
                                  ["camera", "resolution"], ["camera"], ["world"],
                                  ["world", "kind"], ["world", "rectangles"]])
def test_missing_required_key_is_named(path):
    with pytest.raises(ValueError, match=rf"{'.'.join(path)} is required"):
        scene_from_dict(edited(BASE, path))


@pytest.mark.parametrize("key", ["origin", "normal", "axis", "check_size_m", "values"])
def test_missing_checkerboard_key_is_named(key):
    with pytest.raises(ValueError, match=rf"world.{key} is required"):
        scene_from_dict(edited(CHECKER, ["world", key]))


def test_missing_focus_says_what_to_give():
    with pytest.raises(ValueError, match="focus_distance_m or camera.film_distance_mm is required"):
        scene_from_dict(edited(BASE, ["camera", "focus_distance_m"]))


@pytest.mark.parametrize("path, value, message", [
    (["camera", "focus_distance_m"], 0.05, "must exceed the focal length 0.05 m"),
    (["camera", "focus_distance_m"], 0.01, "must exceed the focal length"),
    (["camera", "f_number"], -2.0, r"camera.f_number must be >= 0.0, got -2.0"),
    (["camera", "film_window_mm"], [0.0, 0.0, 0.0, 10.0], "xmax > xmin"),
    (["camera", "focal_length_mm"], float("nan"), "camera.focal_length_mm must be a finite number"),
    (["camera", "focal_length_mm"], "fifty", "camera.focal_length_mm must be a number"),
    (["camera", "resolution"], [48, 0], "positive integers"),
    (["camera", "aperture"], "hexagon", r"camera.aperture must be one of \['disk', 'square'\]"),
    (["camera", "focal_lenght_mm"], 50.0, "camera.focal_lenght_mm: unknown key"),
    (["world", "rectangles"], [{"center": [0, 0, -1], "half_u": [1, 0, 0],
                                "half_v": [1, 1, 0], "value": 1.0}], "must be orthogonal"),
    (["world", "kind"], "spheres", "world.kind must be one of"),
    (["colour"], "red", "colour: unknown key"),
])
def test_bad_values_are_named(path, value, message):
    with pytest.raises(ValueError, match=message):
        scene_from_dict(edited(BASE, path, value))


def test_negative_aperture_radius_and_both_apertures():
    data = edited(BASE, ["camera", "f_number"])
    with pytest.raises(ValueError, match="aperture_radius_mm must be >= 0.0"):
        scene_from_dict(edited(data, ["camera", "aperture_radius_mm"], -1.0))
    with pytest.raises(ValueError, match="not both"):
        scene_from_dict(edited(BASE, ["camera", "aperture_radius_mm"], 1.0))


def test_film_nearer_than_focal_length_is_refused(tmp_path):
    data = edited(edited(BASE, ["camera", "focus_distance_m"]), ["camera", "film_distance_mm"], 40.0)
    with pytest.raises(ValueError, match="film_distance_mm must be >= focal_length_mm"):
        scene_from_dict(data)


def test_files_and_unknown_names(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text((SCENE_DIR / "motion.toml").read_text())
    assert raytrace.load_scene(str(path)).world.moving
    with pytest.raises(ValueError, match="unknown scene 'nope'"):
        raytrace.load_scene("nope")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [")
    with pytest.raises(ValueError, match="not valid TOML"):
        raytrace.load_scene(str(bad))


@pytest.mark.parametrize("wrong, right", [("focal_lenght_mm", "focal_length_mm"),
                                          ("film_windw_mm", "film_window_mm"),
                                          ("resolutions", "resolution")])
def test_a_misspelled_required_key_is_named_with_the_right_one(wrong, right):
    """It was reported as the missing key, which sends the user looking for the wrong
    mistake."""
    data = edited(BASE, ["camera", right])
    data["camera"][wrong] = BASE["camera"][right]
    with pytest.raises(ValueError, match=f"camera.{wrong}: unknown key; did you mean {right}"):
        scene_from_dict(data)


def test_an_unknown_optional_key_offers_the_closest_valid_one():
    with pytest.raises(ValueError, match="camera.shuter: unknown key; did you mean shutter"):
        scene_from_dict(edited(BASE, ["camera", "shuter"], [0.0, 1.0]))
