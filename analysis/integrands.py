"""Integrands on the unit cube with exact integrals.

The 2D set is that of Christensen, Kensler and Kilpatrick 2018 (disk, triangle, step,
gaussian, bilinear), plus a random edge drawn anew every trial and a 4D edge that
couples pixel and lens coordinates; the three 4D functions of L'Ecuyer, Nakayama, Owen
and Tuffin's (2023) study of RQMC confidence intervals (``sum-ueu``, ``ind-sum-normal``,
``ridge-johnson-su``), each shifted to integral 0 as there.
"""

from __future__ import annotations

import difflib
import itertools
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np


def halfspace_volume(a, c):
    """Exact volume of ``{z in [0, 1]^d : a . z < c}`` for positive ``a``.

    Inclusion-exclusion over the cube's vertices: ``V = sum_S (-1)^|S|
    max(c - sum_{i in S} a_i, 0)^d / (d! prod a)``. Broadcasts over leading axes of
    ``a`` (..., d) and ``c`` (...).

    References
    ----------
    .. [1] D. L. Barrow, P. W. Smith, "Spline notation applied to a volume problem",
       American Mathematical Monthly 86(1), 1979.

    Examples
    --------
    >>> float(halfspace_volume([1.0, 1.0], 1.0))
    0.5
    """
    a = np.asarray(a, dtype=np.float64)
    c = np.asarray(c, dtype=np.float64)
    d = a.shape[-1]
    total = np.zeros(np.broadcast_shapes(a.shape[:-1], c.shape))
    for subset in itertools.product((0, 1), repeat=d):
        mask = np.asarray(subset, dtype=np.float64)
        total += (-1) ** sum(subset) * np.maximum(c - (a * mask).sum(-1), 0.0) ** d
    return total / (math.factorial(d) * a.prod(-1))


@dataclass(frozen=True)
class Integrand:
    """A test integrand on [0, 1)^dim with its exact integral.

    ``draw(trials, rng)`` returns ``(function, exact)``: ``function`` maps points
    ``(trials, n, dim)`` to values ``(trials, n)``, and ``exact`` is a float or one
    value per trial (the random edge draws a fresh integrand every trial).
    """

    name: str
    dim: int
    description: str
    function: Callable | None = None
    exact: float | None = None
    drawer: Callable | None = field(default=None, repr=False)

    def draw(self, trials, rng):
        if self.drawer is not None:
            return self.drawer(trials, rng)
        return self.function, self.exact


_SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def clipped_square_area(normal, offset):
    """Area of the unit square where ``normal . z < offset`` (Sutherland-Hodgman).

    ``normal`` (t, 2) and ``offset`` (t,) describe one half-plane per trial. Each square
    edge contributes its start vertex when inside and the crossing point when it
    leaves or enters; slots that contribute nothing repeat the previous point, which
    adds no area to the shoelace sum.

    Examples
    --------
    >>> float(clipped_square_area(np.array([[1.0, 1.0]]), np.array([1.0]))[0])
    0.5
    """
    normal = np.asarray(normal, dtype=np.float64)
    offset = np.asarray(offset, dtype=np.float64)
    start, end = _SQUARE, np.roll(_SQUARE, -1, axis=0)                   # (4, 2)
    s0 = normal @ start.T - offset[:, None]                              # (t, 4)
    s1 = np.roll(s0, -1, axis=1)
    inside0, inside1 = s0 < 0, s1 < 0
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(inside0 != inside1, s0 / (s0 - s1), 0.0)
    crossing = start + frac[..., None] * (end - start)                   # (t, 4, 2)
    slots = np.stack([np.broadcast_to(start, crossing.shape), crossing], axis=2)
    valid = np.stack([inside0, inside0 != inside1], axis=2)              # (t, 4, 2)
    slots, valid = slots.reshape(len(offset), 8, 2), valid.reshape(len(offset), 8)
    # Forward-fill invalid slots (cyclically) with the last valid point.
    index = np.where(valid, np.arange(8), -1)
    last_valid = np.where(valid.any(1), 7 - np.argmax(valid[:, ::-1], axis=1), 0)
    filled = np.maximum.accumulate(np.where(index < 0, -1, index), axis=1)
    filled = np.where(filled < 0, last_valid[:, None], filled)
    poly = np.take_along_axis(slots, filled[..., None], axis=1)
    x, y = poly[..., 0], poly[..., 1]
    area = 0.5 * (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)
    return np.where(valid.any(1), np.abs(area), 0.0)


def _random_edge(trials, rng):
    """A half-plane through a uniform point with a uniform orientation, per trial."""
    angle = rng.uniform(0.0, 2.0 * np.pi, trials)
    normal = np.stack([np.cos(angle), np.sin(angle)], axis=1)          # (t, 2)
    offset = (normal * rng.random((trials, 2))).sum(axis=1)            # n . p
    exact = clipped_square_area(normal, offset)

    def function(points):
        return ((points * normal[:, None, :]).sum(-1) < offset[:, None]) * 1.0

    return function, exact


