"""The Mitsuba comparison's own code, without Mitsuba: the scene translation and the
scoring and report of benchmarks/peers.py."""

import dataclasses
import importlib.util
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from raytrace import load_scene
from raytrace.worlds import shade_checkerboard

BENCH = Path(__file__).parents[2] / "benchmarks"
SCENES = BENCH / "peer_scenes"


def load_bench(name):
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


load_bench("_path")            # what the benchmarks import first
adapter = load_bench("mitsuba_adapter")


@pytest.mark.parametrize("name,focus,radius", [("checker-horizon", math.sqrt(17), 0.05),
                                               ("rect-lens", 4.0, 0.1)])
def test_sensor_has_the_issue_camera(name, focus, radius):
    scene = load_scene(SCENES / f"{name}.toml")
    sensor = adapter.sensor_dict(scene, "multijitter", 64)
    assert sensor["type"] == "thinlens" and sensor["fov_axis"] == "x"
    assert sensor["fov"] == pytest.approx(60.0, abs=1e-9)
    assert sensor["aperture_radius"] == pytest.approx(radius)
    assert sensor["focus_distance"] == pytest.approx(focus, rel=1e-12)
    assert sensor["film"]["width"] == sensor["film"]["height"] == 256
    assert sensor["film"]["rfilter"] == {"type": "box"}
    assert sensor["sampler"] == {"type": "multijitter", "sample_count": 64}
    look_at = sensor["to_world"]
    assert look_at[0] == "look_at" and look_at[1] == tuple(scene.camera.look_from)


def test_rectangles_map_onto_samplab_rectangles_facing_the_camera():
    scene = load_scene(SCENES / "rect-lens.toml")
    shapes = adapter.world_dict(scene)
    assert len(shapes) == 3
    for rect, shape in zip(scene.world.rectangles, shapes.values()):
        m = shape["to_world"]
        corners = {tuple(np.round(m[:3, :3] @ [s, t, 0] + m[:3, 3], 12))
                   for s in (-1, 1) for t in (-1, 1)}
        expected = {tuple(np.round(rect.center + s * rect.half_u + t * rect.half_v, 12))
                    for s in (-1, 1) for t in (-1, 1)}
        assert corners == expected
        normal = m[:3, 2]
        assert np.linalg.norm(normal) == pytest.approx(1.0)
        assert normal @ (np.asarray(scene.camera.look_from) - rect.center) > 0
        assert shape["emitter"] == {"type": "area", "radiance": rect.value}


def test_checkerboard_texture_reproduces_samplab_checks():
    """Mitsuba's rule (uv = (local + 1) / 2 scaled by to_uv; color0 where both
    fractional parts are on the same side of 0.5) at random points of the plane gives
    samplab's check values."""
    scene = load_scene(SCENES / "checker-horizon.toml")
    shape = adapter.world_dict(scene)["checkerboard"]
    m, texture = shape["to_world"], shape["emitter"]["radiance"]
    scale = texture["to_uv"][1]
    rng = np.random.default_rng(0)
    points = np.column_stack([rng.uniform(-40, 40, 5000), np.zeros(5000), rng.uniform(-40, 40, 5000)])
    local = np.linalg.solve(m[:3, :3], (points - m[:3, 3]).T)
    assert np.allclose(local[2], 0.0)
    uv = scale * (local[:2] + 1.0) / 2.0
    frac = uv - np.floor(uv)
    mitsuba = np.where((frac[0] < 0.5) == (frac[1] < 0.5), texture["color0"], texture["color1"])
    # samplab: rays straight down onto the same points
    origins = (points + [0.0, 1.0, 0.0]).T
    directions = np.tile([[0.0], [-1.0], [0.0]], (1, len(points)))
    ours = shade_checkerboard(scene.world, origins, directions)
    assert np.array_equal(mitsuba, ours)
    assert m[:3, 0] @ [1, 0, 0] == pytest.approx(scene.world.half_extent_m)


