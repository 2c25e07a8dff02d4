"""Variance of an integral estimate predicted from the sampler's power spectrum.

For a point set made homogeneous by a random toroidal shift u, the estimate
``I = (1/n) sum_j f(x_j + u mod 1)`` of the integral of f over the unit torus has

    Var I = (1/n) sum_{k != 0} P(k) |f^(k)|^2,

with ``P(k) = E|sum_j exp(-2 pi i k . x_j)|^2 / n`` the expected periodogram (white
noise: 1) and f^ the Fourier coefficients of f (Durand 2011; Pilleboue, Singh,
Coeurjolly, Kazhdan, Ostromoukhov 2015). `explain` sums it over |k|_inf <= K from the
mean periodogram of independent patterns, bounds what lies beyond K, and sets beside
it the variance measured with random shifts (where the identity is exact) and without
(the sampler as it is, boundary included).
"""

from __future__ import annotations

import numpy as np

import samplers

from ._progress import progress_bar
from .convergence import convergence
from .fourier import FOURIER_INTEGRANDS, coefficients, energy
from .integrands import get_integrand
from .results import Column, Report, table
from .spectrum import periodogram, radial_average


def _variance_with_se(values):
    """Sample variance and its standard error (from the fourth central moment)."""
    values = np.asarray(values, dtype=np.float64)
    count = len(values)
    centred = values - values.mean()
    variance = float(centred @ centred / (count - 1))
    fourth = float(np.mean(centred**4))
    se2 = max(fourth - variance**2 * (count - 3) / (count - 1), 0.0) / count
    return variance, float(np.sqrt(se2))


def predicted_variance(patterns, power_f, beyond):
    """(prediction, its standard error over patterns, tail bound, bands, radial mean
    power, radial contribution to the variance) for patterns (T, n, 2), given
    ``power_f`` = |f^(k)|^2 on [-K, K]^2 and ``beyond``, the energy of f outside it.
    The tail beyond K is bounded by (largest mean power on the outermost ring) x
    ``beyond`` / n, valid if the mean power stays below that level beyond K; ``bands``
    are the contributions of the annuli r <= |k| < r + 1, largest first (from the mean
    periodogram of all the patterns)."""
    count, n, _ = patterns.shape
    k_max = (power_f.shape[0] - 1) // 2
    weight = power_f.copy()
    weight[k_max, k_max] = 0.0                                     # k = 0 is the integral
    per_pattern = np.empty(count)
    summed = np.zeros_like(weight)
    for t, p in enumerate(patterns):                               # each periodogram once
        spectrum = periodogram(p, k_max)
        per_pattern[t] = float(np.sum(spectrum * weight)) / n
        summed += spectrum
    mean_p = summed / count
    prediction = float(per_pattern.mean())
    se = float(per_pattern.std(ddof=1) / np.sqrt(count)) if count > 1 else float("nan")
    ks = np.arange(-k_max, k_max + 1)
    outer = np.maximum(np.abs(ks)[:, None], np.abs(ks)[None, :]) == k_max
    tail = float(mean_p[outer].max()) * beyond / n
    radius = np.floor(np.hypot(ks[:, None], ks[None, :])).astype(int)
    contribution = np.bincount(radius.ravel(), weights=(mean_p * weight).ravel() / n)
    order = np.argsort(contribution)[::-1][:3]
    bands = [{"radius": [int(r), int(r) + 1], "variance": float(contribution[r])} for r in order]
    rings = np.bincount(radius.ravel())
    power = np.bincount(radius.ravel(), weights=mean_p.ravel()) / np.maximum(rings, 1)
    return prediction, se, tail, bands, power[: k_max + 1], contribution[: k_max + 1]


