"""Integration: RMSE slopes on an edge and on a smooth integrand, against the class a
sampler claims (white noise, stratified, randomised net)."""

from __future__ import annotations

import numpy as np

import samplers

from ..convergence import convergence

COUNTS = (16, 64, 256, 1024)
TRIALS = 128
# expected RMSE slopes in 2D (Pilleboue et al. 2015; Owen 1997 for scrambled nets):
# white noise n^-1/2 everywhere; stratified n^-3/4 on an edge, n^-1 on a smooth
# integrand; a randomised (0, m, 2)-net n^-3/4 on an edge, n^-3/2 on a smooth one
CLASSES = {"white": {"disk": -0.5, "gaussian": -0.5},
           "stratified": {"disk": -0.75, "gaussian": -1.0},
           "net": {"disk": -0.75, "gaussian": -1.5}}
# a class holds when each fitted slope is within this of its target (white: either
# side; the others: no shallower than target + tolerance)
TOLERANCE = 0.15


def slopes(fn, rng=0, counts=COUNTS, trials=TRIALS):
    """{"disk": {"slope", "slope_ci"}, "gaussian": ...}: fitted RMSE slopes of ``fn``'s
    first two dimensions on the quarter disk (a curved edge) and the Gaussian."""
    name = "audit-slopes-sampler"
    samplers.register(name, fn, replace=True)
    try:
        root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
        out = {}
        for integrand, seed in zip(("disk", "gaussian"), root.spawn(2)):
            curve = convergence(integrand, [name], counts=counts, trials=trials, rng=seed)["samplers"][name]
            out[integrand] = {"slope": curve["slope"], "slope_ci": list(curve["slope_ci"])}
        return out
    finally:
        samplers.unregister(name)


def class_holds(measured, expected):
    """Whether measured slopes fit the class ``expected``."""
    targets = CLASSES[expected]
    if expected == "white":
        return all(abs(measured[k]["slope"] - t) <= TOLERANCE for k, t in targets.items())
    return all(measured[k]["slope"] <= t + TOLERANCE for k, t in targets.items())
