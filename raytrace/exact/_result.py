"""What every exact-reference route returns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Reference:
    """A reference image and its per-pixel error bound.

    ``image`` (rows, columns); ``bound`` per pixel, an absolute error bound: 0 where
    exact to rounding; a deterministic bound where a route truncates (the pinhole
    checkerboard's far band); for the fallback estimate a statistical one, holding with
    probability ``confidence`` per pixel (``confidence`` is None for deterministic
    bounds); ``exact`` when every bound is 0; ``method`` names the route.
    """

    image: np.ndarray
    bound: np.ndarray
    exact: bool
    method: str
    confidence: float | None = None

    @property
    def max_bound(self) -> float:
        return float(self.bound.max())

    @property
    def bound_kind(self) -> str:
        """'exact', 'deterministic' or 'statistical'."""
        if self.exact:
            return "exact"
        return "deterministic" if self.confidence is None else "statistical"
