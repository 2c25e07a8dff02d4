"""Blue-noise dithering: void-and-cluster masks (Ulichney 1993) and the sampler that
shifts one pattern per pixel by them (Georgiev and Fajardo 2016)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .owen import sobol_owen
from .._source import CompiledForm
from .._validate import ONE_MINUS, as_generator, check_batch, check_int, check_pixels

MASK_SIDE = 64
_SIGMA = 1.5


def _kernel(side, sigma=_SIGMA):
    """The toroidal Gaussian energy kernel, centred on pixel (0, 0)."""
    d = np.minimum(np.arange(side), side - np.arange(side)).astype(np.float64)
    return np.exp(-(d[:, None] ** 2 + d[None, :] ** 2) / (2.0 * sigma**2))


@lru_cache(maxsize=8)
def void_and_cluster(side=MASK_SIDE, seed=0):
    """A (side, side) blue-noise threshold mask: every rank 0 .. side^2 - 1 once, as
    (rank + 0.5) / side^2, by Ulichney's void-and-cluster method: a random initial
    pattern relaxed by moving its tightest cluster into its largest void until that
    changes nothing, its ones ranked by removing tightest clusters, then every other
    pixel by filling the largest void (the Gaussian energy, sigma 1.5 pixels,
    wraps around). Read-only, cached per (side, seed).

    References
    ----------
    .. [1] R. Ulichney, "The void-and-cluster method for dither array generation",
       Proc. SPIE 1913, 1993.
    """
    size = side * side
    kernel = _kernel(side)
    spectrum = np.fft.rfft2(kernel)

    def energy_of(pattern):
        return np.fft.irfft2(np.fft.rfft2(pattern) * spectrum, s=(side, side))

    def shifted(index):
        return np.roll(kernel, (index // side, index % side), axis=(0, 1)).ravel()

    gen = np.random.default_rng(seed)
    pattern = np.zeros(size)
    pattern[gen.choice(size, size // 10, replace=False)] = 1.0
    energy = energy_of(pattern.reshape(side, side)).ravel()
    for _ in range(size):                              # relax: cluster -> void
        cluster = int(np.argmax(np.where(pattern == 1.0, energy, -np.inf)))
        pattern[cluster] = 0.0
        energy -= shifted(cluster)
        void = int(np.argmin(np.where(pattern == 0.0, energy, np.inf)))
        pattern[void] = 1.0
        energy += shifted(void)
        if void == cluster:
            break
    rank = np.zeros(size, dtype=np.int64)
    ones = int(pattern.sum())
    work, work_energy = pattern.copy(), energy.copy()
    for r in range(ones - 1, -1, -1):                 # rank the prototype's ones
        cluster = int(np.argmax(np.where(work == 1.0, work_energy, -np.inf)))
        work[cluster] = 0.0
        work_energy -= shifted(cluster)
        rank[cluster] = r
    for r in range(ones, size):                       # fill the voids, largest first
        void = int(np.argmin(np.where(pattern == 0.0, energy, np.inf)))
        pattern[void] = 1.0
        energy += shifted(void)
        rank[void] = r
    mask = ((rank + 0.5) / size).reshape(side, side)
    mask.setflags(write=False)
    return mask


def dithered(n, dim=2, *, rng=None, batch=None, pixels=None, resolution=None):
    """One Owen-scrambled Sobol pattern for the whole image, shifted toroidally in each
    pixel by blue-noise masks (one void-and-cluster mask per dimension, offset at random
    per image): neighbouring pixels take very different shifts, so where they integrate
    nearly the same function their errors cancel.

    Parameters
    ----------
    n : int
        Samples per pixel.
    dim : int, optional
    rng : {None, int, SeedSequence, Generator}, optional
        The image's seed: every pixel of one image must be drawn with the same one.
    batch : int, optional
        Number of pixels; ``None`` returns one.
    pixels : array_like of int, shape (batch, 2), optional
        Pixel (column, row) of each pattern (default: row by row on a 64-wide tile).
    resolution : (columns, rows), optional
        Unused (the masks tile the screen); accepted like every screen sampler's.

    References
    ----------
    .. [1] I. Georgiev, M. Fajardo, "Blue-noise dithered sampling", SIGGRAPH Talks, 2016.
    .. [2] R. Ulichney, "The void-and-cluster method for dither array generation", 1993.

    Examples
    --------
    >>> p = dithered(4, rng=0, batch=3)
    >>> p.shape
    (3, 4, 2)
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    count = batch or 1
    pixels = _dithered_pixels(count, pixels)
    base, offsets = _dithered_draws(rng, n, dim)
    shifts = np.empty((count, dim))
    for d in range(dim):
        mask = void_and_cluster(MASK_SIDE, seed=d)
        shifts[:, d] = mask[(pixels[:, 1] + offsets[d, 1]) % MASK_SIDE,
                            (pixels[:, 0] + offsets[d, 0]) % MASK_SIDE]
    points = np.minimum((base[None, :, :] + shifts[:, None, :]) % 1.0, ONE_MINUS)
    return points if batch else points[0]


def _dithered_pixels(count, pixels):
    if pixels is None:                            # row by row on a 64-wide tile
        index = np.arange(count)
        pixels = np.stack([index % MASK_SIDE, index // MASK_SIDE], axis=1)
    return check_pixels(pixels, count)


def _dithered_draws(gen, n, dim):
    """The image's draws: its one Owen-Sobol pattern (n, dim), then the masks' offsets."""
    gen = as_generator(gen)
    base = sobol_owen(n, dim, rng=gen)
    return base, gen.integers(0, MASK_SIDE, size=(dim, 2))


def _dithered_build(draws, n, dim, count, pixels=None, resolution=None):
    from .screen_kernel import dithered_points

    base, offsets = draws
    masks = np.stack([void_and_cluster(MASK_SIDE, seed=d) for d in range(dim)])
    return dithered_points(base, offsets, masks, _dithered_pixels(count, pixels))


DITHERED_FORM = CompiledForm(lambda gen, count, n, dim: _dithered_draws(gen, n, dim),
                             _dithered_build, layout="screen")
