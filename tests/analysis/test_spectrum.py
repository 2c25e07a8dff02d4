"""Periodograms against direct sums and closed-form expectations."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

import samplers
from analysis.spectrum import (anisotropy, cumulative_power, effective_nyquist, mean_periodogram,
                               oscillation, periodogram, radial_average)


def direct_periodogram(points, k_max):
    """The O(N K^2) definition, summed frequency by frequency."""
    k = np.arange(-k_max, k_max + 1)
    out = np.empty((len(k), len(k)))
    for a, kx in enumerate(k):
        for b, ky in enumerate(k):
            s = np.exp(-2j * np.pi * (kx * points[:, 0] + ky * points[:, 1])).sum()
            out[a, b] = abs(s) ** 2 / len(points)
    return out


@given(n=st.integers(1, 60), k_max=st.integers(1, 7), seed=st.integers(0, 2**32))
def test_periodogram_equals_the_direct_sum(n, k_max, seed):
    pts = samplers.uniform(n, rng=seed)
    assert np.max(np.abs(periodogram(pts, k_max) - direct_periodogram(pts, k_max))) < 1e-9


def test_projection_onto_other_dimensions():
    pts = samplers.nrooks(30, 4, rng=1)
    assert np.allclose(periodogram(pts, 3, dims=(0, 2)), direct_periodogram(pts[:, [0, 2]], 3))
    with pytest.raises(ValueError, match="dims must name two of the 4 dimensions"):
        periodogram(pts, 3, dims=(0, 4))
    with pytest.raises(ValueError, match="k_max must be an integer >= 1, got 0"):
        periodogram(pts, 0)


def test_uniform_mean_periodogram_is_flat_at_one():
    trials, k_max = 400, 8
    p = mean_periodogram("uniform", 64, trials, k_max, rng=3)
    off_dc = np.delete(p.ravel(), p.size // 2)
    assert p[k_max, k_max] == pytest.approx(64)
    # Each P(k) of white noise is ~ Exp(1) (sd 1), so the mean of 400 has sd 0.05.
    assert np.all(np.abs(off_dc - 1) < 5 * 1 / math.sqrt(trials))
    assert abs(off_dc.mean() - 1) < 0.01


def sinc(t):
    return np.sinc(t / np.pi)        # numpy's sinc is sin(pi x) / (pi x)


def test_jittered_against_its_closed_form():
    """E[P(f)] = 1 - sinc^2(pi fx / k) sinc^2(pi fy / k) unless both f are multiples of k."""
    k, trials, k_max = 6, 600, 14
    p = mean_periodogram("jittered", k * k, trials, k_max, rng=5)
    f = np.arange(-k_max, k_max + 1)
    expected = 1 - sinc(np.pi * f[:, None] / k) ** 2 * sinc(np.pi * f[None, :] / k) ** 2
    singles = np.stack([periodogram(q, k_max) for q in samplers.jittered(k * k, rng=6, batch=trials)])
    se = singles.std(axis=0, ddof=1) / math.sqrt(trials)
    away = ~((f[:, None] % k == 0) & (f[None, :] % k == 0))
    z = np.abs(p - expected)[away] / np.maximum(se[away], 1e-12)
    assert np.all(z < 4.5) and np.mean(z < 2) > 0.9


def test_nrooks_along_the_axis_against_one_dimensional_jitter():
    n, trials, k_max = 16, 800, 40
    p = mean_periodogram("nrooks", n, trials, k_max, rng=8)
    f = np.arange(1, k_max + 1)
    f = f[f % n != 0]
    expected = 1 - sinc(np.pi * f / n) ** 2
    singles = np.stack([periodogram(q, k_max)[k_max + f, k_max]
                        for q in samplers.nrooks(n, rng=9, batch=trials)])
    se = singles.std(axis=0, ddof=1) / math.sqrt(trials)
    assert np.all(np.abs(p[k_max + f, k_max] - expected) < 4.5 * se)


def test_radial_average_and_anisotropy_of_a_flat_spectrum():
    r, mean = radial_average(np.full((21, 21), 2.0))
    assert r.tolist() == list(range(11)) and np.allclose(mean, 2.0)
    trials = 100
    p = mean_periodogram("uniform", 64, trials, 20, rng=2)
    r, db = anisotropy(p)
    assert math.isnan(db[0])
    # Mean of T exponentials has var/mean^2 = 1/T: -20 dB for T = 100.
    assert abs(np.nanmean(db[5:]) + 10 * math.log10(trials)) < 1.0


def test_radial_frequency_units_of_psa_and_utk():
    p = np.ones((65, 65))
    r, _ = radial_average(p, n=256, units="psa")
    assert r[8] == pytest.approx(1.0)           # PSA: 1.0 = sqrt(256) / 2 = 8
    r, _ = radial_average(p, n=256, units="utk")
    assert r[16] == pytest.approx(1.0)          # UTK: 1.0 = sqrt(256) = 16
    with pytest.raises(ValueError, match="needs n"):
        radial_average(p, units="psa")


def grid(m):
    return (np.stack(np.meshgrid(np.arange(m), np.arange(m)), -1).reshape(-1, 2) + 0.5) / m


def lattice_radius(k_max):
    k = np.arange(-k_max, k_max + 1)
    return np.hypot(k[:, None], k[None, :])


def test_cumulative_power_against_a_direct_disc_mean():
    p = mean_periodogram("jittered", 64, 4, 12, rng=3)
    radius = lattice_radius(12)
    radii, mean = cumulative_power(p)
    for nu, c in zip(radii[::7], mean[::7]):
        disc = (radius > 0) & (radius <= nu + 1e-12)
        assert c == pytest.approx(p[disc].mean(), rel=1e-12)
    assert radii[-1] == 12


@pytest.mark.parametrize("m", [8, 13, 16])
def test_regular_grid_has_effective_nyquist_one(m):
    p = periodogram(grid(m), 2 * m)
    assert effective_nyquist(p, m * m) == 1.0
    assert effective_nyquist(p, m * m, units="utk") == 0.5


def test_white_noise_has_effective_nyquist_zero():
    assert effective_nyquist(mean_periodogram("uniform", 256, 16, 48, rng=4), 256) == 0.0


def test_step_spectrum_effective_nyquist_is_where_the_disc_mean_reaches_a_tenth():
    """P = 0 inside |k| < nu0 and 1 outside: C(nu) = 1 - (nu0 / nu)^2 reaches 0.1 at
    nu = nu0 / sqrt(0.9), so nu_eff = nu0 / (2 sqrt(0.9)) up to the lattice spacing."""
    n, k_max, nu0 = 1024, 160, 40.0
    p = np.where(lattice_radius(k_max) < nu0, 0.0, 1.0)
    p[k_max, k_max] = n
    nu_eff = effective_nyquist(p, n, units="integer")
    assert nu_eff == pytest.approx(nu0 / (2 * math.sqrt(0.9)), abs=0.5)


def test_effective_nyquist_needs_the_window_to_reach_the_first_peak():
    m = 16
    assert math.isnan(effective_nyquist(periodogram(grid(m), m - 1), m * m))


def test_oscillation_of_flat_and_offset_spectra():
    n, k_max = 256, 120
    ring = np.floor(lattice_radius(k_max))
    assert oscillation(np.ones_like(ring), n)["oscillation"] == 0.0
    p = np.where(ring < 10, 0.0, 1.5)                 # annuli are either 0 or 1.5
    result = oscillation(p, n, units="integer")
    assert result["nu_osc"] == 10 and result["window_complete"]
    assert result["oscillation"] == pytest.approx(5.0, rel=1e-12)
    cut = oscillation(p[40:-40, 40:-40], n)
    assert not cut["window_complete"] and cut["oscillation"] == pytest.approx(5.0, rel=1e-12)


def test_white_noise_oscillation_is_the_noise_floor_of_the_average():
    """Each annulus mean of T white-noise periodograms has variance 2 / (count T), so
    E[(Omega / 10)^2] = 2 R / (T A) over the R annuli and A frequencies of the window."""
    n, trials, k_max = 256, 8, 96
    ring = np.floor(lattice_radius(k_max)).astype(int)
    squares, expected = [], []
    for seed in range(24):
        result = oscillation(mean_periodogram("uniform", n, trials, k_max, rng=seed), n,
                             units="integer")
        x0 = int(result["nu_osc"])
        annuli = np.arange(x0, min(k_max + 1, int(x0 + 5 * math.sqrt(n))))
        area = np.isin(ring, annuli).sum()
        squares.append((result["oscillation"] / 10) ** 2)
        expected.append(2 * len(annuli) / (trials * area))
    assert np.mean(squares) == pytest.approx(np.mean(expected), rel=0.12)


def test_oscillation_ranks_a_grid_far_above_jittered():
    m = 16
    assert oscillation(periodogram(grid(m), 6 * m), m * m)["oscillation"] > 10
    jit = oscillation(mean_periodogram("jittered", m * m, 32, 6 * m, rng=1), m * m)
    assert jit["oscillation"] < 0.5
