"""The renderer: strategies, seeding, bounded chunks, and the mesh world."""

import tomllib

import numpy as np
import pytest

import raytrace
from raytrace import MeshWorld, checkerboard_mesh, rectangles_mesh, render, scene_from_dict
from raytrace.scene import SCENE_DIR


def small(name, columns=12, rows=8, world=None):
    data = tomllib.loads((SCENE_DIR / f"{name}.toml").read_text())
    data["camera"]["resolution"] = [columns, rows]
    if world:
        data["world"].update(world)
    return scene_from_dict(data)


def test_same_seed_same_image_and_shape():
    scene = small("rect-defocus")
    a = render(scene, "jittered", 8, rng=3)
    assert a.shape == (8, 12) and a.dtype == np.float64
    assert np.array_equal(a, render(scene, "jittered", 8, rng=3))
    assert not np.array_equal(a, render(scene, "jittered", 8, rng=4))


def test_sample_groups_follow_what_the_scene_uses():
    assert raytrace.sample_groups(small("checker-front")) == (2,)
    assert raytrace.sample_groups(small("rect-defocus")) == (2, 2)
    assert raytrace.sample_groups(small("motion")) == (2, 1)


def test_strategies_and_their_errors():
    scene = small("rect-defocus")
    for strategy in raytrace.STRATEGIES:
        assert render(scene, "jittered", 16, strategy=strategy, rng=0).shape == (8, 12)
    assert render(scene, "grid4d", 16, strategy="joint", rng=0).shape == (8, 12)
    with pytest.raises(ValueError, match="dim must be one of 2 for sampler 'multijitter'"):
        render(scene, "multijitter", 16, strategy="joint")
    with pytest.raises(ValueError, match="strategy must be one of"):
        render(scene, "jittered", 16, strategy="random")
    with pytest.raises(ValueError, match="spp must be an integer >= 1, got 0"):
        render(scene, "jittered", 0)
    with pytest.raises(ValueError, match="unknown sampler"):
        render(scene, "bogus", 4)


def test_identity_pairing_correlates_pixel_and_lens_errors():
    """The lecture's artefact: cell k of the pixel meets cell k of the lens, so the
    identity-paired estimate stops converging (measured on rect-defocus, 48 x 32:
    RMSE 0.0119 at 16 spp and 0.0104 at 256, against 0.0086 and 0.0018 shuffled)."""
    scene = small("rect-defocus", 24, 16)
    ref = raytrace.reference(scene).image
    def rmse(strategy):
        errs = [render(scene, "jittered", 256, strategy=strategy, rng=s) - ref for s in range(4)]
        return float(np.sqrt(np.mean(np.square(errs))))
    assert rmse("identity") > 2.5 * rmse("shuffled")


def test_chunk_size_bounds_memory_without_changing_the_estimate_law():
    scene = small("checker-front")
    tiny_chunks = render(scene, "jittered", 16, rng=1, chunk_rays=64)
    assert tiny_chunks.shape == (8, 12)
    ref = raytrace.reference(scene).image
    assert np.sqrt(np.mean((tiny_chunks - ref) ** 2)) < 0.1


def test_mesh_world_agrees_with_the_analytic_checkerboard():
    scene = small("checker-tilted", world={"half_extent_m": 0.9})
    mesh, values = checkerboard_mesh(scene.world)
    world = MeshWorld(mesh, values, scene.world.background)
    a = render(scene, "jittered", 4, rng=2)
    b = render(scene, "jittered", 4, rng=2, world=world)
    assert np.max(np.abs(a - b)) <= 1e-12
    assert np.ptp(a) > 0.5


def test_mesh_world_agrees_with_the_analytic_rectangles():
    scene = small("rect-defocus")
    mesh, values = rectangles_mesh(scene.world)
    a = render(scene, "jittered", 4, rng=5)
    b = render(scene, "jittered", 4, rng=5, world=MeshWorld(mesh, values, scene.world.background))
    assert np.max(np.abs(a - b)) <= 1e-12


def test_mesh_world_validates_face_values():
    mesh, values = rectangles_mesh(small("rect-focus").world)
    with pytest.raises(ValueError, match="one value per face"):
        MeshWorld(mesh, values[:-1])
