"""Error across the screen: the radial power spectrum of a render's per-pixel error.

For each trial the error image e = render - exact reference is centred and its
periodogram ``|FFT2(e)|^2 / (rows columns)`` divided by the image's error variance, so
that independent per-pixel errors (whatever their variances) are flat at 1; the
average over trials is reduced to rings of the radial frequency in cycles per pixel
(the pixel Nyquist frequency is 0.5). ``low_frequency_power`` is its mean below a
quarter of Nyquist (0.125): above 1 the error clumps into blotches an eye picks out,
below 1 it is pushed to high frequencies (blue noise), which a blur or a denoiser
removes. The RMSE after a Gaussian blur of 1 and 2 pixels says how much.
"""

from __future__ import annotations

import numpy as np

import samplers
from raytrace import DEFAULT_STRATEGY, load_scene, reference, render

from ._progress import progress_bar
from .results import Column, Report, table

LOW_FREQUENCY = 0.125          # a quarter of the pixel Nyquist frequency, cycles per pixel
BLURS = (1.0, 2.0)


def normalised_spectrum(error):
    """|FFT2(e - mean e)|^2 / (size x variance of e): independent errors average 1."""
    centred = np.asarray(error, dtype=np.float64) - np.mean(error)
    variance = float(np.mean(centred**2))
    if variance == 0.0:
        return np.zeros_like(centred)
    return np.abs(np.fft.fft2(centred)) ** 2 / (centred.size * variance)


def radial_profile(spectrum, bins=32):
    """(centres, mean) of ``spectrum`` over rings of radial frequency in cycles per
    pixel from 0 to the Nyquist frequency 0.5 (the DC term left out)."""
    rows, columns = spectrum.shape
    fy = np.fft.fftfreq(rows)[:, None]
    fx = np.fft.fftfreq(columns)[None, :]
    radius = np.hypot(fx, fy)
    edges = np.linspace(0.0, 0.5, bins + 1)
    keep = (radius > 0) & (radius < 0.5)
    index = np.digitize(radius[keep], edges) - 1
    sums = np.bincount(index, weights=spectrum[keep], minlength=bins)[:bins]
    counts = np.bincount(index, minlength=bins)[:bins]
    with np.errstate(invalid="ignore"):
        return (edges[:-1] + edges[1:]) / 2.0, sums / np.where(counts, counts, np.nan)


def low_frequency_power(spectrum):
    """Mean of a normalised spectrum over 0 < |f| < 0.125 cycles per pixel."""
    rows, columns = spectrum.shape
    radius = np.hypot(np.fft.fftfreq(columns)[None, :], np.fft.fftfreq(rows)[:, None])
    low = (radius > 0) & (radius < LOW_FREQUENCY)
    # an image under 9 pixels a side has no such frequency: NaN, without numpy's warning
    return float(spectrum[low].mean()) if low.any() else float("nan")


def error_spectrum(scene, sampler_names, spp, trials=8, *, rng=None, strategy=DEFAULT_STRATEGY,
                   workers=None, progress=None):
    """Per sampler, over ``trials`` renders against the scene's reference: ``{"rmse",
    "rmse_se", "rmse_blur": {"1": .., "2": ..}, "radial": {"frequency", "power"},
    "low_frequency_power", "low_frequency_power_se", "strategy"}``; every trial from its
    own spawned seed, the standard error over the trials' own low-frequency powers (whose
    mean is the low-frequency power of the mean spectrum). A screen sampler (zsobol)
    always draws jointly, the others with ``strategy``. ``workers`` threads render each
    image; ``progress`` draws a bar on stderr (None: only on a terminal)."""
    from scipy.ndimage import gaussian_filter  # on use: scipy.ndimage costs 0.2 s

    scene = load_scene(scene)
    trials = samplers.check_int(trials, "trials")
    spp = samplers.check_int(spp, "spp")
    for name in sampler_names:
        samplers.info(name)
    ref = reference(scene)
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    bar = progress_bar(len(sampler_names) * trials, progress, label="samplab error-spectrum")
    out = {"scene": scene.name, "spp": spp, "trials": trials, "reference": ref.method,
           "reference_exact": bool(ref.exact), "samplers": {}}
    for name, seeds in zip(sampler_names, root.spawn(len(sampler_names))):
        spectra, rmse, blurred = [], [], {str(int(s)): [] for s in BLURS}
        used = "joint" if samplers.info(name).screen else strategy
        for seed in seeds.spawn(trials):
            error = render(scene, name, spp, strategy=used, rng=seed, workers=workers) - ref.image
            bar.update()
            spectra.append(normalised_spectrum(error))
            rmse.append(float(np.sqrt(np.mean(error**2))))
            for sigma in BLURS:
                smooth = gaussian_filter(error, sigma, mode="reflect")
                blurred[str(int(sigma))].append(float(np.sqrt(np.mean(smooth**2))))
        mean = np.mean(spectra, axis=0)
        frequency, power = radial_profile(mean)
        per_trial = [low_frequency_power(s) for s in spectra]
        se = float(np.std(per_trial, ddof=1) / np.sqrt(trials)) if trials > 1 else float("nan")
        out["samplers"][name] = {
            "rmse": float(np.mean(rmse)),
            "rmse_se": float(np.std(rmse, ddof=1) / np.sqrt(trials)) if trials > 1 else float("nan"),
            "rmse_blur": {k: float(np.mean(v)) for k, v in blurred.items()},
            "radial": {"frequency": frequency.tolist(), "power": power.tolist()},
            "low_frequency_power": low_frequency_power(mean), "low_frequency_power_se": se,
            "strategy": used}
    bar.close()
    return out


def error_spectrum_report(result):
    """`error_spectrum`'s result as a `Report` (`analysis.results.render`)."""
    title = (f"Reference: {result['reference']} (exact: {result['reference_exact']}). "
             "Low-frequency power: the mean of the normalised error spectrum below a quarter "
             "of the pixel Nyquist frequency (independent pixels: 1), with its standard "
             "error over the renders.")
    rows = [{"sampler": name, "strategy": v["strategy"], "rmse": v["rmse"],
             "rmse_blur_1": v["rmse_blur"]["1"], "rmse_blur_2": v["rmse_blur"]["2"],
             "low_frequency_power": v["low_frequency_power"],
             "low_frequency_power_se": v["low_frequency_power_se"],
             "low_power_text": f"{v['low_frequency_power']:.3f} +- {v['low_frequency_power_se']:.3f}"}
            for name, v in result["samplers"].items()]
    columns = [Column("sampler"), Column("strategy"), Column("rmse", "RMSE", ".5f"),
               Column("rmse_blur_1", "RMSE after blur 1 px", ".5f"),
               Column("rmse_blur_2", "after blur 2 px", ".5f"),
               Column("low_power_text", "low-frequency power", csv=False),
               Column("low_frequency_power", shown=False),
               Column("low_frequency_power_se", shown=False)]
    heading = (f"Error across the screen: {result['scene']}, {result['spp']} spp, "
               f"{result['trials']} renders")
    return Report((table(columns, rows, title),), data=result, heading=heading)