_DEFOCUS = np.array([1.0, 0.35, 0.5, 0.25])     # pixel x, pixel y, lens u, lens v

# L'Ecuyer, Nakayama, Owen, Tuffin, "Confidence intervals for randomized quasi-Monte Carlo
# estimators", Proc. Winter Simulation Conference 2023, 445-456; their functions as the
# authors' data repository (pierrelecuyer/rqmc-samples-wsc23) defines them, in d = 4
# with tau = 1. With z = d^-1/2 sum_j Phi^-1(u_j), exactly a standard normal variable:
# P(z >= 1) = Phi(-1), and E sinh(z - 1) = (e^-1/2 - e^3/2) / 2 = -e^1/2 sinh(1).
_LNOT_DIM = 4
_PHI_MINUS_1 = 0.5 * math.erfc(1.0 / math.sqrt(2.0))
_JOHNSON_SU_MEAN = -math.exp(0.5) * math.sinh(1.0)


def _normal_sum(points):
    from scipy.special import ndtri  # on use: scipy.special costs 0.13 s

    u = points[..., :_LNOT_DIM]
    return ndtri(u).sum(-1) / math.sqrt(_LNOT_DIM)


INTEGRANDS = {
    "disk": Integrand("disk", 2, "quarter disk x^2 + y^2 < 2/pi (a curved edge)",
                      lambda p: ((p[..., 0]**2 + p[..., 1]**2) < 2 / math.pi) * 1.0, 0.5),
    "triangle": Integrand("triangle", 2, "y > x (a diagonal edge)",
                          lambda p: (p[..., 1] > p[..., 0]) * 1.0, 0.5),
    "step": Integrand("step", 2, "x < 1/pi (an edge along an axis)",
                      lambda p: (p[..., 0] < 1 / math.pi) * 1.0, 1 / math.pi),
    "gaussian": Integrand("gaussian", 2, "exp(-x^2 - y^2) (smooth)",
                          lambda p: np.exp(-p[..., 0]**2 - p[..., 1]**2),
                          math.pi / 4 * math.erf(1.0)**2),
    "bilinear": Integrand("bilinear", 2, "x y (smooth)", lambda p: p[..., 0] * p[..., 1], 0.25),
    "periodic": Integrand("periodic", 2, "prod_j (1 + 2 pi^2 B_2(x_j)), B_2(x) = x^2 - x + 1/6: "
                          "smooth and periodic (Fourier coefficients 1 / (h_1 h_2)^2)",
                          lambda p: np.prod(1.0 + 2.0 * math.pi ** 2 *
                                            (p[..., :2] ** 2 - p[..., :2] + 1.0 / 6.0), axis=-1),
                          1.0),
    "edge": Integrand("edge", 2, "a random half-plane, new every trial", drawer=_random_edge),
    "defocus-edge": Integrand(
        "defocus-edge", 4, "x + 0.35 y + 0.5 u + 0.25 v < 1: an edge whose image moves "
        "with the lens point (pixel x, y; lens u, v)",
        lambda p: ((p[..., :4] * _DEFOCUS).sum(-1) < 1.0) * 1.0,
        float(halfspace_volume(_DEFOCUS, 1.0))),
    "sum-ueu": Integrand(
        "sum-ueu", 4, "-4 + sum_j u_j exp(u_j), smooth (SumUeU of L'Ecuyer et al. 2023)",
        lambda p: (p[..., :4] * np.exp(p[..., :4])).sum(-1) - 4.0, 0.0),
    "ind-sum-normal": Integrand(
        "ind-sum-normal", 4, "[z >= 1] - Phi(-1), z = sum_j Phi^-1(u_j) / 2: a slanted "
        "discontinuity, two values (IndSumNormal of L'Ecuyer et al. 2023)",
        lambda p: (_normal_sum(p) >= 1.0) - _PHI_MINUS_1, 0.0),
    "ridge-johnson-su": Integrand(
        "ridge-johnson-su", 4, "sinh(z - 1) - eta, z as ind-sum-normal: a ridge with a "
        "heavy-tailed Johnson SU law (RidgeJohnsonSU of L'Ecuyer et al. 2023)",
        lambda p: np.sinh(_normal_sum(p) - 1.0) - _JOHNSON_SU_MEAN, 0.0),
}


def get_integrand(name) -> Integrand:
    try:
        return INTEGRANDS[name]
    except (KeyError, TypeError):
        close = difflib.get_close_matches(name, INTEGRANDS, n=1) if isinstance(name, str) else []
        hint = f"did you mean {close[0]}? " if close else ""
        raise ValueError(f"unknown integrand {name!r}; {hint}valid names: "
                         f"{', '.join(INTEGRANDS)}") from None
