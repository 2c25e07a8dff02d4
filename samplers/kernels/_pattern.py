"""The compiled per-pixel pattern's signature, and its decorator.

A sampler's compiled pattern writes the patterns of a block of pixels from the
render's counter-based words (`samplers.StreamPattern`). Every pattern has one numba
signature, so the render engine is compiled once for all of them and calls each
through a pointer (numba's first-class functions): a new sampler, a plugin's
included, loads its own compiled pattern from the disk cache and the engine's
from its own, and neither is compiled again in a new process (`docs/architecture.md`
measures the ways to compose the two).
"""

from __future__ import annotations

import warnings

from ._base import jit, numba

if numba is not None:
    from numba import types
    from numba.core import cgutils
    from numba.experimental.function_type import _get_jit_address, _get_wrapper_address
    from numba.extending import intrinsic

    # numba calls its first-class function type experimental (since 0.49, unchanged in
    # 0.68); it is the one composition that caches and serves any pattern
    warnings.filterwarnings("ignore", message="First-class function type feature is experimental")
    #: pattern(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out)
    SIGNATURE = types.void(types.int64[::1], types.int64, types.int64, types.int64, types.int64,
                           types.int64, types.uint64, types.uint64, types.int64[:, ::1],
                           types.float64[:, ::1], types.float64[:, ::1])
    #: the type of a compiled pattern as the engine holds it
    PATTERN_TYPE = types.FunctionType(SIGNATURE)

    @intrinsic
    def pattern_at(typingctx, jit_address, c_address):
        """The compiled pattern at the addresses `pattern_addresses` gave, as a value
        the engine calls (numba's own calling convention, through ``jit_address``).

        Passing the pattern itself to a compiled function would cost ~150 us a call
        (numba types a dispatcher inside a tuple in Python, then finds its address);
        two integers cost nothing, and the kernel stays one for every pattern."""
        def codegen(context, builder, signature, args):
            value = cgutils.create_struct_proxy(PATTERN_TYPE)(context, builder)
            pointer = context.get_value_type(types.voidptr)
            value.c_addr = builder.inttoptr(args[1], pointer)
            value.py_addr = context.get_constant_null(types.voidptr)
            value.jit_addr = builder.inttoptr(args[0], pointer)
            return value._getvalue()
        return PATTERN_TYPE(types.int64, types.int64), codegen
else:                                    # pragma: no cover - numba is a dependency
    SIGNATURE = PATTERN_TYPE = pattern_at = None


def pattern_addresses(compiled):
    """(jit address, C address) of a compiled pattern, for `pattern_at`: valid while
    the pattern (its dispatcher) lives."""
    return _get_jit_address(compiled, SIGNATURE), _get_wrapper_address(compiled, SIGNATURE)


def pattern(function):
    """Compile ``function`` as a sampler's per-pixel pattern (cached on disk).

    ``function(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out)``
    writes, for q < count, the ``spp`` points of pixel ``pixels[first + q]`` (a flat
    index, int64) into ``out[d, q * spp + j]`` (d < dim, each in [0, 1)), from the
    words of the counters (j, pixel, purpose, extra) under the render's key (key0,
    key1) (`samplers.kernels.pixel_words`); ``ints`` (int64) and ``floats`` (float64)
    are the 2D tables its `samplers.StreamPattern.tables` made for (spp, dim). A
    pattern must depend on nothing else: then every window of a render and either
    engine see the same points.

    Examples
    --------
    >>> import numpy as np
    >>> from samplers.kernels import pattern, pixel_words, word_uniform
    >>> @pattern
    ... def halves(pixels, first, count, spp, dim, purpose, key0, key1, ints, floats, out):
    ...     words = np.empty((4, spp), dtype=np.uint64)
    ...     for q in range(count):
    ...         pixel_words(np.uint64(pixels[first + q]), purpose, 0, spp, key0, key1, words)
    ...         for j in range(spp):
    ...             for d in range(dim):
    ...                 out[d, q * spp + j] = 0.5 * word_uniform(words[d % 4, j])
    """
    return jit(function, signature=SIGNATURE)
