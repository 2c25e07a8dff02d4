"""Replicates: independent of each other, uniform marginals, inside [0, 1)."""

from __future__ import annotations

from math import factorial

import numpy as np

#: false-alarm rate of the lag-1 test on independent replicates (by construction: a
#: permutation test; measured in tests/analysis/test_audit.py)
ALPHA = 1e-3
#: random orders of the replicates the permutation test compares against
PERMUTATIONS = 4999
# estimates closer than this across all replicates carry no information (summation
# rounding of one point set in different orders)
_FLAT = 1e-9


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


def _mean_lag1(estimates, orders=None):
    """(mean over columns of |lag-1 correlation|, the correlations) of estimates (R, k)
    along R, in their order or, given ``orders`` (P, R), in each of those orders ((P,),
    (P, k)). The mean and the sum of squares do not depend on the order: only the lag
    products are taken per order (a sixth of the work of reordering the estimates)."""
    centred = estimates - estimates.mean(axis=0)
    denom = (centred * centred).sum(axis=0)
    if orders is not None:
        centred = centred[orders]
    num = np.einsum("...rk,...rk->...k", centred[..., :-1, :], centred[..., 1:, :])
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(denom > 0, num / denom, 0.0)
    return np.abs(r).mean(axis=-1), r


def _same_sets(replicates):
    """Pairs (a, b) of replicates that are one point set (rows in any order), and the
    dimensions in which two replicates hold the same coordinates (in any order)."""
    count, _, dim = replicates.shape
    whole, dims = {}, set()
    pairs = []
    for r, points in enumerate(replicates):
        key = np.ascontiguousarray(points[np.lexsort(points.T[::-1])]).tobytes()
        if key in whole:
            pairs.append((whole[key], r))
        whole.setdefault(key, r)
    for d in range(dim):
        seen = {}
        for r in range(count):
            key = np.sort(replicates[r, :, d]).tobytes()
            if key in seen:
                dims.add(d)
                break
            seen[key] = r
    return pairs, sorted(dims)


def replicate_independence(replicates, rng=0):
    """(independent, details) of replicates (R, n, d).

    Three checks: no two replicates are the same point set in any order (a sampler that
    ignores its seed, or reorders one set); no dimension holds the same coordinates in
    two replicates (a scramble shared between them in that dimension); and the
    estimates of eight test integrals are not correlated from one replicate to the next:
    the mean over the integrals of |lag-1 correlation| against its distribution over
    PERMUTATIONS random orders of the replicates (a permutation test, exact for
    exchangeable replicates: a false alarm in ALPHA of the audits). It needs
    R! > 1 / ALPHA (R >= 7); below that no order of so few replicates is rare enough,
    and ``independent`` is None unless the set checks fail. Its power grows with R: a
    drift of 0.004 a replicate is caught from R = 12 on (tests), not at R = 7-10. Estimates that agree across every replicate to 1e-9 (one point set
    summed in different orders) are left out of the correlations."""
    count = len(replicates)
    pairs, shared = _same_sets(replicates)
    identical = bool(pairs) and len(pairs) == count - 1 and all(a == 0 for a, _ in pairs)
    estimates = _test_integrals(replicates)
    informative = (estimates.max(axis=0) - estimates.min(axis=0)) > _FLAT
    details = {"identical": identical, "same_sets": pairs, "shared_dimensions": shared,
               "lag1": [], "lag1_p": None, "alpha": ALPHA}
    if pairs or shared:
        return False, details
    used = estimates[:, informative]
    if used.shape[1] == 0 or factorial(count) * ALPHA <= 1:
        return None, details
    observed, r = _mean_lag1(used)
    gen = np.random.default_rng(rng)
    orders = np.argsort(gen.random((PERMUTATIONS, count)), axis=1)
    permuted, _ = _mean_lag1(used, orders)
    p = (1 + int(np.count_nonzero(permuted >= observed))) / (PERMUTATIONS + 1)
    details["lag1"] = [float(v) for v in r]
    details["lag1_p"] = p
    return p > ALPHA, details


def uniform_p(replicates):
    """Smallest over dimensions of the Kolmogorov-Smirnov p-value of the pooled
    coordinates against U(0, 1) (pooled stratified points fit better than chance, so
    only a small p-value is evidence)."""
    from scipy.stats import kstest  # on use: scipy.stats costs 0.7 s to import

    pooled = replicates.reshape(-1, replicates.shape[-1])
    return float(min(kstest(column, "uniform").pvalue for column in pooled.T))


def in_unit_cube(replicates):
    return bool(np.all(replicates >= 0.0) and np.all(replicates < 1.0))
