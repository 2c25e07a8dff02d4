"""Every 2D projection of a point set: its star discrepancy and spectrum summary, and
which stand out."""

from __future__ import annotations

import itertools

import numpy as np

from ..discrepancy import star_discrepancy_2d
from ..spectrum import anisotropy, periodogram, radial_average


def spectral_summary(replicates, dims, k_max=None):
    """(low_power, anisotropy_db) of the mean periodogram of one 2D projection: the mean
    power over the annuli 1 <= |k| < sqrt(n) / 2 (white noise 1, stratified patterns far
    below), and the largest anisotropy over the annuli (dB; Lagae and Dutre 2008)."""
    n = replicates.shape[1]
    k_max = k_max or max(8, int(np.sqrt(n)))
    mean = np.mean([periodogram(r, k_max, dims=dims) for r in replicates], axis=0)
    radius, power = radial_average(mean)
    low = (radius >= 1) & (radius < max(2.0, np.sqrt(n) / 2))
    _, decibels = anisotropy(mean)
    return float(power[low].mean()), float(np.nanmax(decibels[1:]))


def projections(replicates, worse=2.0):
    """{"i,j": {"star", "low_power", "anisotropy_db", "flagged"}} for every pair of
    dimensions: the mean star discrepancy over replicates, the mean periodogram's
    low-frequency power and largest anisotropy; a projection is flagged when its
    discrepancy is more than ``worse`` times the median over the pairs (the
    padded-dimension failures: one pair correlated or repeating while the rest are
    fine)."""
    d = replicates.shape[-1]
    if d < 2:
        return {}
    out = {}
    for i, j in itertools.combinations(range(d), 2):
        low, aniso = spectral_summary(replicates, (i, j))
        out[f"{i},{j}"] = {"star": float(np.mean([star_discrepancy_2d(r[:, [i, j]]) for r in replicates])),
                           "low_power": low, "anisotropy_db": aniso}
    median = float(np.median([p["star"] for p in out.values()]))
    for p in out.values():
        p["flagged"] = bool(d > 2 and p["star"] > worse * median)
    return out
