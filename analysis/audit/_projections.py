"""Every 2D projection of a point set: its star discrepancy, and which stand out."""

from __future__ import annotations

import itertools

import numpy as np


def projections(replicates, worse=2.0):
    """{"i,j": {"star": mean star discrepancy over replicates, "flagged": bool}} for
    every pair of dimensions; a projection is flagged when its discrepancy is more than
    ``worse`` times the median over the pairs (the padded-dimension failures: one
    pair correlated or repeating while the rest are fine)."""
    from ..discrepancy import star_discrepancy_2d

    d = replicates.shape[-1]
    if d < 2:
        return {}
    stars = {f"{i},{j}": float(np.mean([star_discrepancy_2d(r[:, [i, j]]) for r in replicates]))
             for i, j in itertools.combinations(range(d), 2)}
    median = float(np.median(list(stars.values())))
    return {pair: {"star": value, "flagged": bool(d > 2 and value > worse * median)}
            for pair, value in stars.items()}
