"""The compiled pixel kernel against the numpy reference path."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import samplers
from raytrace import builtin_scenes, load_scene, render
from raytrace.engine import blocks
from raytrace.engine.choice import NUMBA_MIN_RAYS, choose_engine
from raytrace.engine.plan import compiled_forms, draw_groups
from raytrace import camera_samples, sample_groups
from raytrace.scene import scene_from_dict
from raytrace.worlds import MeshWorld, checkerboard_mesh

PEERS = ["benchmarks/peer_scenes/checker-horizon.toml", "benchmarks/peer_scenes/rect-lens.toml"]


def small(scene):
    import dataclasses
    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(24, 16)))


@given(x=st.integers(0, 2**32 - 1), seed=st.integers(0, 2**32 - 1))
def test_kernel_owen_scramble_is_the_numpy_one(x, seed):
    expected = samplers.nested_uniform_scramble(np.array([x], dtype=np.uint32), np.uint32(seed))[0]
    from samplers.kernels import owen_coordinate

    got = owen_coordinate(np.uint64(x), np.uint64(seed))
    assert got == min(float(expected) / 2**32, np.nextafter(1.0, 0.0))


def test_quarter_wave_sin_and_cos_are_within_one_ulp_of_libm():
    x = np.linspace(-np.pi / 4, np.pi / 4, 200_001)
    sin = np.array([blocks._sin_quarter(v) for v in x[::97]])
    cos = np.array([blocks._cos_quarter(v) for v in x[::97]])
    ref_sin, ref_cos = np.sin(x[::97]), np.cos(x[::97])
    assert np.all(np.abs(sin - ref_sin) <= np.spacing(np.abs(ref_sin)) + 1e-300)
    assert np.all(np.abs(cos - ref_cos) <= np.spacing(ref_cos))


@pytest.mark.parametrize("name", builtin_scenes() + PEERS)
@pytest.mark.parametrize("sampler,strategy", [("uniform", "shuffled"), ("jittered", "shuffled"),
                                              ("jittered", "identity"), ("multijitter", "shuffled"),
                                              ("sobol-owen", "joint"), ("sobol-owen", "shuffled"),
                                              ("sobol-owen", "identity"), ("grid4d", "joint"),
                                              ("pmj02", "shuffled")])
def test_numba_and_numpy_engines_agree_to_1e12(name, sampler, strategy):
    scene = small(load_scene(name))
    a = render(scene, sampler, 16, strategy=strategy, rng=5, engine="numba")
    b = render(scene, sampler, 16, strategy=strategy, rng=5, engine="numpy")
    assert np.max(np.abs(a - b)) <= 1e-12


@pytest.mark.parametrize("name", ["checker-pinhole", "checker-tilted", "rect-focus", "rect-defocus",
                                  "motion", PEERS[0], PEERS[1]])
@pytest.mark.parametrize("spp", [1, 7, 16, 129, 289])
def test_engines_give_the_same_bytes_where_the_arithmetic_is_the_same(name, spp):
    """The kernel's pixel mean is numpy's pairwise summation: with the same samples
    and the same operations the images are identical, not merely close (the
    concentric map's sin and cos polynomials may still move a last bit)."""
    scene = small(load_scene(name))
    a = render(scene, "jittered", spp, rng=9, engine="numba")
    b = render(scene, "jittered", spp, rng=9, engine="numpy")
    assert np.max(np.abs(a - b)) <= 1e-12
    if scene.camera.aperture_radius_mm == 0 or scene.camera.disk_map != "concentric":
        assert a.tobytes() == b.tobytes()


@given(values=st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=700),
       pad=st.integers(0, 9))
def test_pairwise_sum_is_numpys_row_sum(values, pad):
    row = np.asarray(values)
    flat = np.concatenate([np.full(pad, 7.0), row])
    assert blocks.pairwise_sum(flat, pad, len(row)) == row.reshape(1, -1).sum(axis=1)[0]


@pytest.mark.parametrize("aperture,disk_map", [("disk", "polar"), ("square", "concentric")])
def test_other_apertures_agree(aperture, disk_map):
    import dataclasses
    scene = small(load_scene(PEERS[1]))
    scene = dataclasses.replace(scene, camera=dataclasses.replace(
        scene.camera, aperture=aperture, disk_map=disk_map))
    a = render(scene, "jittered", 9, rng=1, engine="numba")
    assert np.max(np.abs(a - render(scene, "jittered", 9, rng=1, engine="numpy"))) <= 1e-12


# per-pixel samplers padded by groups; the screen samplers' forms draw every dimension
# at once from the image's seed (tests/samplers/test_zsobol.py checks them)
COMPILED = [name for name in samplers.names()
            if samplers.info(name).compiled is not None and not samplers.info(name).screen]


