"""The one note a process logs before the kernels compile rather than load.

A cold cache (a fresh install, an edited kernel source) compiles every kernel on first
use: about 30 s on 2 busy cores (a first ``samplab table`` measured 34 s, the next 2 s),
where loading them costs 0.6 s. The library only logs it (logger ``raytrace``, INFO);
the command line shows that logger on stderr, so a command slow once says why.
"""

from __future__ import annotations

import logging
import os

log = logging.getLogger("raytrace")
_told = []


def tell_if_compiling():
    """Log, once a process, that the pixel kernels are about to compile: they are not
    loaded and numba's disk cache holds no index for them. Costs a file check once."""
    from .engine.choice import kernels_loaded

    if _told or kernels_loaded():
        return
    _told.append(True)
    try:
        from .engine import kernel

        cache = getattr(kernel._pattern_means, "_cache", None)
        path = getattr(getattr(cache, "_cache_file", None), "_index_path", None)
    except ImportError:                      # no numba: the render says so itself
        return
    if path is not None and not os.path.exists(path):
        log.info("compiling the kernels (first use only, ~30 s)")
