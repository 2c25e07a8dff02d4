"""Which randomisation a point set's replicates show: none, a random shift (rotation),
an affine scramble over GF(2), Owen's nested scrambling, or unknown."""

from __future__ import annotations

import numpy as np

# digits compared: 16 survive a float32 rounding of the points (which may carry into the
# 24th digit and, rarely, above it) and still leave 10 digits below a 64-point net's 6
BITS = 16


def _words(points):
    """Each coordinate's first 16 binary digits as an unsigned integer."""
    return np.clip(np.floor(points * 2.0**BITS), 0, 2.0**BITS - 1).astype(np.uint64)


def xor_closed_fraction(points, triples=256, rng=0):
    """Fraction of random triples (i, j, k) of points whose digit-wise XOR is again a
    point of the set. A digital net under a linear (matrix) scramble and a digital
    shift is x_i = C i + s over GF(2), so x_i + x_j + x_k = x_(i+j+k): every triple
    closes. Owen's nested scrambling permutes each digit by a function of the digits
    above it, which is not linear, and almost no triple closes."""
    words = _words(points)
    n = len(words)
    rows = {row.tobytes() for row in words}
    gen = np.random.default_rng(rng)
    # three distinct points: x + x + y = y would close trivially
    picks = np.array([gen.choice(n, size=3, replace=False) for _ in range(triples)])
    closed = [((words[i] ^ words[j] ^ words[k]).tobytes() in rows) for i, j, k in picks]
    return float(np.mean(closed))


def constant_shift(a, b, tol=1e-9):
    """Whether replicate b is replicate a shifted by one vector modulo 1 (a
    Cranley-Patterson rotation), point by point."""
    shift = (b - a) % 1.0
    spread = np.abs(((shift - shift[:1]) + 0.5) % 1.0 - 0.5)
    return bool(np.all(spread <= tol))


def randomization(replicates, net_pairs):
    """'none', 'rotation', 'affine', 'owen' or 'unknown' for replicates (R, n, d) of
    one sampler. ``net_pairs`` lists the pairs of dimensions (i, j) in which every
    replicate is a base-2 (0, m, 2)-net; the scramble is read in each of them (a padded
    sampler's pairs are nets alone, not together): 'affine' when every one is closed
    under XOR, 'owen' when none is. One replicate can only show 'affine' or 'owen'."""
    first, others = replicates[0], replicates[1:]
    if len(others) and all(np.array_equal(first, other) for other in others):
        return "none"
    if len(others) and all(constant_shift(first, other) for other in others):
        return "rotation"
    if not net_pairs or replicates.shape[1] < 4:
        return "unknown"
    closed = [np.mean([xor_closed_fraction(r[:, list(pair)], rng=k) for k, r in enumerate(replicates)])
              for pair in net_pairs]
    if all(c == 1.0 for c in closed):
        return "affine"
    if all(c < 0.05 for c in closed):
        return "owen"
    return "unknown"
