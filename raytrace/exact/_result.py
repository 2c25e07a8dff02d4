"""What every exact-reference route returns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Reference:
    """``image`` (rows, columns); ``bound`` per pixel, a guaranteed absolute error bound
    (0 where exact to rounding; 4 standard errors for an estimate); ``method``."""

    image: np.ndarray
    bound: np.ndarray
    exact: bool
    method: str

    @property
    def max_bound(self) -> float:
        return float(self.bound.max())
