"""Replicates: independent of each other, uniform marginals, inside [0, 1)."""

from __future__ import annotations

import numpy as np


def _test_integrals(replicates):
    """Per replicate, estimates of eight test integrands over the first two (or one)
    dimensions, four smooth Gaussian bumps and four oblique steps, (R, 8)."""
    x = replicates[..., 0]
    y = replicates[..., 1] if replicates.shape[-1] > 1 else np.full_like(x, 0.5)
    columns = []
    for cx, cy, width in ((0.4, 0.6, 0.08), (0.7, 0.2, 0.02), (0.15, 0.35, 0.2), (0.55, 0.8, 0.01)):
        columns.append(np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / width).mean(axis=1))
    for a, b in ((0.7, 0.8), (-1.3, 0.1), (2.1, 1.4), (0.35, 0.5)):
        columns.append((x + a * y < b).mean(axis=1))
    return np.stack(columns, axis=1)


def replicate_independence(replicates):
    """(independent, details): replicates must differ, and the estimates they give of
    eight test integrals must not be correlated from one replicate to the next: each
    lag-1 correlation within 4 / sqrt(R) of 0 (its standard error is about
    1 / sqrt(R): a false alarm about once in 2,000 audits of independent replicates;
    with 32 replicates a correlation above 0.71 is caught)."""
    count = len(replicates)
    identical = all(np.array_equal(replicates[0], r) for r in replicates[1:])
    estimates = _test_integrals(replicates)
    lag1 = []
    for column in estimates.T:
        centred = column - column.mean()
        denom = float(centred @ centred)
        lag1.append(0.0 if denom == 0.0 else float(centred[:-1] @ centred[1:]) / denom)
    limit = 4.0 / np.sqrt(count)
    correlated = any(abs(r) > limit for r in lag1)
    return (not identical and not correlated), {"identical": identical, "lag1": lag1,
                                                 "limit": limit}


def uniform_p(replicates):
    """Smallest over dimensions of the Kolmogorov-Smirnov p-value of the pooled
    coordinates against U(0, 1) (pooled stratified points fit better than chance, so
    only a small p-value is evidence)."""
    from scipy.stats import kstest

    pooled = replicates.reshape(-1, replicates.shape[-1])
    return float(min(kstest(column, "uniform").pvalue for column in pooled.T))


def in_unit_cube(replicates):
    return bool(np.all(replicates >= 0.0) and np.all(replicates < 1.0))