@pytest.mark.parametrize("name", ["motion", "rect-defocus", "checker-horizon"])
@pytest.mark.parametrize("sampler", COMPILED)
def test_compiled_forms_rebuild_exactly_the_samples_of_stratified_groups(name, sampler):
    """The compiled path draws through each group's `CompiledForm` (`draw_groups`): the
    same numbers as samplers.stratified_groups, in the same order, give the same samples."""
    scene = load_scene(PEERS[0]) if name == "checker-horizon" else load_scene(name)
    groups, count = sample_groups(scene), 5
    for spp in [spp for spp in (1, 7, 12, 25, 64) if samplers.info(sampler).accepts(spp)]:
        expected = camera_samples(scene, sampler, spp, "shuffled", np.random.default_rng(3), count)
        forms = compiled_forms(samplers.resolve(sampler), "shuffled", groups)
        drawn = draw_groups(groups, forms, spp, "shuffled", np.random.default_rng(3), count)
        rebuilt = []
        for form, dim, (draws, order) in zip(forms, groups, drawn):
            points = form.build(draws, spp, dim)
            rebuilt.append(points if order is None else np.take_along_axis(points, order[..., None], axis=1))
        assert np.array_equal(np.concatenate(rebuilt, axis=-1), expected), spp


def test_rays_parallel_to_the_plane_see_the_background():
    """x / 0 in the kernel is inf or nan as in numpy (error_model='numpy'), never an
    exception: a plane through the lens centre is hit by no ray at t > 0."""
    scene = scene_from_dict({"camera": {"look_from": [0, 0, 0], "look_at": [0, 0, -1],
                                        "focal_length_mm": 35, "film_window_mm": [-18, -12, 18, 12],
                                        "resolution": [48, 32], "focus_distance_m": "inf"},
                             "world": {"kind": "checkerboard", "origin": [0, 0, 0],
                                       "normal": [1, 0, 0], "axis": [0, 1, 0], "check_size_m": 0.5,
                                       "values": [1, 0], "background": 0.25}})
    image = render(scene, "jittered", 4, rng=0, engine="numba")
    assert np.array_equal(image, np.full((32, 48), 0.25))
    assert np.array_equal(image, render(scene, "jittered", 4, rng=0, engine="numpy"))


@pytest.mark.slow
def test_engine_choice(monkeypatch):
    import raytrace.engine.choice as compiled

    world = load_scene("checker-front").world
    monkeypatch.setattr(compiled, "kernels_loaded", lambda: False)
    monkeypatch.setattr(compiled, "_numpy_rays", [0])
    assert choose_engine("auto", world, NUMBA_MIN_RAYS) == "numba"
    assert choose_engine("auto", world, NUMBA_MIN_RAYS - 1) == "numpy"
    # a process's renders add up: the next one that reaches the threshold is compiled
    assert choose_engine("auto", world, 1) == "numba"
    monkeypatch.setattr(compiled, "_numpy_rays", [0])
    for _ in range(7):
        assert choose_engine("auto", world, NUMBA_MIN_RAYS // 8) == "numpy"
    assert choose_engine("auto", world, NUMBA_MIN_RAYS // 8) == "numba"
    monkeypatch.setattr(compiled, "kernels_loaded", lambda: True)
    assert choose_engine("auto", world, 100) == "numba"
    with pytest.raises(ValueError, match="engine must be one of"):
        choose_engine("fast", world, 10)
    mesh = MeshWorld(*checkerboard_mesh(load_scene(PEERS[0]).world))
    assert choose_engine("auto", mesh, 10**9) == "numpy"
    with pytest.raises(ValueError, match="mesh world uses numpy"):
        choose_engine("numba", mesh, 10)


def test_kernels_loaded_tells_a_fresh_process_from_a_warm_one():
    import subprocess
    import sys

    script = ("from raytrace.engine.choice import kernels_loaded\n"
              "from raytrace import render, load_scene\n"
              "print(kernels_loaded())\n"
              "render('checker-front', 'jittered', 1, engine='numba', rng=0)\n"
              "print(kernels_loaded())\n")
    out = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, text=True)
    assert out.stdout.split() == ["False", "True"]


def test_uniform_groups_are_never_permuted():
    """Permuting independent uniform points changes nothing in distribution, so
    stratified_groups skips it (and the kernel's draws rely on that)."""
    a = samplers.stratified_groups(16, (2, 2, 1), sampler="uniform", rng=9, batch=3)
    b = samplers.stratified_groups(16, (2, 2, 1), sampler="uniform", rng=9, batch=3, pairing="identity")
    assert np.array_equal(a, b)
    c = samplers.stratified_groups(16, (2, 2), sampler="jittered", rng=9, batch=3)
    d = samplers.stratified_groups(16, (2, 2), sampler="jittered", rng=9, batch=3, pairing="identity")
    assert not np.array_equal(c, d)