def explain(integrand, sampler_names, n, *, trials=256, k_max=None, rng=None, progress=None):
    """Predicted and measured variances of each sampler's estimate of ``integrand``.

    Returns ``{"integrand", "n", "k_max", "integrand_radial_energy", "samplers": {name:
    {"predicted_variance", "predicted_variance_se", "tail_bound", "tail_estimate",
    "predicted_interval", "measured_variance",
    "measured_variance_se", "measured_variance_unshifted",
    "measured_variance_unshifted_se", "bands", "radial_power", "radial_contribution"}}}``
    (radial lists indexed by the ring r <= |k| < r + 1). The prediction is the interval
    [truncated sum, truncated sum + tail bound]; ``tail_estimate`` is the tail if the mean
    power beyond K stays at its value on the ring |k| = K (the spectra flatten near 1),
    times the integrand's energy beyond K over n. Per sampler also the exponent b
    of its spectrum's rise at low frequency with the RMSE slopes Pilleboue et al.'s table
    predicts from it on an edge (disk) and a smooth integrand (Gaussian), beside those
    `analysis.convergence` measures at 16 .. 1024 points;
    every sampler draws from its own spawned seeds (patterns for the spectrum, shifted
    and unshifted estimates). ``progress`` draws a bar on stderr, a step per sampler
    (None: only on a terminal).
    """
    if integrand not in FOURIER_INTEGRANDS:
        raise ValueError(f"integrand must be one of {FOURIER_INTEGRANDS}, got {integrand!r}")
    n = samplers.check_int(n, "n")
    trials = samplers.check_int(trials, "trials", minimum=4)
    k_max = max(32, int(8 * np.sqrt(n))) if k_max is None else samplers.check_int(k_max, "k_max")
    function = get_integrand(integrand).function
    for name in sampler_names:                # every name before the first sampler's work
        samplers.info(name)
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    ks = np.arange(-k_max, k_max + 1)
    ring = np.floor(np.hypot(ks[:, None], ks[None, :])).astype(int).ravel()
    power_f = np.abs(coefficients(integrand, k_max)) ** 2        # once for every sampler
    beyond = max(energy(integrand) - float(power_f.sum()), 0.0)
    weight = power_f.copy()
    weight[k_max, k_max] = 0.0
    out = {"integrand": integrand, "n": n, "k_max": k_max, "trials": trials,
           "integrand_radial_energy": np.bincount(ring, weights=weight.ravel())[: k_max + 1].tolist(),
           "samplers": {}}
    bar = progress_bar(len(sampler_names), progress, label="samplab explain")
    for name, seeds in zip(sampler_names, root.spawn(len(sampler_names))):
        fn = samplers.get(name)
        spectrum_seed, shifted_seed, plain_seed = seeds.spawn(3)
        patterns = np.asarray(fn(n, 2, rng=np.random.default_rng(spectrum_seed), batch=trials))
        prediction, se, tail, bands, power, contribution = predicted_variance(patterns, power_f, beyond)
        gen = np.random.default_rng(shifted_seed)
        shifted = np.asarray(fn(n, 2, rng=gen, batch=trials))
        shifted = (shifted + gen.random((trials, 1, 2))) % 1.0
        plain = np.asarray(fn(n, 2, rng=np.random.default_rng(plain_seed), batch=trials))
        measured, measured_se = _variance_with_se(function(shifted).mean(axis=1))
        unshifted, unshifted_se = _variance_with_se(function(plain).mean(axis=1))
        exponent = spectral_exponent(name, n, rng=np.random.default_rng(spectrum_seed))
        measured_slopes = {}
        for which, seed in zip(("disk", "gaussian"), plain_seed.spawn(2)):
            curve = convergence(which, [name], counts=(16, 64, 256, 1024), trials=128, rng=seed)
            measured_slopes[which] = curve["samplers"][name]["slope"]
        # beyond K the spectra here are flat near 1: the ring at |k| = K stands for them
        estimate = float(power[k_max]) * beyond / n
        out["samplers"][name] = {
            "spectral_exponent": exponent, "predicted_slopes": predicted_slopes(exponent),
            "measured_slopes": measured_slopes,
            "predicted_variance": prediction, "predicted_variance_se": se, "tail_bound": tail,
            "tail_estimate": estimate, "predicted_interval": [prediction, prediction + tail],
            "measured_variance": measured, "measured_variance_se": measured_se,
            "measured_variance_unshifted": unshifted, "measured_variance_unshifted_se": unshifted_se,
            "bands": bands, "radial_power": power.tolist(),
            "radial_contribution": contribution.tolist()}
        bar.update()
    bar.close()
    return out


def spectral_exponent(name, n, trials=64, rng=0):
    """b in P(k) ~ |k|^b over the low rings 1 <= |k| <= sqrt(n) / 2 (a least-squares fit
    of log mean power on log |k|, rings with zero power left out): 0 for white noise,
    about 2 for jittered (1.7 measured at 1024 points), larger for the step-like spectra
    of scrambled nets (3.0 for sobol-owen)."""
    k_max = max(4, int(np.sqrt(n)))
    patterns = np.asarray(samplers.get(name)(n, 2, rng=rng, batch=trials))
    mean = np.mean([periodogram(p, k_max) for p in patterns], axis=0)
    radius, power = radial_average(mean)
    keep = (radius >= 1) & (radius <= np.sqrt(n) / 2) & (power > 0)
    slope = np.polyfit(np.log(radius[keep]), np.log(power[keep]), 1)[0]
    return float(slope)