def test_refuses_what_mitsuba_cannot_show():
    base = load_scene(SCENES / "rect-lens.toml")
    cam = base.camera
    cases = [
        (dataclasses.replace(base, camera=dataclasses.replace(cam, film_window_mm=(-20.0, -29.0, 38.0, 29.0))), "centred"),
        (dataclasses.replace(base, camera=dataclasses.replace(cam, resolution=(256, 128))), "square pixels"),
        (dataclasses.replace(base, camera=dataclasses.replace(cam, aperture="square")), "round"),
        (dataclasses.replace(base, world=dataclasses.replace(base.world, background=0.5)), "background"),
    ]
    for scene, message in cases:
        with pytest.raises(ValueError, match=message):
            adapter.scene_dict(scene)
    board = load_scene(SCENES / "checker-horizon.toml")
    with pytest.raises(ValueError, match="finite"):
        adapter.world_dict(dataclasses.replace(board, world=dataclasses.replace(board.world, half_extent_m=math.inf)))
    with pytest.raises(ValueError, match="whole number of checks"):
        adapter.world_dict(dataclasses.replace(board, world=dataclasses.replace(board.world, half_extent_m=100.3)))
    with pytest.raises(ValueError, match="sampler must be one of"):
        adapter.scene_dict(base, "sobol")
    moving = load_scene("motion")
    with pytest.raises(ValueError, match="static"):
        adapter.scene_dict(moving)


def test_score_against_a_known_error():
    peers = load_bench("peers")
    reference = np.zeros((4, 4))
    images = [np.full((4, 4), 0.1), np.full((4, 4), -0.3)]
    result = peers.score(images, reference)
    assert result["rmse"] == pytest.approx(0.2) and result["bias"] == pytest.approx(-0.1)
    assert result["max_error"] == pytest.approx(0.3) and result["rmse_se"] == pytest.approx(0.1)


def test_samplab_only_run_writes_report_json_and_chart(tmp_path):
    peers = load_bench("peers")
    result = peers.run(str(tmp_path), quick=True, with_mitsuba=False, resolution=(16, 16), trials=2)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["peers.json", "peers.md", "peers.png"]
    saved = json.loads((tmp_path / "peers.json").read_text())
    assert [s["name"] for s in saved["scenes"]] == ["checker-horizon", "rect-lens"]
    rows = result["scenes"][0]["rows"]
    assert len([r for r in rows if r["spp_used"] == 16]) == len(peers.SAMPLAB_SAMPLERS)
    assert {r["sampler"] for r in rows} >= {"uniform", "jittered", "sobol-owen (joint)", "oa (joint)"}
    # uniform has the largest error of samplab's samplers on both scenes, at each count
    for scene in result["scenes"]:
        for spp in (16, 25):
            by = {r["sampler"]: r["rmse"] for r in scene["rows"] if r["spp_used"] == spp}
            assert max(by, key=by.get) == "uniform"
    text = (tmp_path / "peers.md").read_text()
    assert "| samplab |" in text and "Lowest RMSE of each program" in text


def test_like_for_like_pairs_and_best_rows_never_mix_counts():
    """Every speed pair is one method in both programs, and a program's best at a count
    comes only from renders that used that count (ldsampler's 32 for 25 is left out)."""
    peers = load_bench("peers")
    same_method = {"uniform": "independent", "jittered": "stratified",
                   "multijitter": "multijitter", "oa": "orthogonal"}
    assert all(same_method[ours] == theirs for ours, _, theirs in peers.PAIRS)
    rows = [{"program": "mitsuba", "variant": "llvm_ad_mono", "sampler": "ldsampler",
             "spp_used": 32, "rmse": 0.001},
            {"program": "mitsuba", "variant": "llvm_ad_mono", "sampler": "orthogonal",
             "spp_used": 25, "rmse": 0.005},
            {"program": "samplab", "variant": "numba", "sampler": "oa (joint)",
             "spp_used": 25, "rmse": 0.004}]
    best = peers.best_rows(rows, (25,))
    assert best[(25, "mitsuba")]["sampler"] == "orthogonal"
    assert best[(25, "samplab")]["sampler"] == "oa (joint)"
