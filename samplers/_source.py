"""The sample-source protocol: a sampler's compiled form, owned by the registry.

A registered sampler may carry a `CompiledForm`: the numbers it draws from the
generator (``draw``) and the routine that builds its points from them (``build``).
A renderer's compiled path asks the registry for the form (`samplers.info(name).compiled`)
and never a sampler's name, so a new sampler with a form takes that path unchanged.
A form must draw exactly what the numpy sampler draws, in the same order, and build
exactly the points it returns: then both paths see the same samples from one seed.

The contract, and who holds it to it:

- every sampler returns finite floats in [0, 1) of shape ``(n, dim)`` (``(batch, n,
  dim)`` with ``batch``): `SamplerInfo` checks what the function returns on every call
  (`check_points`, one reduction over the array), and the renderer checks what a form
  builds, tile by tile, so a sampler with NaN or points past 1 is refused in one line
  instead of giving plausible errors;
- a plugin's form is drawn from its own draws: the renderer calls ``draw`` with each
  tile's generator and traces what ``build`` makes of them. Only a form that says its
  draws are nothing but independent uniform numbers (``uniform_draws``, the built-in
  uniform, jittered, grid4d and sobol-owen) may be made from the renderer's
  counter-based streams instead, and only such a form is rebuilt per sample by its
  layout's rule; a form with a ``stream`` names the built-in stream it is drawn as;
- ``layout`` is a claim about ``build``: 'strata', that it is ``(u + cell) / grid``
  clipped below 1; 'digits', that it is `samplers.kernels.owen_coordinate` of
  (digit, seed). `samplers.check_form` checks it beside the bit-for-bit equality of
  form and function, and names what differs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._pattern import StreamPattern

LAYOUTS = ("points", "strata", "digits", "screen")
STREAMS = (None, "multijitter", "nrooks", "cmj", "nqueens", "pmj02", "oa", "oa-jittered", "sobol",
           "halton", "shifted")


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
        seeds, a coordinate being `samplers.kernels.owen_coordinate` (digit, seed);
        'screen', a screen sampler's: ``draw(gen, count, n, dim)`` takes the image's
        numbers (once an image, from its one seed), and ``build(draws, n, dim, count,
        pixels, resolution)`` makes the patterns of ``count`` pixels at (column, row)
        ``pixels`` of an image of ``resolution``, those the sampler returns when called
        with ``pixels=`` and ``resolution=``.
    grid : callable, optional
        For 'strata': ``grid(n, dim) -> tuple`` of cells per dimension.
    permuted : bool
        Whether padding (`stratified_groups`) reorders this sampler's group by a random
        permutation; False where a permutation changes nothing in distribution
        (independent uniform points), which skips its draws.
    stream : {None, 'multijitter', 'nrooks', 'cmj', 'nqueens', 'pmj02', 'oa', 'oa-jittered', \
              'sobol', 'halton', 'shifted'}, optional
        How a renderer draws this sampler's groups from counter-based streams instead
        of a generator (`raytrace.streams`): 'multijitter', Chiu et al.'s column and row
        permutations and jitter from Philox words on the sampler's m x q grid; 'nrooks',
        the same on the n x 1 grid (x in stratum k, y in stratum sigma(k)), its 1D
        groups one point per 1/n; 'cmj', Kensler's construction of each point from its
        index and the pattern's index (one Philox word a pattern); 'nqueens', the
        base permutation shifted, flipped and jittered by Philox words; 'pmj02', its
        53-bit draws from two Philox words each; 'oa' and 'oa-jittered', Bose's orthogonal
        array with its level and offset permutations and jitter from Philox words, in any
        number of dimensions it takes (`raytrace.streams.oa_stream`); 'sobol', the scramble
        matrices' bits and digital shifts from Philox words (`raytrace.streams.sobol_stream`);
        'halton', the digit permutations and random digits (`halton_stream`); 'shifted',
        the fixed points ``table(n, dim)`` moved by one uniform shift a pattern mod 1
        (lattice, kronecker; `raytrace.streams.shifted_stream`). 'strata' layouts are
        drawn from streams without it;
        None otherwise: the renderer draws from a generator.
    table : callable, optional
        For stream 'shifted': ``table(n, dim) -> ndarray (n, dim) uint64``, the
        unshifted points as 53-bit fixed-point integers (point = X * 2^-53); the renderer
        asks for each group's own table.
    uniform_draws : bool
        For 'strata' and 'digits': whether the draws are nothing but independent
        uniform numbers (the uniforms; the Owen seeds beside digits no generator
        changes), so that a renderer may make them from its own counter-based streams
        (`raytrace.streams`) instead of calling ``draw``, and rebuild each sample by the
        layout's rule: the image then has other numbers than the generator's, the same
        distribution. False (the default, a plugin's): the renderer calls ``draw`` and
        traces what ``build`` makes, so the samples are the sampler's own. The built-in
        uniform, jittered, grid4d and sobol-owen set it.
    pattern : StreamPattern, optional
        The sampler's per-pixel pattern from a render's counter-based streams
        (`samplers.StreamPattern`): with one, a renderer draws each pixel's points
        from the streams in both engines (any window, any worker count, the same
        points); without, from a generator per tile through ``draw`` and ``build``.
    """

    draw: Callable
    build: Callable
    layout: str = "points"
    grid: Callable | None = None
    permuted: bool = True
    stream: str | None = None
    table: Callable | None = None
    uniform_draws: bool = False
    pattern: StreamPattern | None = None

    def __post_init__(self):
        if self.pattern is not None and not isinstance(self.pattern, StreamPattern):
            raise TypeError(f"pattern must be a samplers.StreamPattern or None, got {self.pattern!r}")
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {LAYOUTS}, got {self.layout!r}")
        if not callable(self.draw) or not callable(self.build):
            raise TypeError(f"draw and build must be callable, got {self.draw!r}, {self.build!r}")
        if self.stream not in STREAMS:
            raise ValueError(f"stream must be one of {STREAMS}, got {self.stream!r}")
        if self.stream == "shifted" and not callable(self.table):
            raise TypeError(f"stream 'shifted' needs table(n, dim), got {self.table!r}")
        if self.layout == "strata" and self.grid is not None and not callable(self.grid):
            raise TypeError(f"grid must be callable or None, got {self.grid!r}")
        if not isinstance(self.uniform_draws, bool):
            raise TypeError(f"uniform_draws must be True or False, got {self.uniform_draws!r}")
        if self.uniform_draws and self.layout not in ("strata", "digits"):
            raise ValueError(f"uniform_draws is for the 'strata' and 'digits' layouts, whose "
                             f"draws a renderer can make; got layout {self.layout!r}")

    def points(self, gen, count, n, dim, *, pixels=None, resolution=None) -> np.ndarray:
        """``build(draw(gen, count, n, dim), n, dim)``: (count, n, dim) float64 (a
        'screen' form also takes the pixels and the resolution)."""
        draws = self.draw(gen, count, n, dim)
        if self.layout == "screen":
            return self.build(draws, n, dim, count, pixels, resolution)
        return self.build(draws, n, dim)