def predicted_slopes(b, dim=2):
    """RMSE slopes Pilleboue et al. (2015, table 1) give for a power spectrum rising as
    |k|^b near 0 in ``dim`` dimensions: variance N^-(1 + min(b, 1)/d) for the worst case
    (an integrand with a boundary, like the disk) and N^-(1 + b/d) for the best (a
    smooth one), halved for the RMSE."""
    b = max(float(b), 0.0)
    return {"disk": -(1.0 + min(b, 1.0) / dim) / 2.0, "gaussian": -(1.0 + b / dim) / 2.0}


def explain_report(result):
    """`explain`'s result as a `Report`: the variance predicted from the spectrum beside
    the measured one, and the convergence slopes predicted beside the measured."""
    title = (f"Predicted: (1/n) sum over 0 < |k|_inf <= {result['k_max']} of P(k) |f^(k)|^2, "
             f"P the mean periodogram of {result['trials']} patterns, up to the tail bound: what "
             "frequencies beyond K can add if the mean power stays below its outermost-ring "
             "maximum (the tail estimate: if it stays at its mean on the ring |k| = K). Measured: "
             "the variance of the estimate over as many independent "
             "patterns, each under a random toroidal shift (where the identity is exact), and "
             "unshifted (the sampler as it is).")
    variance, slopes = [], []
    for name, v in result["samplers"].items():
        low, high = v["predicted_interval"]
        variance.append({
            "sampler": name, "predicted_low": low, "predicted_high": high,
            "predicted_variance_se": v["predicted_variance_se"], "tail_estimate": v["tail_estimate"],
            "measured_variance": v["measured_variance"], "measured_variance_se": v["measured_variance_se"],
            "measured_variance_unshifted": v["measured_variance_unshifted"],
            "measured_variance_unshifted_se": v["measured_variance_unshifted_se"],
            "predicted_text": f"[{low:.3e}, {high:.3e}] (± {v['predicted_variance_se']:.1e})",
            "measured_text": f"{v['measured_variance']:.3e} ± {v['measured_variance_se']:.1e}",
            "unshifted_text": (f"{v['measured_variance_unshifted']:.3e} ± "
                               f"{v['measured_variance_unshifted_se']:.1e}"),
            "bands": ", ".join(f"{b['radius'][0]}: {b['variance']:.2e}" for b in v["bands"])})
        p, m = v["predicted_slopes"], v["measured_slopes"]
        slopes.append({"sampler": name, "b": v["spectral_exponent"], "disk_predicted": p["disk"],
                       "disk_measured": m["disk"], "gaussian_predicted": p["gaussian"],
                       "gaussian_measured": m["gaussian"]})
    hidden = [Column(k, shown=False) for k in (
        "predicted_low", "predicted_high", "predicted_variance_se", "measured_variance",
        "measured_variance_se", "measured_variance_unshifted", "measured_variance_unshifted_se")]
    first = table([Column("sampler"),
                   Column("predicted_text", "predicted: [truncated, + tail bound]", csv=False),
                   Column("tail_estimate", "tail estimate", ".1e"),
                   Column("measured_text", "measured (shifted)", csv=False),
                   Column("unshifted_text", "measured (unshifted)", csv=False),
                   Column("bands", "largest bands, abs(k) in [r, r+1)"), *hidden], variance, title)
    second = table([Column("sampler"), Column("b", format=".2f"),
                    Column("disk_predicted", "disk predicted", ".2f"),
                    Column("disk_measured", "disk measured", ".2f"),
                    Column("gaussian_predicted", "Gaussian predicted", ".2f"),
                    Column("gaussian_measured", "Gaussian measured", ".2f")], slopes,
                   "Convergence predicted from the spectrum's rise P(k) ~ |k|^b at low frequency "
                   "(Pilleboue et al. 2015, table 1: RMSE slope -(1 + min(b, 1)/2)/2 on an edge, "
                   "-(1 + b/2)/2 on a smooth integrand) beside the slopes measured at 16 .. 1024 "
                   "points:")
    heading = f"Variance of the estimate of `{result['integrand']}` with {result['n']} points"
    return Report((first, second), data=result, heading=heading)
