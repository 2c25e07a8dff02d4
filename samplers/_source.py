"""The sample-source protocol: a sampler's compiled form, owned by the registry.

A registered sampler may carry a `CompiledForm`: the numbers it draws from the
generator (``draw``), the routine that builds its points from them (``build``), and,
for the renderer's counter-based streams, its per-pixel pattern (``pattern``, a
`samplers.StreamPattern`). A renderer asks the registry for the form
(`samplers.info(name).compiled`) and never a sampler's name, so a new sampler with a
form takes the same paths as a built-in. A form must draw exactly what the numpy
sampler draws, in the same order, and build exactly the points it returns: then both
engines see the same samples from one seed.

The contract, and who holds it to it:

- every sampler returns finite floats in [0, 1) of shape ``(n, dim)`` (``(batch, n,
  dim)`` with ``batch``): `SamplerInfo` checks what the function returns on every call
  (`check_points`, one reduction over the array), and the renderer checks what a form
  builds, tile by tile, and what a plugin's pattern writes, so a sampler with NaN or
  points past 1 is refused in one line instead of giving plausible errors;
- a form with a pattern is drawn from the render's streams, the same points on both
  engines and in every window; a form without is drawn from its own draws, a
  generator per tile; `samplers.check_form` checks form, pattern and function agree.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._pattern import StreamPattern

LAYOUTS = ("points", "screen")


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
    layout : {'points', 'screen'}
        'points': ``build`` as above; 'screen', a screen sampler's: ``draw(gen, count,
        n, dim)`` takes the image's numbers (once an image, from its one seed), and
        ``build(draws, n, dim, count, pixels, resolution)`` makes the patterns of
        ``count`` pixels at (column, row) ``pixels`` of an image of ``resolution``, those
        the sampler returns when called with ``pixels=`` and ``resolution=``.
    permuted : bool
        Whether padding (`stratified_groups`) reorders this sampler's group by a random
        permutation; False where a permutation changes nothing in distribution
        (independent uniform points), which skips its draws, and lets a renderer draw
        consecutive groups of such points as one.
    pattern : StreamPattern, optional
        The sampler's per-pixel pattern from a render's counter-based streams
        (`samplers.StreamPattern`): with one, a renderer draws each pixel's points
        from the streams in both engines (any window, any worker count, the same
        points); without, from a generator per tile through ``draw`` and ``build``.
    """

    draw: Callable
    build: Callable
    layout: str = "points"
    permuted: bool = True
    pattern: StreamPattern | None = None

    def __post_init__(self):
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {LAYOUTS}, got {self.layout!r}")
        if not callable(self.draw) or not callable(self.build):
            raise TypeError(f"draw and build must be callable, got {self.draw!r}, {self.build!r}")
        if self.pattern is not None and not isinstance(self.pattern, StreamPattern):
            raise TypeError(f"pattern must be a samplers.StreamPattern or None, got {self.pattern!r}")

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
