"""Variance from spectra: the integrands' Fourier coefficients against brute-force
integration, and the identity Var = (1/n) sum P(k) |f^(k)|^2 against measured
variances of randomly shifted estimates."""

import numpy as np
import pytest

from analysis.explain import explain
from analysis.fourier import FOURIER_INTEGRANDS, coefficients, energy
from analysis.integrands import get_integrand
from samplab_runner import samplab

M = 3000
_grid = (np.arange(M) + 0.5) / M
X, Y = np.meshgrid(_grid, _grid, indexing="ij")


@pytest.mark.parametrize("name", FOURIER_INTEGRANDS)
def test_coefficients_against_a_midpoint_sum(name):
    """A 3000 x 3000 midpoint sum (as E^T F E, the exponentials being separable): error
    ~1/M where f jumps, far smaller where it is smooth."""
    f = get_integrand(name).function(np.stack([X, Y], -1)[None])[0]
    k_max = 6
    ks = np.arange(-k_max, k_max + 1)
    waves = np.exp(-2j * np.pi * np.outer(_grid, ks))                     # (M, 2K + 1)
    brute = waves.T @ f @ waves / M**2                                     # [k1, k2]
    tol = 1e-3 if name in ("disk", "triangle", "step") else 1e-6
    assert np.max(np.abs(brute - coefficients(name, k_max))) < tol
    assert coefficients(name, k_max)[k_max, k_max].real == pytest.approx(get_integrand(name).exact, abs=1e-12)


@pytest.mark.parametrize("name", FOURIER_INTEGRANDS)
def test_parseval_the_coefficients_carry_the_energy(name):
    """sum |f^|^2 over |k| <= K approaches the integral of f^2 from below, and the part
    beyond K shrinks as K grows (1/K for an edge, faster for the smooth ones)."""
    e32 = float(np.sum(np.abs(coefficients(name, 32)) ** 2))
    e128 = float(np.sum(np.abs(coefficients(name, 128)) ** 2))
    assert e32 < e128 <= energy(name) + 1e-9
    assert energy(name) - e128 < 0.6 * (energy(name) - e32)


@pytest.mark.parametrize("integrand", ["disk", "gaussian"])
def test_predicted_variance_matches_the_shifted_measurement(integrand):
    """Within 4 combined standard errors below, and the tail bound above (seeded)."""
    result = explain(integrand, ["uniform", "jittered", "sobol-owen"], 64, trials=512, rng=3)
    for name, v in result["samplers"].items():
        sigma = np.hypot(v["predicted_variance_se"], v["measured_variance_se"])
        low = v["predicted_variance"] - 4 * sigma
        high = v["predicted_variance"] + v["tail_bound"] + 4 * sigma
        assert low <= v["measured_variance"] <= high, (name, v)
        assert v["predicted_interval"] == [v["predicted_variance"],
                                           v["predicted_variance"] + v["tail_bound"]]
        assert 0 < v["tail_estimate"] <= v["tail_bound"]
    # stratification shows in the spectrum: jittered and sobol-owen far below uniform
    p = {name: v["predicted_variance"] for name, v in result["samplers"].items()}
    assert p["sobol-owen"] < p["jittered"] < 0.5 * p["uniform"]


def test_white_noise_predicts_var_f_over_n():
    """For independent uniform points E P(k) = 1, so the truncated sum plus the energy
    beyond K is (int f^2 - (int f)^2) / n exactly (Parseval)."""
    n, k_max = 64, 48
    weight = np.abs(coefficients("disk", k_max)) ** 2
    inside = (weight.sum() - weight[k_max, k_max]) / n
    beyond = (energy("disk") - weight.sum()) / n
    assert inside + beyond == pytest.approx((0.5 - 0.25) / n, rel=1e-9)
    result = explain("disk", ["uniform"], n, trials=2048, k_max=k_max, rng=0)["samplers"]["uniform"]
    assert result["predicted_variance"] == pytest.approx(inside, rel=0.05)


def test_bad_input():
    with pytest.raises(ValueError, match="integrand must be one of"):
        explain("edge", ["uniform"], 16)
    with pytest.raises(ValueError, match="unknown sampler"):
        explain("disk", ["nosuch"], 16)


@pytest.mark.slow
def test_cli_json_figure_and_errors(tmp_path):
    import json

    figure = tmp_path / "explain.png"
    out = samplab("explain", "--integrand", "gaussian", "--samplers", "uniform,jittered", "--n",
                  "16", "--trials", "64", "--format", "json", "-o", figure)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert set(result["samplers"]) == {"uniform", "jittered"}
    assert {"predicted_variance", "measured_variance", "measured_variance_se",
            "measured_variance_unshifted", "bands"} <= set(result["samplers"]["uniform"])
    assert figure.stat().st_size > 10_000
    for args, words in [(["--integrand", "edge"], "integrand must be one of"),
                        (["--samplers", "nosuch"], "unknown sampler"),
                        (["-o", str(tmp_path / "x.jpg")], "-o must end in .png")]:
        bad = samplab("explain", *args)
        assert bad.returncode == 2 and words in bad.stderr and len(bad.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.jpg").exists()


def test_convergence_predicted_from_the_spectrum_beside_the_measured_slope():
    """The rise of the spectrum at low frequency gives the edge slope: -1/2 for white
    noise (flat spectrum), -3/4 for stratified ones, within 0.1 of what
    `analysis.convergence` measures; the smooth slope is predicted no steeper than the
    measured one (the fitted exponent underestimates a step-like rise)."""
    from analysis.explain import predicted_slopes

    assert predicted_slopes(0.0) == {"disk": -0.5, "gaussian": -0.5}
    assert predicted_slopes(2.0) == {"disk": -0.75, "gaussian": -1.0}    # jittered, 2D
    result = explain("disk", ["uniform", "jittered"], 256, trials=64, rng=1)
    for name, v in result["samplers"].items():
        assert abs(v["predicted_slopes"]["disk"] - v["measured_slopes"]["disk"]) < 0.1, name
        assert v["predicted_slopes"]["gaussian"] >= v["measured_slopes"]["gaussian"] - 0.1, name
    assert abs(result["samplers"]["uniform"]["spectral_exponent"]) < 0.3
    assert 1.2 < result["samplers"]["jittered"]["spectral_exponent"] < 2.5


def test_the_mean_periodogram_shown_is_that_of_every_pattern():
    """The figure said "mean periodogram (256 patterns)" of a curve made from the first 64."""
    import samplers
    from analysis.explain import predicted_variance
    from analysis.spectrum import periodogram, radial_average

    k_max = 6
    patterns = samplers.jittered(16, rng=3, batch=80)
    power_f = np.ones((2 * k_max + 1, 2 * k_max + 1))
    *_, radial, _ = predicted_variance(patterns, power_f, 0.0)
    everyone = np.mean([periodogram(p, k_max) for p in patterns], axis=0)
    first = np.mean([periodogram(p, k_max) for p in patterns[:64]], axis=0)
    assert np.allclose(radial, radial_average(everyone)[1][: len(radial)])
    assert not np.allclose(radial, radial_average(first)[1][: len(radial)])
