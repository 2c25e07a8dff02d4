"""samplab scenes, render and reference, run as a user runs them."""

import json

import numpy as np
import pytest

import raytrace
from samplab_runner import samplab as run


def test_scenes_lists_the_builtins():
    out = run("scenes")
    assert [line.split()[0] for line in out.stdout.splitlines()] == raytrace.builtin_scenes()


@pytest.mark.slow
def test_scenes_show_prints_a_builtin_scene_file_ready_to_save(tmp_path):
    """Issue 36: a wheel user had no way to get a built-in scene's file to edit."""
    from raytrace.scene import SCENE_DIR

    for name in ("checker-front", "rect-defocus"):
        out = run("scenes", "--show", name)
        assert out.returncode == 0 and out.stdout == (SCENE_DIR / f"{name}.toml").read_text()
        saved = tmp_path / f"mine-{name}.toml"
        saved.write_text(out.stdout)
        mine, builtin = raytrace.load_scene(saved), raytrace.load_scene(name)
        assert mine.name == name and mine.camera == builtin.camera
        assert np.array_equal(raytrace.render(mine, "jittered", 1, rng=0),
                              raytrace.render(builtin, "jittered", 1, rng=0))
    out = run("scenes", "--show", "checker-frnt")
    assert out.returncode == 2 and out.stdout == "" and len(out.stderr.splitlines()) == 1
    assert "--show 'checker-frnt': not a built-in scene; did you mean checker-front?" in out.stderr


def test_render_npy_equals_the_api_and_png_is_written(tmp_path):
    out = run("render", "--scene", "motion", "--spp", "4", "--seed", "7", "-o", str(tmp_path / "m.npy"))
    assert out.returncode == 0, out.stderr
    assert np.array_equal(np.load(tmp_path / "m.npy"), raytrace.render("motion", "jittered", 4, rng=7))
    out = run("render", "--scene", "checker-front", "--spp", "1", "-o", str(tmp_path / "c.png"))
    assert out.returncode == 0 and (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png", "m.npy"]


def test_reference_prints_one_json_line(tmp_path):
    out = run("reference", "--scene", "rect-focus", "-o", str(tmp_path / "r.npy"),
              "--bound", str(tmp_path / "b.npy"))
    assert out.returncode == 0, out.stderr
    line = json.loads(out.stdout)
    assert line["exact"] is True and line["bound"] == 0.0 and line["seconds"] >= 0
    assert np.array_equal(np.load(tmp_path / "r.npy"), raytrace.reference("rect-focus").image)


@pytest.mark.parametrize("args, message", [
    (["render", "--scene", "nope"], "unknown scene 'nope'"),
    (["render", "--scene", "motion", "--spp", "0"], "spp must be an integer >= 1"),
    (["render", "--scene", "motion", "--samplers", "bogus"], "unknown sampler 'bogus'"),
    (["reference", "--scene", "nope"], "unknown scene"),
])
def test_errors_are_one_line_and_write_nothing(tmp_path, args, message):
    out = run(*args, "-o", str(tmp_path / "x.npy"))
    assert out.returncode == 2 and message in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_render_resolution_and_engine_flags(tmp_path):
    # checker-front with jittered: kernels `samplab demo` compiles too (tests/house/
    # test_setup_commands.py runs this test in a fresh clone, then the demo)
    out = run("render", "--scene", "checker-front", "--resolution", "12x8", "--spp", "4",
              "--engine", "numba", "-o", str(tmp_path / "r.npy"))
    assert out.returncode == 0, out.stderr
    image = np.load(tmp_path / "r.npy")
    import dataclasses
    scene = raytrace.load_scene("checker-front")
    scene = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(12, 8)))
    assert np.array_equal(image, raytrace.render(scene, "jittered", 4, rng=0, engine="numba"))
    for bad in ("12", "0x4", "axb"):
        out = run("render", "--scene", "checker-front", "--resolution", bad, "-o", str(tmp_path / "x.npy"))
        assert out.returncode == 2 and out.stderr.count("\n") == 1 and "--resolution" in out.stderr
    assert not (tmp_path / "x.npy").exists()


@pytest.mark.slow
def test_reference_takes_a_resolution_and_says_what_its_bound_is(tmp_path):
    out = run("reference", "--scene", "checker-pinhole", "--resolution", "24x16",
              "-o", str(tmp_path / "r.npy"), "--bound", str(tmp_path / "b.npy"))
    assert out.returncode == 0, out.stderr
    line = json.loads(out.stdout)
    assert line["bound_kind"] == "deterministic" and line["confidence"] is None
    assert 0 < line["bound"] <= 1e-3 and line["method"] == "bounded-checkerboard"
    assert np.load(tmp_path / "r.npy").shape == (16, 24)
    out = run("reference", "--scene", "slivers", "--resolution", "6x4", "-o", str(tmp_path / "s.npy"))
    line = json.loads(out.stdout)
    assert (line["bound_kind"], line["confidence"]) in (("statistical", 0.999), ("exact", None))
