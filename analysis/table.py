"""The error table: for a scene, every sampler and sample count, true errors and costs."""

from __future__ import annotations

import math
import os
import platform
import statistics
import zlib
from dataclasses import dataclass

import numpy as np
import scipy

import raytrace
from raytrace import DEFAULT_STRATEGY, render_samples
from samplers import check_int

from . import __version__
from ._pool import process_pool
from ._progress import progress_bar
from .cases import (ADAPTIVE, Case, _adaptive_cases, _check_lists,  # noqa: F401
                    _check_table_memory, _table_samplers, applicable_samplers, check_case)
from .defaults import DEFAULT_SCENE, TABLE_STRATEGIES_EXTRA
from .intervals import interval_coverage
from .metrics import error_metrics, pixel_lens_correlation
from .timing import ENGINES, table_engine, time_adaptive, time_render, timing_record
from .variance import adaptive_blur as blur

DEFAULT_SPP = (16,)
DEFAULT_TRIALS = 16
# a case's seed is keyed by its strategy's index here: the order is fixed
STRATEGIES = raytrace.STRATEGIES + TABLE_STRATEGIES_EXTRA


def case_seed(seed, sampler, spp, strategy, trial):
    """The seed of one trial of one row, independent of which other rows are asked for:
    ``SeedSequence(seed, spawn_key=(crc32(sampler), spp, strategy, trial))``."""
    key = (zlib.crc32(sampler.encode()), int(spp), STRATEGIES.index(strategy), int(trial))
    return np.random.SeedSequence(seed, spawn_key=key)


# a row's bootstrap-t coverage from at most this many random pixels (binomial SE <= 0.008;
# 999 resamples a pixel cost 1.6 s a row at 256 x 256 against the t interval's 7 ms)
BOOTSTRAP_PIXELS = 4096


def _trial(job):
    """One trial of one case on the table's engine, timed with its sample generation
    (runs in a worker): (image, seconds, rays per pixel, fixed seconds, renders timed),
    as `analysis.timing` times every render samplab reports."""
    scene, sampler, spp, strategy, seed, engine = job
    if strategy == "adaptive":
        image, seconds, count, rays = time_adaptive(scene, sampler, spp, seed)
        return image, seconds, rays, math.nan, count
    image, seconds, count, fixed = time_render(scene, sampler, spp, strategy, seed, engine)
    return image, seconds, float(spp), fixed, count


