"""Variance maps across trials and the lecture's adaptive blur."""

from __future__ import annotations

import numpy as np
from skimage.filters import gaussian

import raytrace
from raytrace import DEFAULT_STRATEGY
from samplers import check_int

from ._progress import progress_bar


def adaptive_blur(image, variance, *, sigma=1.0, quantile=0.75):
    """Blur ``image`` only where ``variance`` is high (the lecture's "adaptive chatter").

    Pixels whose variance exceeds the ``quantile`` of the variance map take the value of
    a Gaussian-blurred copy (``skimage.filters.gaussian``, ``sigma`` in pixels); the rest
    keep theirs. It trades variance for bias: edges with high variance get smeared.

    Parameters
    ----------
    image, variance : ndarray, shape (rows, columns)
    sigma : float
    quantile : float in [0, 1]

    Examples
    --------
    >>> img = np.zeros((5, 5)); img[2, 2] = 1.0
    >>> out = adaptive_blur(img, img, sigma=1.0, quantile=0.5)
    >>> bool(out[2, 2] < 1.0), out[0, 0]
    (True, np.float64(0.0))
    """
    image = np.asarray(image, dtype=np.float64)
    variance = np.asarray(variance, dtype=np.float64)
    if image.shape != variance.shape or image.ndim != 2:
        raise ValueError(f"image and variance must be equal 2D shapes, got {image.shape} and "
                         f"{variance.shape}")
    if not 0.0 <= quantile <= 1.0:
        raise ValueError(f"quantile must lie in [0, 1], got {quantile}")
    blurred = gaussian(image, sigma=sigma, mode="nearest", preserve_range=True)
    return np.where(variance > np.quantile(variance, quantile), blurred, image)


def variance_map(scene, sampler, spp, trials, *, strategy=DEFAULT_STRATEGY, rng=None, workers=None,
                 progress=None):
    """Mean render and per-pixel variance (ddof 1) over ``trials`` independent renders.

    ``workers`` threads render each image (`raytrace.render`); ``progress`` draws a bar
    on stderr (None: only on a terminal).

    Returns
    -------
    mean, variance : ndarray, shape (rows, columns)
    """
    trials = check_int(trials, "trials", minimum=2)
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    images = []
    with progress_bar(trials, progress, label="samplab variance") as bar:
        for seed in root.spawn(trials):
            images.append(raytrace.render(scene, sampler, spp, strategy=strategy, rng=seed,
                                          workers=workers))
            bar.update()
    images = np.stack(images)
    return images.mean(axis=0), images.var(axis=0, ddof=1)