# float64 in [0, 1) is exactly the bit patterns below 1.0's (NaN, infinities, negatives
# and anything >= 1 lie above), so one integer reduction checks every value
_ONE_BITS = np.float64(1.0).view(np.uint64)


def check_points(points, shape, what) -> np.ndarray:
    """``points`` as float64 if they are finite floats in [0, 1) of ``shape``, else
    ValueError: ``what`` (such as "sampler 'plug.py:f' returned") and the first bad
    value with its index.

    ``shape`` is ``(n, dim)`` or ``(batch, n, dim)``, an entry None taking any size.
    The check costs one reduction over the array (about 0.05 ms for 4096 x 16 x 5
    points, against 1.7 ms for jittered to make them; 2 shared cores, 2026-12-24).

    Examples
    --------
    >>> check_points([[0.25, 0.5]], (1, 2), "sampler 'f' returned").dtype
    dtype('float64')
    >>> check_points([[0.25, 1.5]], (1, 2), "sampler 'f' returned")
    Traceback (most recent call last):
    ...
    ValueError: sampler 'f' returned 1.5 at point 0, coordinate 1; a sampler must return finite floats in [0, 1) of shape (1, 2)
    """
    want = tuple("dim" if size is None else size for size in shape)
    rule = f"a sampler must return finite floats in [0, 1) of shape {_shape_text(want)}"
    if not isinstance(points, np.ndarray):
        try:
            points = np.asarray(points)
        except (ValueError, TypeError):
            raise ValueError(f"{what} a {type(points).__name__} that is no array; {rule}") from None
    if points.dtype.kind != "f":
        raise ValueError(f"{what} {points.dtype} values; {rule}")
    if points.ndim != len(shape) or any(size is not None and size != got
                                        for size, got in zip(shape, points.shape)):
        raise ValueError(f"{what} an array of shape {_shape_text(points.shape)}; {rule}")
    points = points.astype(np.float64, copy=False)
    if points.size == 0 or points.view(np.uint64).max() < _ONE_BITS:
        return points
    bad = ~((points >= 0.0) & (points < 1.0))             # -0.0 passes here, and is fine
    if not bad.any():
        return points
    index = np.unravel_index(int(np.argmax(bad)), points.shape)
    names = ("pattern", "point", "coordinate")[-len(index):]
    where = ", ".join(f"{name} {int(i)}" for name, i in zip(names, index))
    raise ValueError(f"{what} {float(points[index])!r} at {where}; {rule}")


def _shape_text(shape):
    return "(" + ", ".join(map(str, shape)) + ("," if len(shape) == 1 else "") + ")"
