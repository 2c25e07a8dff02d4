"""The screen-space error spectrum: independent per-pixel errors are flat at 1 whatever
their variances (Parseval gives the exact mean), correlated ones are not."""

import json

import numpy as np
import pytest
from scipy.ndimage import gaussian_filter

from analysis.error_spectrum import (error_spectrum, low_frequency_power, normalised_spectrum,
                                     radial_profile)
from samplab_runner import samplab


def test_parseval_the_normalised_spectrum_averages_one_exactly():
    error = np.random.default_rng(0).normal(size=(48, 64)) * np.linspace(0.1, 3.0, 64)
    spectrum = normalised_spectrum(error)
    assert spectrum[0, 0] == pytest.approx(0.0, abs=1e-9)
    assert spectrum.sum() == pytest.approx(error.size, rel=1e-12)


def test_independent_errors_of_any_variance_are_flat_and_blotches_are_not():
    gen = np.random.default_rng(1)
    scale = np.where(np.arange(128)[None, :] < 40, 5.0, 0.2)          # edges vs flat regions
    white = np.mean([normalised_spectrum(gen.normal(size=(128, 128)) * scale) for _ in range(16)], axis=0)
    _, power = radial_profile(white)
    assert np.all(np.abs(power - 1.0) < 0.25)
    assert low_frequency_power(white) == pytest.approx(1.0, abs=0.1)
    blotches = np.mean([normalised_spectrum(gaussian_filter(gen.normal(size=(128, 128)), 3.0, mode="wrap"))
                        for _ in range(16)], axis=0)
    assert low_frequency_power(blotches) > 5.0


def test_per_pixel_samplers_render_close_to_independent_pixels():
    result = error_spectrum("rect-defocus", ["uniform", "sobol-owen"], 4, trials=6, rng=2)
    assert result["reference_exact"]
    for name, v in result["samplers"].items():
        assert 0.7 < v["low_frequency_power"] < 1.4, name
        assert 0.0 < v["low_frequency_power_se"] < 0.2 * v["low_frequency_power"], name
        assert v["rmse_blur"]["2"] < v["rmse_blur"]["1"] < v["rmse"]
    assert result["samplers"]["sobol-owen"]["rmse"] < result["samplers"]["uniform"]["rmse"]


@pytest.mark.slow
def test_cli(tmp_path):
    figure = tmp_path / "spectrum.png"
    out = samplab("error-spectrum", "--scene", "rect-focus", "--samplers", "uniform", "--spp", "2",
                  "--trials", "2", "--format", "json", "-o", figure)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert set(result["samplers"]["uniform"]) == {"rmse", "rmse_se", "rmse_blur", "radial",
                                                  "low_frequency_power",
                                                  "low_frequency_power_se", "strategy"}
    uniform = result["samplers"]["uniform"]
    assert 0 < uniform["rmse_se"] < uniform["rmse"]
    assert figure.stat().st_size > 10_000
    bad = samplab("error-spectrum", "--samplers", "nosuch")
    assert bad.returncode == 2 and "unknown sampler" in bad.stderr


@pytest.mark.slow
def test_screen_samplers_move_error_off_the_low_frequencies_where_blur_is_shared():
    """At 1 spp on rect-defocus every screen sampler's low-frequency power is below
    per-pixel sobol-owen's by more than 3 standard errors (measured 0.75-0.83x of it,
    docs/explain.md), at an RMSE within 5 %."""
    result = error_spectrum("rect-defocus", ["sobol-owen", "zsobol", "zsobol-joint", "dithered"], 1,
                            trials=128, rng=4, strategy="joint")["samplers"]
    base = result["sobol-owen"]
    for name in ("zsobol", "zsobol-joint", "dithered"):
        v = result[name]
        gap = base["low_frequency_power"] - v["low_frequency_power"]
        assert gap > 3 * np.hypot(base["low_frequency_power_se"], v["low_frequency_power_se"]), name
        assert abs(v["rmse"] / base["rmse"] - 1) < 0.05, name
