"""The quick tour `make demo` prints (``samplab demo``): the error tables of the two
fronto-parallel checkerboards, where jittered beats uniform on both and N-rooks only on
the axis-aligned one, or, with an integrand, every 2D sampler's RMSE at a few counts."""

from __future__ import annotations

import time

import numpy as np

import samplers

from ._progress import progress_bar
from .convergence import integration_errors, sampler_for
from .integrands import get_integrand
from .report import table_report
from .results import Column, Report, table
from .table import error_table

DEMO_SCENES = ("checker-front", "checker-tilted")


def scene_demo(scenes=DEMO_SCENES, spp=16, trials=16, *, seed=0, workers=None, progress=None):
    """The error table of each of ``scenes`` (names or `raytrace.Scene`), every sampler
    at ``spp``, and jittered's and N-rooks' RMSE over uniform's on each:
    ``{"spp", "tables": [error_table results], "ratios": {scene: {sampler: ratio}}}``."""
    tables, ratios = [], {}
    for scene in scenes:
        result = error_table(scene, None, [spp], trials, seed=seed, workers=workers,
                             progress=progress)
        rmse = {r["sampler"]: r["rmse"] for r in result["rows"]}
        ratios[result["scene"]] = {s: rmse[s] / rmse["uniform"] for s in ("jittered", "nrooks")}
        tables.append(result)
    return {"spp": spp, "tables": tables, "ratios": ratios}


def scene_demo_report(demo):
    """`scene_demo`'s result as a `Report`: its tables and what they show, in a sentence."""
    parts = [table_report(result).tables[0] for result in demo["tables"]]
    notes = ()
    if set(demo["ratios"]) >= set(DEMO_SCENES):
        front, tilted = (demo["ratios"][name] for name in DEMO_SCENES)
        notes = (f"RMSE relative to uniform at {demo['spp']} spp: jittered {front['jittered']:.2f} "
                 f"on the axis-aligned board and {tilted['jittered']:.2f} at 45 degrees; N-rooks "
                 f"{front['nrooks']:.2f} and {tilted['nrooks']:.2f}: N-rooks stratifies x and y "
                 "alone, which helps edges along the axes and much less the diagonal ones.",)
    return Report(tuple(parts), data=demo, notes=notes)


def _timed_errors(sampler, n, integrand, trials, seed):
    """Errors of ``trials`` independent estimates, and the seconds drawing them took."""
    draw = sampler_for(sampler, integrand.dim)
    # Warm-up outside the clock: one-time, per-process caches (the N-queens base
    # search, Sobol direction numbers) are not a per-pattern cost.
    draw(n, 0, 1)
    gen = np.random.default_rng(seed)
    start = time.perf_counter()
    errors = integration_errors(draw, n, integrand, trials, gen)
    return errors, time.perf_counter() - start


def integrand_demo(integrand, counts=(16, 64, 256), trials=2000, *, seed=0, progress=None):
    """Every 2D sampler's RMSE on ``integrand`` (2D) at each of ``counts``, over ``trials``
    independent estimates (spawned from one SeedSequence), with its ratio to the first
    sampler's and the microseconds a pattern took to draw and evaluate (after a warm-up)."""
    fn = get_integrand(integrand)
    if fn.dim != 2:
        raise ValueError(f"--integrand must be two-dimensional for the demo, got {integrand!r}")
    if trials < 2:
        raise ValueError(f"--trials must be >= 2 (an RMSE needs spread), got {trials}")
    names = [n for n in samplers.names() if samplers.info(n).default_dim == 2]
    streams = iter(np.random.SeedSequence(seed).spawn(len(names) * len(counts)))
    rows, baseline = [], {}
    with progress_bar(len(names) * len(counts), progress, label="samplab demo") as bar:
        for name in names:
            row = {"sampler": name, "trials": trials}
            for n in counts:
                errors, seconds = _timed_errors(name, n, fn, trials, next(streams))
                rmse = float(np.sqrt(np.mean(errors**2)))
                baseline.setdefault(n, rmse)
                row.update({f"rmse_{n}": rmse, f"x_uniform_{n}": rmse / baseline[n],
                            f"us_per_pattern_{n}": seconds / trials * 1e6})
                bar.update()
            rows.append(row)
    return {"integrand": fn.name, "description": fn.description, "exact": fn.exact,
            "seed": seed, "counts": list(counts), "rows": rows}


def integrand_demo_report(demo):
    """`integrand_demo`'s result as a `Report`."""
    columns = [Column("sampler"), Column("trials")]
    for n in demo["counts"]:
        columns += [Column(f"rmse_{n}", f"RMSE n={n}", ".5f"),
                    Column(f"x_uniform_{n}", "x uniform", ".2f"),
                    Column(f"us_per_pattern_{n}", "us/pattern", ".1f")]
    exact = ("exact, drawn per trial" if demo["exact"] is None else f"exact {demo['exact']:.6f}")
    title = f"Integrand {demo['integrand']}: {demo['description']}, {exact}; seed {demo['seed']}"
    note = ("RMSE over independent trials (spawned from one SeedSequence); 'x uniform' is the "
            "ratio to the first row; us/pattern is the time to draw and evaluate one pattern, "
            "after a warm-up call.")
    return Report((table(columns, demo["rows"], title, (note,)),), data=demo)
