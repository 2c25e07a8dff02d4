"""A sampler's per-pixel pattern drawn from a render's counter-based streams.

A renderer that draws every random number as a pure function of (key, pixel, sample,
purpose) (`samplers.philox4x32`) makes each pixel's samples depend on the pixel alone:
any window of the image, any chunking, any number of workers and either engine see the
same points. A sampler takes part by giving its `CompiledForm` a `StreamPattern`: the
construction of one pixel's pattern from the words of its counters, once compiled
(`samplers.kernels.pattern`) and once in numpy, number for number the same. The
renderer calls it for each group of dimensions it draws (the pixel, the lens, the
time, or all at once) with the group's ``purpose`` (the counter's third word) and
never asks which sampler it is.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import import_module
from typing import Callable

import numpy as np

#: what `StreamPattern.tables` gives where a pattern needs no tables
NO_TABLES = (np.zeros((0, 0), dtype=np.int64), np.zeros((0, 0)))


@dataclass(frozen=True)
class StreamPattern:
    """How a sampler's patterns are made from a render's streams.

    Attributes
    ----------
    kernel : str or numba dispatcher
        The compiled pattern (`samplers.kernels.pattern`), or ``'module:name'`` where
        it is found, imported only when a compiled render needs it (so that importing
        the sampler does not import numba).
    numpy : callable
        ``numpy(key, pixels, spp, dim, purpose, tables) -> ndarray (P, spp, dim)``:
        the same points in numpy for the flat pixel indices ``pixels`` under the
        render's 64-bit ``key``, ``tables`` the pair ``tables(spp, dim)`` returned.
    tables : callable, optional
        ``tables(n, dim) -> (ints, floats)``: the pattern's fixed tables for n points
        in dim dimensions (2D C-contiguous int64 and float64 arrays: direction numbers,
        a base permutation, an orthogonal array), built once a render; or None where
        the pattern cannot make such points (the renderer then draws the sampler from
        a generator, which refuses or serves them). Default: no tables, any (n, dim).
    """

    kernel: object
    numpy: Callable
    tables: Callable | None = None

    def __post_init__(self):
        if not (isinstance(self.kernel, str) and ":" in self.kernel) and not hasattr(self.kernel, "py_func"):
            raise TypeError(f"kernel must be a compiled pattern (samplers.kernels.pattern) or "
                            f"'module:name', got {self.kernel!r}")
        if not callable(self.numpy):
            raise TypeError(f"numpy must be callable, got {self.numpy!r}")
        if self.tables is not None and not callable(self.tables):
            raise TypeError(f"tables must be callable or None, got {self.tables!r}")

    def tables_for(self, n, dim):
        """(ints, floats) for n points in dim dimensions, checked, or None where the
        pattern cannot make them."""
        if self.tables is None:
            return NO_TABLES
        made = self.tables(n, dim)
        if made is None:
            return None
        ints, floats = made
        return (np.ascontiguousarray(np.atleast_2d(ints), dtype=np.int64),
                np.ascontiguousarray(np.atleast_2d(floats), dtype=np.float64))

    def compiled(self):
        """The compiled pattern (its module imported on first use)."""
        if not isinstance(self.kernel, str):
            return self.kernel
        module, name = self.kernel.split(":")
        return getattr(import_module(module), name)
