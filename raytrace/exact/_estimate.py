"""The fallback reference: Owen-scrambled Sobol renders, several independent scrambles."""

from __future__ import annotations

import math

import numpy as np

from samplers import as_generator, check_int

from ._result import Reference


def estimate(scene, *, spp=256, scrambles=8, rng=0):
    """Mean of ``scrambles`` independent scrambled-Sobol renders; bound = 4 SE.

    Each pixel gets its own Owen-scrambled (Burley's hash, `samplers.sobol_owen`) joint
    Sobol set over every used dimension.
    """
    from ..render import render

    scrambles = check_int(scrambles, "scrambles", minimum=2)
    gen = as_generator(rng)
    images = np.stack([render(scene, "sobol-owen", spp, strategy="joint", rng=gen)
                       for _ in range(scrambles)])
    se = images.std(axis=0, ddof=1) / math.sqrt(scrambles)
    return Reference(images.mean(axis=0), 4.0 * se, False, "sobol-estimate")
