"""Which engine traces a render: numpy (the reference) or the compiled kernels."""

from __future__ import annotations

import sys

from ..vocabulary import ENGINES

# 'auto' in a process that has not loaded the kernels stays on numpy below this many
# rays, counted over the process's renders (`choose_engine`): importing numba and
# loading the cached kernels costs ~0.6 s, and since the numpy engine computes Philox
# in numpy it traces ~250 ns a ray (2 threads) against the kernels' ~17 ns. Switching
# once numpy has spent what the load costs (the ski-rental rule: never more than twice
# the better choice in hindsight) puts the switch near 2.4 M rays, 2^21. Measured
# (benchmarks/render.py, AMD EPYC, 2 cores, fresh processes, rect-lens): 2^21 rays
# numpy 0.69 s against numba 0.97 s, 2^22 1.44 against 1.11; a loop of 40 default
# 256 x 256 x 16-spp renders (benchmarks/default_loop.py) took 3.26 s with the switch
# at 2^23. Again after the numpy Philox went into blocks (2026-12-22, a slower day):
# numpy ~240 ns a ray, the load 0.8-0.9 s (0.28 s of it numba importing scipy.linalg),
# the ski-rental point 2^21.7. Once loaded, the kernels are 2-15x faster from 4096 rays
# on, and 'auto' uses them for every analytic render.
NUMBA_MIN_RAYS = 1 << 21

# rays this process has rendered with engine='auto' on numpy, analytic worlds only: once
# they and the next render's pass NUMBA_MIN_RAYS, loading the kernels has paid for itself
_numpy_rays = [0]


def choose_engine(engine, world, rays):
    """'numpy' or 'numba' for a render of ``rays`` rays of ``world`` (camera space).

    'auto' counts the rays this process has already traced on numpy: a loop of small
    renders moves to the compiled kernels once their sum (not one render's) reaches
    NUMBA_MIN_RAYS, as one large render does."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if world.kind == "mesh":
        if engine == "numba":
            raise ValueError("engine='numba' traces the analytic worlds only; a mesh world uses numpy")
        return "numpy"
    if engine == "auto":
        if _numpy_rays[0] + rays < NUMBA_MIN_RAYS and not kernels_loaded():
            _numpy_rays[0] += rays
            return "numpy"
        from samplers.kernels import available
        return "numba" if available() else "numpy"
    return engine


def kernels_loaded():
    """Whether this process has already compiled or loaded the render kernels (so a
    compiled render costs no start-up); never imports them."""
    kernel = sys.modules.get("raytrace.engine.kernel")
    return kernel is not None and kernel.kernels_loaded()