def _sample_correlation(scene, sampler, spp, strategy, seed, pixels=256):
    """The row's pixel_lens_corr (`metrics.pixel_lens_correlation`): of the samples the
    case's first trial render traces (seeded by `case_seed` as `plan_table` seeds it) in
    its first ``pixels`` pixels, row by row (`raytrace.render_samples`)."""
    columns, rows = scene.camera.resolution
    # the first pixels, not a spread: a numpy-drawn sampler draws a whole tile (at most
    # one render chunk, 2**16 rays) for any pixel of it, and these share the fewest tiles
    flat = np.arange(min(pixels, columns * rows))
    samples = render_samples(scene, sampler, spp, strategy=strategy,
                             rng=case_seed(seed, sampler, spp, strategy, 0),
                             pixels=np.stack([flat % columns, flat // columns], axis=1))
    return pixel_lens_correlation(samples)


def _row(name, spp, strategy, images, timed, reference, pixels, corr, rays, seed, engine):
    m = error_metrics(images, reference.image)
    # each pixel's R = trials renders are independent replicates: how often its 95 %
    # interval holds the exact value (bootstrap resamples seeded apart from the renders)
    cover = interval_coverage(images, reference.image, bootstrap_columns=BOOTSTRAP_PIXELS,
                              rng=case_seed(seed, name, spp, strategy, 10**6 + 1))
    seconds, fixed, counts = zip(*timed)
    median = statistics.median(seconds)
    row = {"sampler": name, "spp": spp, "strategy": strategy, **m,
           "pixel_lens_corr": corr, "seconds": median, "rays_per_pixel": rays,
           "rays_per_s": pixels * rays / median if median > 0 else math.inf,
           "efficiency": 1.0 / (m["mse"] * median) if m["mse"] > 0 and median > 0 else math.inf,
           "t_coverage": cover["t"], "bootstrap_t_coverage": cover["bootstrap-t"],
           "constant_pixels": cover["constant"], "constant_missed": cover["constant_missed"],
           "reference_exact": reference.exact, "reference_bound": reference.max_bound,
           "trials": len(images), "engine": engine,
           # what a one-pixel render of the case takes: a row near it times setup, not pixels
           "fixed_seconds": statistics.median(fixed), "timed_renders": int(sum(counts))}
    return row


@dataclass(frozen=True)
class TablePlan:
    """What an error table will run, checked before any work (`plan_table`): the scene,
    its cases (`analysis.cases.Case`: sampler, spp, strategy), ``trials`` per case and the jobs (one render
    each, seeded by `case_seed`), the workers, the samplers left out and why, and the
    one engine every render runs on (`analysis.timing.table_engine`)."""
    scene: object
    names: list
    spps: list
    cases: list
    trials: int
    seed: int
    strategies: tuple
    budget: int
    adaptive: tuple
    workers: int
    left_out: list
    jobs: list
    engine: str


def plan_table(scene=DEFAULT_SCENE, samplers=None, spps=DEFAULT_SPP, trials=DEFAULT_TRIALS, *,
               seed=0, strategies=(DEFAULT_STRATEGY,), workers=None, adaptive=(), budget=None,
               engine="auto"):
    """The `TablePlan` of an error table (the arguments of `error_table`); every
    ValueError of bad input is raised here, before any render. With the engine
    'numba', the compiled kernels are loaded on return."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    scene = raytrace.load_scene(scene)
    trials = check_int(trials, "trials", minimum=2)
    spps = [check_int(s, "spp") for s in spps]
    _check_lists(spps, strategies, samplers)
    workers = (os.cpu_count() or 1) if workers is None else check_int(workers, "workers")
    # memory first: checking a case draws its pixel's samples, seconds a sampler at 10**8
    # spp (with every sampler asked for, one sampler's cases are a lower bound)
    _check_table_memory(scene, [(name, spp, strategy) for name in samplers or ["any"]
                                for spp in spps for strategy in strategies], trials, workers)
    left_out = []
    names = _table_samplers(scene, samplers, spps, strategies, left_out)
    cases = [Case(name, spp, strategy) for name in names for spp in spps for strategy in strategies]
    for case in cases:                       # every error before any work starts
        check_case(scene, *case)
    budget = spps[0] if budget is None else check_int(budget, "budget")
    cases += _adaptive_cases(scene, adaptive, budget)
    _check_table_memory(scene, cases, trials, workers)
    # one engine for every row, chosen (and its kernels loaded) before any work: 'auto'
    # deciding per table from its rays timed small tables on numpy and big ones compiled
    engine = table_engine(scene, engine, adaptive=bool(adaptive))
    return TablePlan(scene, names, spps, cases, trials, seed, tuple(strategies), budget,
                     tuple(adaptive), workers, left_out, _jobs(scene, cases, trials, seed, engine),
                     engine)


def _jobs(scene, cases, trials, seed, engine):
    """A job a trial of each case: (scene, sampler, spp, strategy, its seed, engine)."""
    return [(scene, name, spp, strategy, case_seed(seed, name, spp, strategy, t), engine)
            for name, spp, strategy in cases for t in range(trials)]


def run_plan(plan, progress=None, *, cancelled=None):
    """Every job of ``plan``: a list of (image, seconds, rays per pixel, fixed seconds,
    renders timed), each trial timed by `analysis.timing`. ``cancelled``,
    a callable, is asked between jobs (on one worker) and stops the run with
    `Cancelled` when it says True."""
    # the engine's kernels were loaded by plan_table, so the forked workers share them
    bar = progress_bar(len(plan.jobs), progress, label=f"samplab table {plan.scene.name}")
    results = []
    try:
        if plan.workers == 1:
            for job in plan.jobs:
                if cancelled is not None and cancelled():
                    raise Cancelled("a newer request replaced this table")
                results.append(_trial(job))
                bar.update()
        else:
            with process_pool(plan.workers, len(plan.jobs)) as pool:
                for result in pool.imap(_trial, plan.jobs, chunksize=max(1, plan.trials // 4)):
                    results.append(result)
                    bar.update()
    finally:
        bar.close()
    return results


class Cancelled(Exception):
    """A run stopped because a newer request replaced it (`run_plan(cancelled=)`)."""


def table_rows(plan, results, reference, *, adaptive_blur=False):
    """The rows of ``plan``'s cases from its results (`run_plan`) and the reference."""
    scene, trials = plan.scene, plan.trials
    pixels = scene.camera.resolution[0] * scene.camera.resolution[1]
    rows = []
    for index, (name, spp, strategy) in enumerate(plan.cases):
        chunk = results[index * trials:(index + 1) * trials]
        images = np.stack([image for image, *_ in chunk])
        timed = [(s, fixed, count) for _, s, _, fixed, count in chunk]
        rays = float(np.mean([r for _, _, r, _, _ in chunk]))
        corr = math.nan if strategy == "adaptive" else _sample_correlation(scene, name, spp,
                                                                            strategy, plan.seed)
        rows.append(_row(name, spp, strategy, images, timed, reference, pixels, corr, rays,
                         plan.seed, plan.engine))
        if adaptive_blur and strategy != "adaptive":
            variance = images.var(axis=0, ddof=1)
            blurred = np.stack([blur(image, variance) for image in images])
            rows.append(_row(f"{name}+blur", spp, strategy, blurred, timed, reference, pixels,
                             corr, rays, plan.seed, plan.engine))
    return rows


def case_row(scene, sampler, spp, strategy=DEFAULT_STRATEGY, trials=DEFAULT_TRIALS, *, seed=0,
             reference=None, cancelled=None, engine="auto"):
    """One row of the error table (the row `error_table` gives for this sampler, spp,
    strategy, trials, seed and engine, timed the same way), computed alone on one worker;
    returns (row, the trials' images). ``reference`` spares recomputing the scene's
    reference."""
    plan = plan_table(scene, [sampler], [spp], trials, seed=seed, strategies=(strategy,), workers=1,
                      engine=engine)
    reference = raytrace.reference(plan.scene) if reference is None else reference
    results = run_plan(plan, False, cancelled=cancelled)
    return table_rows(plan, results, reference)[0], np.stack([image for image, *_ in results])


def error_table(scene=DEFAULT_SCENE, samplers=None, spps=DEFAULT_SPP, trials=DEFAULT_TRIALS,
                *, seed=0, strategies=(DEFAULT_STRATEGY,), workers=None, adaptive_blur=False,
                adaptive=(), budget=None, progress=None, engine="auto", on_plan=None):
    """Run every (sampler, spp, strategy) case ``trials`` times against the exact reference.

    Parameters
    ----------
    scene : str or Scene
    samplers : sequence of str, optional
        Default: every registered sampler that applies, but the serial Poisson disk.
    spps : sequence of int
    trials : int
        At least 2 (the variance needs two).
    seed : int
        Root seed; trial t of a row uses `case_seed`, so any row can be rerun alone
        and the result does not depend on ``workers``.
    strategies : sequence of {'shuffled', 'joint', 'identity'}
    workers : int, optional
        Processes for the trials (default: all cores).
    adaptive_blur : bool
        Add a ``SAMPLER+blur`` row per case: each trial blurred where the trials'
        variance map is high (`analysis.variance.adaptive_blur`).
    adaptive : sequence of {'four-corners', 'variance'}
        Adaptive rows under ``budget`` rays per pixel (`raytrace.adaptive`); the
        ``rays_per_pixel`` column reports what they actually traced.
    budget : int, optional
        Ray budget of the adaptive rows (default: the first spp).
    progress : bool, optional
        Progress bar on stderr (default: only on a terminal).
    engine : {'auto', 'numpy', 'numba'}
        The one engine of every render (`analysis.timing.table_engine`): 'auto' is the
        compiled kernels wherever the world is analytic and numba imports, numpy for a
        table with adaptive rows.
    on_plan : callable, optional
        Called with the `TablePlan`, every input checked, before any render (the command
        line says how long a table of minutes will take).

    Returns
    -------
    dict
        ``{"scene", "arguments", "versions", "reference": {...}, "timing": {...},
        "rows": [...]}``; ``timing`` names the engine and how the times were taken
        (`analysis.timing.timing_record`), and each row its ``engine`` too.

    Notes
    -----
    Times are per render, sample generation included, in steady state: the engine's
    kernels are loaded and each case is rendered once (one pixel) off the clock, then
    each trial's render is timed as the median of repeats until 10 ms are timed, and a
    row's ``seconds`` is the median over its trials. ``fixed_seconds`` is a one-pixel
    render of the case timed the same way: a row not much above it times a render's
    setup rather than its pixels (`analysis.timing.overhead_dominated`).
    """
    plan = plan_table(scene, samplers, spps, trials, seed=seed, strategies=strategies,
                      workers=workers, adaptive=adaptive, budget=budget, engine=engine)
    if on_plan is not None:
        on_plan(plan)
    scene, names, spps, trials, budget = plan.scene, plan.names, plan.spps, plan.trials, plan.budget
    reference = raytrace.reference(scene)
    results = run_plan(plan, progress)
    rows = table_rows(plan, results, reference, adaptive_blur=adaptive_blur)
    left_out = plan.left_out
    return {
        "scene": scene.name,
        "arguments": {"scene": scene.source or scene.name, "samplers": names, "spp": spps,
                      "trials": trials, "seed": seed, "strategies": list(strategies),
                      "adaptive_blur": adaptive_blur, "adaptive": list(adaptive),
                      "budget": budget if adaptive else None, "engine": engine},
        "versions": {"samplab": __version__, "numpy": np.__version__, "scipy": scipy.__version__,
                     "python": platform.python_version()},
        "reference": {"exact": reference.exact, "bound": reference.max_bound,
                      "bound_mean": float(reference.bound.mean()),
                      "bounded_pixels": int(np.count_nonzero(reference.bound)),
                      "pixels": int(reference.bound.size),
                      "bound_kind": reference.bound_kind, "confidence": reference.confidence,
                      "method": reference.method},
        "timing": timing_record(plan.engine),
        "rows": rows,
        "left_out": left_out,
    }
