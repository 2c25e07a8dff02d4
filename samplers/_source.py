"""The sample-source protocol: a sampler's compiled form, owned by the registry.

A registered sampler may carry a `CompiledForm`: the numbers it draws from the
generator (``draw``) and the routine that builds its points from them (``build``).
A renderer's compiled path asks the registry for the form (`samplers.info(name).compiled`)
and never a sampler's name, so a new sampler with a form takes that path unchanged.
A form must draw exactly what the numpy sampler draws, in the same order, and build
exactly the points it returns: then both paths see the same samples from one seed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

LAYOUTS = ("points", "strata", "digits")
STREAMS = (None, "multijitter", "nrooks")


@dataclass(frozen=True)
class CompiledForm:
    """How a sampler's points are made from its draws, for compiled consumers.

    Attributes
    ----------
    draw : callable
        ``draw(gen, count, n, dim) -> draws``: every number ``sampler(n, dim, rng=gen,
        batch=count)`` takes from the `numpy.random.Generator` ``gen``, in its order.
    build : callable
        ``build(draws, n, dim) -> ndarray (count, n, dim)``: the points the sampler
        returns for those draws, bit for bit (it may be compiled code).
    layout : {'points', 'strata', 'digits'}
        What a consumer may do besides calling ``build``: 'points', nothing (trace the
        built points); 'strata', ``draws`` are uniforms (count, n, dim) and a point's
        coordinate k is ``(u + cell_k) / grid_k`` with its cell in C order of
        ``grid(n, dim)`` (``grid`` None: the uniform itself), computable per sample
        by `samplers.kernels.stratum_coordinate`; 'digits', ``draws`` are
        ``(digits (n, dim), seeds (count, dim))`` 32-bit Sobol digits and Owen scramble
        seeds, a coordinate being `samplers.kernels.owen_coordinate` (digit, seed).
    grid : callable, optional
        For 'strata': ``grid(n, dim) -> tuple`` of cells per dimension.
    permuted : bool
        Whether padding (`stratified_groups`) reorders this sampler's group by a random
        permutation; False where a permutation changes nothing in distribution
        (independent uniform points), which skips its draws.
    stream : {None, 'multijitter', 'nrooks'}, optional
        How a renderer draws this sampler's 2D groups from counter-based streams instead
        of a generator (`raytrace.streams`): 'multijitter', Chiu et al.'s column and row
        permutations and jitter from Philox words on the sampler's m x q grid; 'nrooks',
        the same on the n x 1 grid (x in stratum k, y in stratum sigma(k)), its 1D
        groups one point per 1/n. 'strata' layouts are drawn from streams without it;
        None otherwise: the renderer draws from a generator.
    """

    draw: Callable
    build: Callable
    layout: str = "points"
    grid: Callable | None = None
    permuted: bool = True
    stream: str | None = None

    def __post_init__(self):
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {LAYOUTS}, got {self.layout!r}")
        if not callable(self.draw) or not callable(self.build):
            raise TypeError(f"draw and build must be callable, got {self.draw!r}, {self.build!r}")
        if self.stream not in STREAMS:
            raise ValueError(f"stream must be one of {STREAMS}, got {self.stream!r}")
        if self.layout == "strata" and self.grid is not None and not callable(self.grid):
            raise TypeError(f"grid must be callable or None, got {self.grid!r}")

    def points(self, gen, count, n, dim) -> np.ndarray:
        """``build(draw(gen, count, n, dim), n, dim)``: (count, n, dim) float64."""
        return self.build(self.draw(gen, count, n, dim), n, dim)


def check_form(name, *, counts=(1, 2, 7, 16, 64), dims=None, batches=(1, 3), seeds=(0, 1)):
    """Check that sampler ``name``'s `CompiledForm` draws what its function draws and
    builds the points it returns, bit for bit; raise ValueError naming the first case
    that differs.

    For every point count in ``counts`` (each moved up to the next count the sampler
    takes), dimension in ``dims`` (default: the sampler's own dimensions, or 1, 2 and
    its default), batch and seed: ``form.points(default_rng(seed), batch, n, dim)``
    must equal ``function(n, dim, rng=seed, batch=batch)`` (shape, dtype float64 and
    every value), and the generator must be left where the function leaves it (a form
    that draws one number more or less changes every later sample of a render). Plugin
    authors call it in their tests; `samplers.register` does not, as it costs a few
    renders' time.

    Examples
    --------
    >>> check_form("jittered")
    """
    from ._registry import info

    entry = info(name)
    form = entry.compiled
    if form is None:
        raise ValueError(f"sampler {name!r} has no CompiledForm to check (register it with compiled=)")
    if dims is None:
        dims = entry.dims if entry.dims is not None else sorted({1, 2, entry.default_dim})
    for n in counts:
        while not entry.accepts(n):
            n += 1
        for dim in dims:
            for batch in batches:
                for seed in seeds:
                    where = f"n={n}, dim={dim}, batch={batch}, seed={seed}"
                    expected = np.asarray(entry.function(n, dim, rng=seed, batch=batch))
                    gen = np.random.default_rng(seed)
                    got = np.asarray(form.points(gen, batch, n, dim))
                    if got.shape != expected.shape or got.dtype != np.float64:
                        raise ValueError(f"the form of {name!r} builds {got.dtype} {got.shape} where "
                                         f"the sampler returns {expected.dtype} {expected.shape} ({where})")
                    if not np.array_equal(got, expected):
                        wrong = int(np.count_nonzero(got != expected))
                        raise ValueError(f"the form of {name!r} builds other points than the sampler: "
                                         f"{wrong} of {got.size} values differ ({where})")
                    after = np.random.default_rng(seed)
                    entry.function(n, dim, rng=after, batch=batch)
                    if gen.random() != after.random():
                        raise ValueError(f"the form of {name!r} takes other numbers from the generator "
                                         f"than the sampler does ({where}): its draw must take "
                                         "exactly what the sampler takes, in the same order")
