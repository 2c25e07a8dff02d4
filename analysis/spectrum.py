"""Exact periodograms of point sets, radial averages and anisotropy."""

from __future__ import annotations

import math

import numpy as np

import samplers
from samplers import as_generator, check_int

# Complex exponentials per chunk of patterns (patterns x points x frequencies).
_CHUNK_ELEMENTS = 1 << 22


def _check_k_max(k_max) -> int:
    return check_int(k_max, "k_max", minimum=1)


def _project(points, dims) -> np.ndarray:
    points = np.asarray(points, dtype=np.float64)
    if points.ndim not in (2, 3) or points.shape[-2] < 1:
        raise ValueError(f"points must have shape (n, d) or (trials, n, d), got {points.shape}")
    dims = tuple(dims)
    if len(dims) != 2 or not all(0 <= d < points.shape[-1] for d in dims):
        raise ValueError(f"dims must name two of the {points.shape[-1]} dimensions, got {dims}")
    return points[..., list(dims)]


def _phases(x: np.ndarray, k_max: int) -> np.ndarray:
    """exp(-2 pi i k x) for k = 0 .. k_max, shape x.shape + (k_max + 1,).

    k = block * a + b, so two short tables of complex exponentials and one product
    replace k_max + 1 exponentials per point (a product of unit numbers keeps
    double precision).
    """
    block = int(np.ceil(np.sqrt(k_max + 1)))
    low = np.exp(-2j * np.pi * x[..., None] * np.arange(block))
    high = np.exp(-2j * np.pi * x[..., None] * (block * np.arange(-(-(k_max + 1) // block))))
    table = high[..., :, None] * low[..., None, :]
    return table.reshape(x.shape + (-1,))[..., : k_max + 1]


def _power(xy: np.ndarray, k_max: int, checkpoint=None) -> np.ndarray:
    """|sum_j exp(-2 pi i k . x_j)|^2 / n for stacked patterns (t, n, 2) -> (t, K, K);
    ``checkpoint()``, if given, is called before each chunk of points."""
    t, n = xy.shape[0], xy.shape[-2]
    # Points in chunks, so a large pattern never holds all its exponentials at once.
    step = max(1, _CHUNK_ELEMENTS // (t * (2 * k_max + 1)))
    s = np.zeros((t, k_max + 1, 2 * k_max + 1), dtype=np.complex128)
    for start in range(0, n, step):
        if checkpoint is not None:
            checkpoint()
        part = xy[:, start:start + step]
        # Real points: S(-k) = conj(S(k)), so kx >= 0 suffices; the rest is mirrored.
        ex = _phases(part[..., 0], k_max)                        # (t, chunk, k_max + 1)
        ey_pos = _phases(part[..., 1], k_max)
        ey = np.concatenate([np.conj(ey_pos[..., :0:-1]), ey_pos], axis=-1)   # ky = -K .. K
        s += np.matmul(ex.transpose(0, 2, 1), ey)                # (t, k_max + 1, 2K + 1)
    p_half = (s.real**2 + s.imag**2) / n
    out = np.empty((xy.shape[0], 2 * k_max + 1, 2 * k_max + 1))
    out[:, k_max:] = p_half
    out[:, :k_max] = p_half[:, :0:-1, ::-1]                      # P(-kx, -ky) = P(kx, ky)
    return out


def periodogram(points, k_max, *, dims=(0, 1)):
    """Exact periodogram of one point set (or of each of a stack) on the integer
    frequencies [-k_max, k_max]^2.

    ``P(k) = |sum_j exp(-2 pi i k . x_j)|^2 / N``, so ``P(0) = N`` and white noise has
    ``E[P(k)] = 1`` for ``k != 0``. Computed from the separable exponentials as one
    complex matrix product, using the symmetry ``P(-k) = P(k)`` of real point sets.

    Parameters
    ----------
    points : array_like, shape (n, d) or (t, n, d)
        The point set, or ``t`` of them; only the two dimensions ``dims`` are used.
    k_max : int
        Largest frequency along each axis, ``>= 1``.
    dims : pair of int, optional
        Dimensions projected on (``(0, 2)``: pixel x against lens u).

    Returns
    -------
    ndarray, shape (2 k_max + 1, 2 k_max + 1), or (t, ...) for a stack
        Indexed ``[kx + k_max, ky + k_max]``.

    References
    ----------
    .. [1] D. P. Mitchell, "Generating antialiased images at low sampling densities",
       SIGGRAPH 1987; A. Lagae, P. Dutre, "A comparison of methods for generating
       Poisson disk distributions", Computer Graphics Forum 27(1), 2008.

    Examples
    --------
    >>> p = periodogram([[0.0, 0.0], [0.5, 0.5]], 1)
    >>> p.round(12).tolist()
    [[2.0, 0.0, 2.0], [0.0, 2.0, 0.0], [2.0, 0.0, 2.0]]
    """
    k_max = _check_k_max(k_max)
    xy = _project(points, dims)
    return _power(xy[None], k_max)[0] if xy.ndim == 2 else _power(xy, k_max)


def mean_periodogram(sampler, n, trials, k_max, *, rng=None, dims=(0, 1), dim=None,
                     checkpoint=None):
    """Mean periodogram of ``trials`` independent patterns of a sampler.

    Parameters
    ----------
    sampler : str or callable
        A name from `samplers.names` or a sampler function.
    n, trials, k_max : int
        Points per pattern, number of patterns (``>= 1``), largest frequency.
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    dims : pair of int, optional
        Dimensions projected on.
    dim : int, optional
        Dimensions drawn (default: the sampler's own, at least ``max(dims) + 1``).
    checkpoint : callable, optional
        Called before each chunk of 2**22 exponentials (a few tens of ms); it stops the
        work by raising (the explorer's newer request replacing an older one).

    Returns
    -------
    ndarray, shape (2 k_max + 1, 2 k_max + 1)

    Examples
    --------
    >>> p = mean_periodogram("uniform", 64, 200, 4, rng=0)
    >>> p[4, 4], round(float(np.delete(p.ravel(), 40).mean()), 1)
    (np.float64(64.0), 1.0)
    """
    fn = samplers.resolve(sampler)
    trials, k_max = check_int(trials, "trials"), _check_k_max(k_max)
    if dim is None:
        default = fn.default_dim
        dim = max(default, max(dims) + 1)
    gen = as_generator(rng)
    total = np.zeros((2 * k_max + 1, 2 * k_max + 1))
    chunk = max(1, _CHUNK_ELEMENTS // (check_int(n, "n") * (2 * k_max + 1)))
    done = 0
    while done < trials:
        count = min(chunk, trials - done)
        xy = _project(fn(n, dim, rng=gen, batch=count), dims)
        total += _power(xy, k_max, checkpoint).sum(axis=0)
        done += count
    return total / trials


def _lattice_radii(P):
    """|k| of every frequency of a (2 k_max + 1)^2 periodogram, with k_max."""
    P = np.asarray(P, dtype=np.float64)
    k_max = (P.shape[0] - 1) // 2
    if P.ndim != 2 or P.shape[0] != P.shape[1] or P.shape[0] != 2 * k_max + 1:
        raise ValueError(f"P must be a square (2 k_max + 1) array, got shape {P.shape}")
    k = np.arange(-k_max, k_max + 1)
    return P, np.hypot(k[:, None], k[None, :]), k_max


def _ring_stats(P):
    """Annulus index of every frequency inside the largest full ring, with counts.

    Returns ``(values, ring, counts)`` over the frequencies with ``|k| < k_max + 1``.
    """
    P, radius, k_max = _lattice_radii(P)
    ring = np.floor(radius).astype(int).ravel()
    keep = ring <= k_max
    ring = ring[keep]
    return P.ravel()[keep], ring, np.bincount(ring, minlength=k_max + 1)


FREQUENCY_UNITS = ("integer", "psa", "utk")


def frequency_scale(n, units):
    """Integer frequency per unit of ``units`` for ``n`` points: PSA's 1.0 is sqrt(N)/2
    (the Nyquist frequency of a sqrt(N) x sqrt(N) grid), UTK's 1.0 is sqrt(N)."""
    if units not in FREQUENCY_UNITS:
        raise ValueError(f"units must be one of {FREQUENCY_UNITS}, got {units!r}")
    return {"integer": 1.0, "psa": math.sqrt(n) / 2.0, "utk": math.sqrt(n)}[units]


def radial_average(P, *, n=None, units="integer"):
    """Mean of ``P`` over annuli ``|k|`` in ``[r, r + 1)``, r = 0 .. k_max.

    Only complete annuli (r + 1 <= k_max + 1) are returned, so no annulus is cut
    by the square frequency window. With ``n`` (points per pattern) and
    ``units='psa'`` or ``'utk'`` the radii are returned in that toolkit's unit.

    Returns
    -------
    r : ndarray of int
    mean : ndarray

    Examples
    --------
    >>> r, m = radial_average(np.ones((9, 9)))
    >>> r.tolist(), m.tolist()
    ([0, 1, 2, 3, 4], [1.0, 1.0, 1.0, 1.0, 1.0])
    """
    values, ring, counts = _ring_stats(P)
    if units != "integer" and n is None:
        raise ValueError(f"units={units!r} needs n, the number of points per pattern")
    r = np.arange(len(counts))
    if units != "integer":
        r = r / frequency_scale(n, units)
    return r, np.bincount(ring, weights=values, minlength=len(counts)) / counts


def anisotropy(P):
    """Per annulus ``var(P) / mean(P)^2`` in dB (Lagae and Dutre 2008).

    A flat random spectrum averaged over T patterns sits near ``-10 log10(T)`` dB;
    structure along particular directions shows as peaks. The centre annulus holds
    one frequency and has no variance: it is returned as NaN.

    Returns
    -------
    r : ndarray of int
    decibels : ndarray

    References
    ----------
    .. [1] A. Lagae, P. Dutre, "A comparison of methods for generating Poisson disk
       distributions", Computer Graphics Forum 27(1), 2008.
    """
    values, ring, counts = _ring_stats(P)
    size = len(counts)
    mean = np.bincount(ring, weights=values, minlength=size) / counts
    second = np.bincount(ring, weights=values**2, minlength=size) / counts
    with np.errstate(divide="ignore", invalid="ignore"):
        variance = (second - mean**2) * counts / np.maximum(counts - 1, 1)   # sample variance
        decibels = 10.0 * np.log10(variance / mean**2)
    decibels[counts < 2] = np.nan
    return np.arange(size), decibels


def cumulative_power(P):
    """Mean power C(nu) over the frequencies 0 < |k| <= nu, at every radius nu where
    the disc gains frequencies, up to the largest complete disc (nu <= k_max).

    The DC term (power N) is left out, so white noise has C = 1 at every radius and a
    pattern without low-frequency energy stays near 0 until its first peak.

    Returns
    -------
    radii, mean : ndarray
        Distinct radii, increasing, and C at each.

    Examples
    --------
    >>> r, c = cumulative_power(np.ones((5, 5)))
    >>> r.round(3).tolist(), c.tolist()
    ([1.0, 1.414, 2.0], [1.0, 1.0, 1.0])
    """
    P, radius, k_max = _lattice_radii(P)
    keep = (radius > 0) & (radius <= k_max)
    order = np.argsort(radius[keep], kind="stable")
    r, p = radius[keep][order], P[keep][order]
    # one entry per distinct radius: the last frequency of each run of equal |k|
    last = np.flatnonzero(np.append(np.diff(r) > 1e-9, True))
    return r[last], np.cumsum(p)[last] / (last + 1)


def effective_nyquist(P, n, *, units="psa"):
    """PSA's effective Nyquist frequency of a (mean) periodogram of ``n``-point patterns.

    Heck, Schlömer and Deussen's definition, as PSA computes it: take the cumulative
    mean power C(nu) (`cumulative_power`); find the first radius nu* >= sqrt(N)/2 where
    C exceeds 0.5; the effective Nyquist frequency is half of the largest radius below
    nu* up to which C stays under 0.1. Here C is the exact step function of the lattice
    frequencies, so "the largest radius" is the radius at which C first reaches 0.1
    (PSA reads it off a curve sampled every sqrt(N)/200). A sqrt(N) x sqrt(N) grid has
    no power inside |k| < sqrt(N) and scores exactly 1 in PSA's unit; white noise,
    whose C is about 1 everywhere, scores 0.

    Parameters
    ----------
    P : ndarray, shape (2 k_max + 1, 2 k_max + 1)
        From `periodogram` or `mean_periodogram`; ``k_max`` should reach the first
        peak (about sqrt(N) for blue noise, more for near-regular patterns).
    n : int
        Points per pattern.
    units : {'psa', 'utk', 'integer'}, optional
        Unit of the result (see `frequency_scale`).

    Returns
    -------
    float
        NaN when C never exceeds 0.5 inside the frequency window (raise ``k_max``).

    References
    ----------
    .. [1] D. Heck, T. Schlömer, O. Deussen, "Blue noise sampling with controlled
       aliasing", ACM Transactions on Graphics 32(3), 2013 (section 3.3).
    .. [2] T. Schlömer, D. Heck, "PSA: point set analysis", statistics.cpp
       (``EffectiveNyquist``), 2012.

    Examples
    --------
    >>> m = 8
    >>> grid = (np.stack(np.meshgrid(np.arange(m), np.arange(m)), -1).reshape(-1, 2) + 0.5) / m
    >>> float(effective_nyquist(periodogram(grid, 2 * m), m * m))
    1.0
    """
    n = check_int(n, "n")
    radii, mean = cumulative_power(P)
    start = np.flatnonzero((radii >= math.sqrt(n) / 2) & (mean > 0.5))
    if not len(start):
        return float("nan")
    below = np.flatnonzero(mean[: start[0]] < 0.1)
    if not len(below):
        return 0.0
    return float(radii[below[-1] + 1] / 2 / frequency_scale(n, units))


def oscillation(P, n, *, units="psa"):
    """PSA's oscillation metric: ten times the area-weighted RMS deviation of the radial
    power from 1, over ten Nyquist widths past the first frequency where it reaches 0.98.

    With the radial power in annuli of width 1 (`radial_average`, DC left out), nu_osc
    is the inner radius of the first annulus whose mean is at least 0.98, and

        Omega = 10 sqrt( sum_r count_r (P_r - 1)^2 / sum_r count_r )

    over the annuli inside [nu_osc, nu_osc + 10 sqrt(N)/2), count_r being the number
    of lattice frequencies in annulus r (its area). A flat spectrum scores 0; the
    average of T white-noise periodograms scores about 10 sqrt(2 R / (T A)) (R annuli,
    A frequencies: each annulus mean has variance 2 / (count_r T), since P(k) = P(-k)),
    the noise floor against which patterns are compared.

    Parameters
    ----------
    P : ndarray, shape (2 k_max + 1, 2 k_max + 1)
        From `periodogram` or `mean_periodogram`; the full window needs
        ``k_max + 1 >= nu_osc + 5 sqrt(N)`` (about ``6 sqrt(N)``).
    n : int
        Points per pattern.
    units : {'psa', 'utk', 'integer'}, optional
        Unit of the returned ``nu_osc``.

    Returns
    -------
    dict
        ``oscillation`` (Omega), ``nu_osc``, and ``window_complete`` (False when the
        window was cut by ``k_max``: then Omega covers less than PSA's ten widths).
        Omega is NaN when the radial power never reaches 0.98.

    References
    ----------
    .. [1] D. Heck, T. Schlömer, O. Deussen, "Blue noise sampling with controlled
       aliasing", ACM Transactions on Graphics 32(3), 2013 (section 3.3).
    .. [2] T. Schlömer, D. Heck, "PSA: point set analysis", statistics.cpp
       (``OscillationsMetric``), 2012.

    Examples
    --------
    >>> oscillation(np.ones((101, 101)), 16)["oscillation"]
    0.0
    """
    n = check_int(n, "n")
    values, ring, counts = _ring_stats(P)
    mean = np.bincount(ring, weights=values, minlength=len(counts)) / counts
    reach = np.flatnonzero(mean[1:] >= 0.98)
    if not len(reach):
        return {"oscillation": float("nan"), "nu_osc": float("nan"), "window_complete": False}
    x0 = int(reach[0]) + 1
    wanted = x0 + 5.0 * math.sqrt(n)
    r = np.arange(len(counts))
    inside = (r >= x0) & (r + 1 <= wanted)
    deviation = np.sum(counts[inside] * (mean[inside] - 1.0) ** 2) / np.sum(counts[inside])
    return {"oscillation": float(10.0 * math.sqrt(deviation)),
            "nu_osc": x0 / frequency_scale(n, units),
            "window_complete": bool(wanted <= len(counts))}
