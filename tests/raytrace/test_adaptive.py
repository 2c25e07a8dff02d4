"""Four-corner subdivision and variance-driven allocation under a ray budget."""

import numpy as np
import pytest
from scipy import stats

from analysis.table import error_table
from raytrace import scene_from_dict
from raytrace.adaptive import four_corners, neyman_allocation, variance_adaptive


def half_covered_scene():
    """2 x 2 pixels seeing world x in [-1, 1] at 1 m; a rectangle covers x >= 0.6."""
    return scene_from_dict({
        "camera": {"look_from": [0.0, 0.0, 0.0], "look_at": [0.0, 0.0, -1.0],
                   "focal_length_mm": 10.0, "film_window_mm": [-10.0, -10.0, 10.0, 10.0],
                   "resolution": [2, 2], "focus_distance_m": "inf"},
        "world": {"kind": "rectangles", "background": 0.0, "rectangles": [
            {"center": [1.3, 0.0, -1.0], "half_u": [0.7, 0.0, 0.0], "half_v": [0.0, 2.0, 0.0],
             "value": 1.0}]}})


def test_subdivision_by_hand():
    """Corners at x = -1, 0, 1 read 0, 0, 1: the right pixels split. Depth 1: children
    [0, .5] (corners 0, 0) and [.5, 1] (0, 1) -> pixel (0 + 0.5) / 2 = 0.25, with
    9 + 9 = 18 rays. Depth 2: [.5, .75] reads (0, 1) -> 0.5, [.75, 1] (1, 1) -> 1, so
    the pixel is (0 + (0.5 + 1) / 2) / 2 = 0.375. The exact value is 0.4."""
    scene = half_covered_scene()
    one = four_corners(scene, 10, threshold=0.1, max_depth=1)
    assert np.allclose(one.image, [[0.0, 0.25], [0.0, 0.25]])
    assert one.rays == 18 and one.per_pixel.tolist() == [[0, 1], [0, 1]]
    two = four_corners(scene, 20, threshold=0.1, max_depth=2)
    assert np.allclose(two.image, [[0.0, 0.375], [0.0, 0.375]])


@pytest.mark.parametrize("budget", [3, 5, 8, 16])
def test_budgets_are_respected(budget):
    fc = four_corners("checker-front", budget)
    assert fc.rays <= budget * fc.image.size
    va = variance_adaptive("rect-defocus", max(budget, 5), rng=0)
    assert va.rays == max(budget, 5) * va.image.size
    assert va.per_pixel.sum() == va.rays


def test_invalid_uses_are_refused():
    with pytest.raises(ValueError, match="needs a pinhole, static scene"):
        four_corners("rect-defocus", 8)
    with pytest.raises(ValueError, match="one ray per pixel corner"):
        four_corners("checker-front", 1)
    with pytest.raises(ValueError, match="budget must be >= pilot \\+ 1 = 5"):
        variance_adaptive("checker-front", 4)


def test_neyman_allocation_sums_and_follows_sigma():
    n = neyman_allocation(np.array([0.0, 1.0, 2.0, 1.0]), 40, minimum=2)
    assert n.sum() == 40 and n.min() >= 2 and n[2] > n[1] == n[3] > n[0]
    assert neyman_allocation(np.zeros(3), 7).tolist() == [3, 2, 2]


def test_variance_adaptive_with_an_independent_pilot_is_unbiased():
    trials = 16
    result = error_table("rect-defocus", ["jittered"], [16], trials, seed=3,
                         adaptive=("variance",), budget=16)
    row = {r["sampler"]: r for r in result["rows"]}["variance-adaptive"]
    assert row["rays_per_pixel"] == 16
    assert abs(row["bias"]) <= stats.t.ppf(0.999, trials - 1) * row["bias_se"]


def test_four_corners_is_biased_on_slivers_and_wins_on_large_edges():
    slivers = error_table("slivers", ["jittered"], [8], 4, seed=0, adaptive=("four-corners",), budget=8)
    rows = {r["sampler"]: r for r in slivers["rows"]}
    fc, jit = rows["four-corners"], rows["jittered"]
    assert abs(fc["bias"]) > 3 * max(jit["bias_se"], fc["bias_se"]) + abs(jit["bias"])
    assert fc["rays_per_pixel"] < 8                       # it never saw the slivers to split
    front = error_table("checker-front", ["jittered"], [8], 8, seed=0, adaptive=("four-corners",),
                        budget=8)
    rows = {r["sampler"]: r for r in front["rows"]}
    assert rows["four-corners"]["rmse"] < rows["jittered"]["rmse"]
