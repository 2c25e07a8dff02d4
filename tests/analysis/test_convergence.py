"""Convergence slopes against theory, and the integrands' exact values."""

import json
import math

import numpy as np
import pytest
from scipy import integrate

from analysis.convergence import convergence, fit_slope
from analysis.integrands import INTEGRANDS, clipped_square_area, halfspace_volume
from samplab_runner import samplab as run

COUNTS = [2**k for k in range(4, 13)]
MARGIN = 0.08


def slopes(integrand, specs, trials=200, seed=11):
    result = convergence(integrand, specs, COUNTS, trials, rng=seed)
    return {k: (v["slope"], v["slope_ci"]) for k, v in result["samplers"].items()}


def near(measured, theory):
    slope, (lo, hi) = measured
    return lo - MARGIN <= theory <= hi + MARGIN


# Pilleboue et al. 2015 and Christensen et al. 2018: RMSE ~ n^slope.
@pytest.mark.parametrize("integrand, sampler, theory", [
    ("disk", "uniform", -0.5), ("gaussian", "uniform", -0.5), ("step", "uniform", -0.5),
    ("edge", "uniform", -0.5),
    ("disk", "jittered", -0.75), ("edge", "jittered", -0.75), ("gaussian", "jittered", -1.0),
    ("disk", "sobol", -0.75), ("gaussian", "sobol", -1.5),
    ("disk", "nrooks", -0.5),
    ("defocus-edge", "grid4d", -0.625),     # 4D strata, one discontinuity: -1/2 - 1/(2 d)
])
def test_slope_matches_theory(integrand, sampler, theory):
    measured = slopes(integrand, [sampler])[sampler]
    assert near(measured, theory), measured


def test_nrooks_is_far_steeper_on_an_axis_aligned_step():
    got = slopes("step", ["nrooks", "uniform"])
    assert got["nrooks"][0] < -0.85 and got["nrooks"][1][1] < got["uniform"][1][0]


def test_on_the_coupled_4d_edge_the_full_grid_beats_padded_2d_patterns():
    got = slopes("defocus-edge", ["grid4d", "jittered+pad"])
    assert got["grid4d"][1][1] < got["jittered+pad"][1][0]


def test_fit_slope_needs_three_points_and_recovers_a_power_law():
    slope, (lo, hi) = fit_slope([10, 100, 1000, 10000], [1, 0.1, 0.01, 0.001])
    assert slope == pytest.approx(-1.0) and lo <= slope <= hi
    assert hi - lo < 1e-9                      # an exact power law leaves no residual
    with pytest.raises(ValueError, match=">= 3 sample counts"):
        fit_slope([1, 2], [1, 1])


def test_same_seed_same_curve_and_each_point_reproducible():
    a = convergence("disk", ["jittered"], [16, 32, 64], 20, rng=4)
    b = convergence("disk", ["jittered"], [16, 32, 64], 20, rng=4)
    assert a == b


def test_exact_integrals_against_quadrature():
    for name in ("gaussian", "bilinear"):
        f = INTEGRANDS[name].function
        value, _ = integrate.dblquad(lambda y, x: float(f(np.array([x, y]))), 0, 1, 0, 1,
                                     epsabs=1e-13)
        assert INTEGRANDS[name].exact == pytest.approx(value, abs=1e-11)
    assert INTEGRANDS["disk"].exact == pytest.approx(math.pi * (2 / math.pi) / 4)


def test_two_exact_area_methods_agree_and_hand_cases():
    rng = np.random.default_rng(0)
    angle = rng.uniform(0, 2 * np.pi, 5000)
    normal = np.stack([np.cos(angle), np.sin(angle)], 1)
    offset = (normal * rng.uniform(-0.2, 1.2, (5000, 2))).sum(1)
    by_clipping = clipped_square_area(normal, offset)
    flip = normal < 0
    a = np.abs(normal)
    by_formula = halfspace_volume(a, offset + (a * flip).sum(1))
    assert np.max(np.abs(by_clipping - by_formula)) < 1e-9
    assert clipped_square_area(np.array([[1.0, 0.0]]), np.array([0.25]))[0] == pytest.approx(0.25)
    assert clipped_square_area(np.array([[-1.0, 0.0]]), np.array([5.0]))[0] == pytest.approx(1.0)
    assert clipped_square_area(np.array([[0.0, 1.0]]), np.array([-1.0]))[0] == 0.0
    # the 4D edge: inclusion-exclusion against a fine midpoint grid in 4D
    grid = (np.stack(np.meshgrid(*[np.arange(24) + 0.5] * 4, indexing="ij"), -1) / 24).reshape(-1, 4)
    approx = INTEGRANDS["defocus-edge"].function(grid).mean()
    assert INTEGRANDS["defocus-edge"].exact == pytest.approx(approx, abs=5e-3)


@pytest.mark.slow
def test_convergence_cli_writes_chart_and_data(tmp_path):
    chart, data = tmp_path / "c.png", tmp_path / "c.json"
    out = run("convergence", "--integrand", "gaussian", "--samplers", "uniform,jittered",
              "--n", "16,64,256", "--trials", "16", "-o", str(chart), "--data", str(data))
    assert out.returncode == 0, out.stderr
    result = json.loads(data.read_text())
    assert set(result["samplers"]) == {"uniform", "jittered"}
    assert set(result["samplers"]["jittered"]) >= {"n", "rmse", "slope", "slope_ci"}
    assert chart.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
@pytest.mark.parametrize("args, message", [
    (["--integrand", "nope"], "unknown integrand 'nope'"),
    (["--integrand", "disk", "--samplers", "bogus"], "unknown sampler 'bogus'"),
    (["--scene", "nope"], "unknown scene 'nope'"),
    (["--integrand", "disk", "--trials", "1"], "trials must be an integer >= 2"),
])
def test_convergence_cli_errors(tmp_path, args, message):
    out = run("convergence", *args, "-o", str(tmp_path / "c.png"))
    assert out.returncode == 2 and message in out.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_scene_convergence_against_the_exact_reference(tmp_path):
    from analysis.convergence import scene_convergence
    result = scene_convergence("checker-front", ["uniform", "jittered"], [4, 16, 64], 4, rng=1)
    assert result["reference_exact"] and result["reference_bound"] == 0.0
    uniform, jittered = result["samplers"]["uniform"], result["samplers"]["jittered"]
    assert near((uniform["slope"], uniform["slope_ci"]), -0.5)
    assert jittered["slope"] < uniform["slope"] - 0.1
    data = tmp_path / "s.json"
    out = run("convergence", "--scene", "rect-focus", "--samplers", "jittered,grid4d+joint",
              "--n", "4,16,64", "--trials", "2", "-o", str(tmp_path / "s.png"), "--data", str(data))
    assert out.returncode == 0, out.stderr
    assert set(json.loads(data.read_text())["samplers"]) == {"jittered", "grid4d+joint"}
