"""How samplab times a render, the one way every reported time is taken.

The error table (`analysis.table`), and through it `samplab table`, `pareto`, `demo`,
the explorer's rows and the notebooks, times each case here: one engine for the whole
table, chosen before any work (`table_engine`), the kernels loaded and each case warmed
up outside the clock, and steady-state renders timed as the median of repeats
(`steady_seconds`). Before, a table let ``engine='auto'`` pick numpy or the compiled
kernels from its own total of rays and said neither, so one case (checker-tilted,
uniform, 16 spp) read 0.28 ms a render in `make demo` and 14 ms in ``samplab table``.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
import time

import raytrace
from raytrace import ENGINES
from raytrace.adaptive import four_corners, variance_adaptive

ENGINE_NOTES = {"numba": "compiled kernels", "numpy": "numpy arrays"}
# a trial's render is repeated (same seed, same image) until this much is timed: at
# 48 x 32 a compiled render takes ~0.3 ms, within a few timer and cache hiccups of noise
MIN_SECONDS = 0.01
# at most this many renders a trial: the demo's rows read the same at 8 as at 32 and move
# no more between runs, in 60 % of the time (benchmarks/repeats.py)
MAX_REPEATS = 8
# a row whose render takes under this many times a one-pixel render of its case is mostly
# fixed cost (setup, not pixels): its time does not grow with the work (`overhead_dominated`)
OVERHEAD_FACTOR = 2.0
# the keys of a table's row that the clock gives, so they differ between two runs
TIMED_KEYS = ("seconds", "rays_per_s", "efficiency", "fixed_seconds", "timed_renders")

_warm = set()          # the cases this process has rendered once, off the clock
_fixed = {}            # case -> seconds of its one-pixel render, in this process


def table_engine(scene, engine="auto", *, adaptive=False):
    """The one engine, 'numpy' or 'numba', every render of a table runs on.

    Parameters
    ----------
    scene : Scene
    engine : {'auto', 'numpy', 'numba'}
        'auto': the compiled kernels wherever the world is analytic and numba imports,
        whatever the table's size (its times are the point, and the kernels' load is
        paid here, off the clock); numpy for a mesh world or a table with adaptive rows.
    adaptive : bool
        Whether the table has adaptive rows (`raytrace.adaptive` traces with numpy only,
        so one engine for every row means numpy).

    Returns
    -------
    str
        'numpy' or 'numba'. With 'numba', the kernels are loaded on return (in this
        process, and so in the workers it forks).
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if adaptive or scene.world.kind == "mesh":
        if engine == "numba":
            what = ("the adaptive rows (raytrace.adaptive traces with numpy only)" if adaptive
                    else f"scene {scene.name!r}'s mesh world (numba traces analytic worlds only)")
            raise ValueError(f"engine 'numba' cannot time {what}, and every row of a table is "
                             "timed on one engine: use engine 'numpy' or 'auto'")
        return "numpy"
    if engine == "numpy":
        return "numpy"
    got = raytrace.prefer_compiled(math.inf)     # loads the kernels now, before any clock
    if engine == "numba" and got != "numba":
        raise ValueError("engine 'numba' needs numba, which does not import here; use engine "
                         "'numpy' or 'auto' (numpy when numba is missing)")
    return got


def describe(engine):
    """The sentence a table's output gives of its times (markdown header, JSON)."""
    return (f"engine {engine} ({ENGINE_NOTES[engine]}) for every row, in steady state: the "
            f"kernels loaded and each case rendered once off the clock, a trial's render "
            f"repeated until {MIN_SECONDS * 1e3:g} ms are timed (at most {MAX_REPEATS}), a "
            f"row the median of its trials' medians")


def timing_record(engine):
    """The ``timing`` entry of a table's result: how its times were taken."""
    return {"engine": engine, "engine_note": ENGINE_NOTES[engine], "statistic": "median",
            "min_seconds": MIN_SECONDS, "max_repeats": MAX_REPEATS,
            "overhead_factor": OVERHEAD_FACTOR, "description": describe(engine)}


def steady_seconds(run, *, min_seconds=MIN_SECONDS, max_repeats=MAX_REPEATS, min_repeats=1,
                   statistic=statistics.median, clock=time.perf_counter):
    """Time ``run()`` in steady state: called at least ``min_repeats`` times and until
    ``min_seconds`` are timed or ``max_repeats`` calls are made; returns (the first
    call's result, ``statistic`` of the calls' seconds, the number of calls). Warm
    ``run`` up before: one-time loads and caches are not a per-call cost. ``clock``
    reads seconds (a fake one in the tests)."""
    start = clock()
    result = run()
    times = [clock() - start]
    while len(times) < max_repeats and (len(times) < min_repeats or sum(times) < min_seconds):
        start = clock()
        run()
        times.append(clock() - start)
    return result, statistic(times), len(times)


def _one_pixel(scene):
    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(1, 1)))


def time_render(scene, sampler, spp, strategy, seed, engine):
    """One trial of a case on ``engine``, timed (`steady_seconds`), sample generation
    included: returns (image, seconds, renders timed, fixed seconds).

    The first time a process meets the case, a one-pixel render of it runs off the clock
    (imports, compiled kernels, caches such as the N-queens base search), and is then
    timed alone (best of at least five): ``fixed seconds``, what a render of the case
    costs beyond its pixels."""
    key = (scene.name, scene.source, scene.camera.resolution, sampler, spp, strategy, engine)

    def render(target):
        return raytrace.render(target, sampler, spp, strategy=strategy, rng=seed, workers=1,
                               engine=engine)
    if key not in _warm:
        one = _one_pixel(scene)
        render(one)
        # the best of several: a forked worker's first renders also pay its page copies
        _fixed[key] = steady_seconds(lambda: render(one), min_repeats=5, statistic=min)[1]
        _warm.add(key)
    image, seconds, count = steady_seconds(lambda: render(scene))
    return image, seconds, count, _fixed[key]


def time_adaptive(scene, sampler, budget, seed):
    """One trial of an adaptive row (numpy), timed as `time_render` times a render:
    returns (image, seconds, renders timed, rays per pixel); the first in a process runs
    once off the clock."""
    def run():
        if sampler == "four-corners":
            return four_corners(scene, budget)
        return variance_adaptive(scene, budget, rng=seed)
    key = (scene.name, scene.source, scene.camera.resolution, sampler, budget)
    if key not in _warm:
        run()
        _warm.add(key)
    result, seconds, count = steady_seconds(run)
    return result.image, seconds, count, result.rays / result.image.size


def overhead_dominated(row):
    """Whether ``row``'s time is mostly a render's fixed cost: under OVERHEAD_FACTOR times
    a one-pixel render of its case, so that it does not grow with the work."""
    fixed = row.get("fixed_seconds")
    return fixed is not None and not math.isnan(fixed) and row["seconds"] < OVERHEAD_FACTOR * fixed
