"""Error metrics of repeated renders against an exact reference (pure functions)."""

from __future__ import annotations

import math

import numpy as np


def lag1_autocorrelation(error):
    """Lag-1 spatial autocorrelation of one error image (rows, columns).

    The mean product of centred values over horizontal and vertical neighbour pairs,
    divided by their variance: about 0 for white error, near 1 for blotches.
    Returns NaN for an image with no spread.
    """
    e = np.asarray(error, dtype=np.float64)
    e = e - e.mean()
    variance = np.mean(e * e)
    if variance == 0 or e.size < 2:
        return math.nan
    pairs = []
    if e.shape[1] > 1:
        pairs.append(np.mean(e[:, :-1] * e[:, 1:]))
    if e.shape[0] > 1:
        pairs.append(np.mean(e[:-1, :] * e[1:, :]))
    return float(np.mean(pairs) / variance)


def error_metrics(images, reference):
    """Metrics of ``images`` (trials, rows, columns) against ``reference`` (rows, columns).

    Returns
    -------
    dict
        ``rmse`` (mean over trials of each trial's RMSE) and ``rmse_se``; ``mse`` (mean
        over trials); ``mae``; ``max_abs`` (mean over trials of the largest pixel
        error: the "pops"); ``bias`` (mean over pixels of the signed error averaged
        over trials) and ``bias_se`` (from the spread of the per-trial mean errors);
        ``variance`` (per-pixel variance across trials, ddof 1, mean over pixels);
        ``error_autocorr`` (lag-1 autocorrelation of each error image, mean over trials).

    Examples
    --------
    >>> m = error_metrics(np.array([[[1.0, 0.0]], [[0.0, 1.0]]]), np.array([[0.5, 0.5]]))
    >>> m["rmse"], m["bias"], m["max_abs"], m["variance"]
    (0.5, 0.0, 0.5, 0.5)
    """
    images = np.asarray(images, dtype=np.float64)
    if images.ndim != 3 or images.shape[0] < 2 or images.shape[1:] != np.shape(reference):
        raise ValueError(f"images must be (trials >= 2, rows, columns) matching the reference "
                         f"{np.shape(reference)}, got {images.shape}")
    errors = images - reference
    trials = len(errors)
    per_trial_mse = np.mean(errors**2, axis=(1, 2))
    per_trial_rmse = np.sqrt(per_trial_mse)
    per_trial_bias = errors.mean(axis=(1, 2))
    return {
        "rmse": float(per_trial_rmse.mean()),
        "rmse_se": float(per_trial_rmse.std(ddof=1) / math.sqrt(trials)),
        "mse": float(per_trial_mse.mean()),
        "mae": float(np.abs(errors).mean()),
        "max_abs": float(np.abs(errors).max(axis=(1, 2)).mean()),
        "bias": float(per_trial_bias.mean()),
        "bias_se": float(per_trial_bias.std(ddof=1) / math.sqrt(trials)),
        "variance": float(errors.var(axis=0, ddof=1).mean()),
        "error_autocorr": _defined_mean([lag1_autocorrelation(e) for e in errors]),
    }


def _defined_mean(values):
    """The mean of the values that are not NaN; NaN when none is (a 1 x 1 image, or errors
    all zero, have no lag-1 autocorrelation), without numpy's "Mean of empty slice"."""
    defined = [v for v in values if not math.isnan(v)]
    return float(np.mean(defined)) if defined else math.nan


def pixel_lens_correlation(samples):
    """Largest |Pearson r| between a pixel coordinate and a lens coordinate.

    ``samples`` (pixels, spp, d) with dimensions 0, 1 the pixel offsets and 2, 3 the
    lens; pooled over pixels. NaN when there is no lens.
    """
    samples = np.asarray(samples)
    if samples.shape[-1] < 4:
        return math.nan
    flat = samples.reshape(-1, samples.shape[-1])
    r = np.corrcoef(flat[:, :4], rowvar=False)
    return float(np.max(np.abs(r[:2, 2:4])))
