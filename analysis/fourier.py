"""Fourier coefficients on the unit torus of the 2D integrands of `analysis.integrands`.

``f^(k) = int_[0,1)^2 f(x) exp(-2 pi i k . x) dx`` on the integer frequencies
[-K, K]^2: closed forms for the separable integrands (the axis step, the Gaussian
through the error function of a complex argument, the bilinear product) and, for the
regions bounded by a curve (the quarter disk, the triangle), the inner integral in
closed form and the outer one by Gauss-Legendre quadrature in a variable that makes
the boundary smooth. `energy` gives the integral of f^2 (Parseval: the sum of all
|f^(k)|^2), from which the part beyond K follows.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

FOURIER_INTEGRANDS = ("disk", "triangle", "step", "gaussian", "bilinear")
_QUADRATURE = 400


def _interval(k, a, b):
    """int_a^b exp(-2 pi i k x) dx for integer arrays k (a, b may be arrays too)."""
    k = np.asarray(k, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = (np.exp(-2j * np.pi * k * a) - np.exp(-2j * np.pi * k * b)) / (2j * np.pi * k)
    return np.where(k == 0, np.asarray(b, dtype=np.float64) - a, value)


def _gaussian_1d(k):
    """int_0^1 exp(-x^2 - 2 pi i k x) dx, through the Faddeeva function w (stable for
    every k): with a = i pi k it is sqrt(pi)/2 (w(i a) - exp(-1 - 2 a) w(i (1 + a))),
    the form exp(-pi^2 k^2) sqrt(pi)/2 (erf(1 + a) - erf(a)) takes without overflow."""
    from scipy.special import wofz  # on use: scipy.special costs 0.13 s

    a = 1j * np.pi * np.asarray(k, dtype=np.float64)
    return (math.sqrt(math.pi) / 2.0) * (wofz(1j * a) - np.exp(-1.0 - 2.0 * a) * wofz(1j * (1.0 + a)))


def _bilinear_1d(k):
    """int_0^1 x exp(-2 pi i k x) dx: 1/2 at k = 0, i / (2 pi k) else."""
    k = np.asarray(k, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(k == 0, 0.5 + 0j, 1j / (2.0 * np.pi * k))


def _between(ks, x, weights, low, high):
    """[k1, k2] -> sum over quadrature nodes x of weights exp(-2 pi i k1 x) times
    int_low(x)^high(x) exp(-2 pi i k2 y) dy: one matrix product, the x and y factors
    being separate."""
    outer = np.exp(-2j * np.pi * np.multiply.outer(ks, x))                    # (G, q)
    inner = _interval(ks[:, None], low[None, :], high[None, :])               # (G, q)
    return (outer * weights) @ inner.T


@lru_cache(maxsize=1)
def _legendre():
    return np.polynomial.legendre.leggauss(_QUADRATURE)


def coefficients(name, k_max):
    """f^(k) for k in [-k_max, k_max]^2, complex (2 k_max + 1, 2 k_max + 1), indexed
    [k1 + k_max, k2 + k_max] (k1 along x, k2 along y)."""
    if name not in FOURIER_INTEGRANDS:
        raise ValueError(f"integrand must be one of {FOURIER_INTEGRANDS} for Fourier "
                         f"coefficients, got {name!r}")
    ks = np.arange(-k_max, k_max + 1)
    if name == "step":
        return _interval(ks, 0.0, 1.0 / math.pi)[:, None] * (ks == 0)[None, :]
    if name == "gaussian":
        g = _gaussian_1d(ks)
        return g[:, None] * g[None, :]
    if name == "bilinear":
        h = _bilinear_1d(ks)
        return h[:, None] * h[None, :]
    nodes, weights = _legendre()
    if name == "triangle":                          # y in (x, 1): x = (1 + t) / 2
        x = (nodes + 1.0) / 2.0
        w = weights / 2.0
        return _between(ks, x, w, x, np.ones_like(x))
    # quarter disk x^2 + y^2 < r^2: x = r sin(theta), y in (0, r cos(theta)), smooth in theta
    r = math.sqrt(2.0 / math.pi)
    theta = (nodes + 1.0) * (math.pi / 4.0)
    x = r * np.sin(theta)
    w = weights * (math.pi / 4.0) * r * np.cos(theta)
    return _between(ks, x, w, np.zeros_like(x), r * np.cos(theta))


def energy(name):
    """int f^2 over the unit square (= sum of all |f^(k)|^2)."""
    from scipy.special import erf  # on use: scipy.special costs 0.13 s

    if name in ("disk", "triangle", "step"):     # indicators: f^2 = f
        return {"disk": 0.5, "triangle": 0.5, "step": 1.0 / math.pi}[name]
    if name == "gaussian":
        return (math.sqrt(math.pi / 8.0) * erf(math.sqrt(2.0))) ** 2
    if name == "bilinear":
        return 1.0 / 9.0
    raise ValueError(f"integrand must be one of {FOURIER_INTEGRANDS}, got {name!r}")
