"""Poisson-disk points: Bridson's dart throwing (compiled), thinned to exactly n."""

from __future__ import annotations

import math

import numpy as np

from .._validate import as_generator, check_batch, check_int, finish

# 0.7 of the hexagonal spacing saturates the square with ~1.1 n points in 2D.
RADIUS_FACTOR = 0.7 * math.sqrt(2.0 / math.sqrt(3.0))
CANDIDATES = 30                 # Bridson's k: tries around an active point before it retires


def start_radius(n: int, dim: int) -> float:
    """The first saturation radius, ``0.7 * sqrt(2 / sqrt(3)) * n**(-1/dim)``."""
    return RADIUS_FACTOR * n ** (-1.0 / dim)


def poisson_draws(gen: np.random.Generator, count: int, n: int, dim: int) -> np.ndarray:
    """Everything `poisson` takes from ``gen``: one uint64 seed per pattern (count,)."""
    return gen.integers(0, 2**64, size=count, dtype=np.uint64)


def poisson_build(seeds: np.ndarray, n: int, dim: int, *, mode: int = -1) -> np.ndarray:
    """`poisson`'s patterns (count, n, dim) from its seeds. ``mode`` 0 finds neighbours
    by comparing with every point, 1 in the background grid, -1 (default) picks; all
    three give the same bytes."""
    from .poisson_kernel import poisson_patterns

    return poisson_patterns(seeds, n, dim, start_radius(n, dim), CANDIDATES, mode)


def saturated(n: int, dim: int = 2, *, rng=None, radius: float | None = None, mode: int = -1):
    """The saturated set `poisson` thins (its first pattern for the same ``rng``), before
    thinning: (points (m, dim), radius), m >= n, every pair at least ``radius`` apart.

    With ``radius`` given, one saturation at that radius, never shrunk (its neighbour
    search chosen as for n = 0 unless ``mode`` says: the grid in 1D and 2D only).
    """
    from .poisson_kernel import saturated_set

    seed = poisson_draws(as_generator(rng), 1, n, dim)[0]
    if radius is None:
        return saturated_set(seed, n, dim, start_radius(n, dim), CANDIDATES, mode)
    return saturated_set(seed, 0, dim, float(radius), CANDIDATES, mode)


def thin_reference(points: np.ndarray, n: int) -> np.ndarray:
    """The numpy reference of the compiled thinning: ``points`` cut to n in rounds,
    closest pairs first (scipy's cKDTree finds each point's nearest neighbour), in
    their order."""
    from scipy.spatial import cKDTree

    while len(points) > n:
        excess = len(points) - n
        dist, nearest = cKDTree(points).query(points, k=2)
        nearest, dist = nearest[:, 1], dist[:, 1]
        own = np.arange(len(points))
        # Of two mutual nearest neighbours only one is a candidate, so a round never
        # opens a hole by removing both points of the closest pair.
        candidate = (nearest[nearest] != own) | (own < nearest)
        order = own[candidate][np.argsort(dist[candidate], kind="stable")]
        drop = order[: max(1, min(excess, len(order) // 4))]
        points = np.delete(points, drop, axis=0)
    return points


def poisson(n, dim=2, *, rng=None, batch=None):
    """Poisson-disk (blue-noise) points with exactly ``n`` points.

    Bridson's dart throwing [1]_ saturates the unit cube at radius ``0.7 *
    sqrt(2 / sqrt(3)) * n**(-1/dim)`` (0.7 of the hexagonal spacing in 2D, which gives
    about 1.1 n points), shrinking the radius by 10 % until at least n points fit: a
    random active point proposes up to k = 30 uniform points of the annulus
    [r, 2r) around it, the first at least r from every point (looked up in a background
    grid of cells of side r / sqrt(d)) joins the active list, and a point whose k
    proposals all fail retires. The surplus is removed in rounds, closest pairs first
    (one point per pair), and the points are returned in random order. Every pair
    stays at least the saturation radius apart, as in Cook's Poisson-disk
    distribution [2]_.

    The sampler is samplab's own numba kernel (`samplers.families.poisson_kernel`, compiled and
    cached on first use) for every ``dim``: where the cells around a point would
    outnumber the points (3D below n = 125, 4D below 2401, 5D below 16807, ...)
    neighbours are found by comparison with every point instead of the grid, with the
    same result. scipy's ``qmc.PoissonDisk.fill_space`` is its test oracle. The
    generator gives one 64-bit seed per pattern, from which SplitMix64 [3]_ draws
    everything else, so a seed gives the same bytes in every process.

    Parameters
    ----------
    n : int
        Points per pattern, ``n >= 1``.
    dim : int, optional
        Dimensions, ``dim >= 1``.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    batch : int, optional
        Number of independent patterns; ``None`` returns one. Patterns are made one
        after another in one compiled call: about 2 ms each for n = 256 in 2D.

    Returns
    -------
    ndarray
        ``(n, dim)`` float64 in [0, 1), or ``(batch, n, dim)``.

    Notes
    -----
    The square is not a torus: points crowd slightly towards its edges, so the
    point density is not uniform and pixel estimates are biased by a small amount.

    References
    ----------
    .. [1] R. Bridson, "Fast Poisson disk sampling in arbitrary dimensions",
       SIGGRAPH sketches, 2007.
    .. [2] R. L. Cook, "Stochastic sampling in computer graphics", ACM Transactions on
       Graphics 5(1), 1986.
    .. [3] G. L. Steele, D. Lea, C. H. Flood, "Fast splittable pseudorandom number
       generators", OOPSLA 2014.

    Examples
    --------
    >>> poisson(32, rng=0).shape
    (32, 2)
    >>> from scipy.spatial.distance import pdist
    >>> radius = 0.7 * (2 / 3**0.5) ** 0.5 / 16        # the first radius for n = 256
    >>> bool(pdist(poisson(256, rng=0)).min() >= radius)
    True
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    gen = as_generator(rng)
    points = poisson_build(poisson_draws(gen, batch or 1, n, dim), n, dim)
    return finish(points, batch)
