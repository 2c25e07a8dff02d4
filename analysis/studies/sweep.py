"""Sweeps larger than one machine: one TOML description, many (case, trial) rows.

Cases are the product of targets (scenes and integrands) x samplers x strategies x
sample counts, in the order the file lists them. Case ``c``'s trial ``t`` draws from
``SeedSequence(seed, spawn_key=(c, t))``, so its bytes are the same on any executor and
any number of workers. Every finished case is written at once (atomically) under
``OUTPUT.parts/``; ``resume=True`` skips the cases found there, so a killed run loses at
most the cases in flight, and a case delivered twice (a worker lost after finishing)
is written once. The executor is a local process pool by default, or Dask: an existing
``dask.distributed`` scheduler, or a ``LocalCluster`` started for the run.
"""

from __future__ import annotations

import csv
import logging
import math
import os
import signal
import time
from functools import partial
from pathlib import Path

import numpy as np

import raytrace
from samplers import check_memory

from .._io import atomic_open, atomic_path
from .._pool import pool_size, process_pool
from .._progress import progress_bar
from ..convergence import case_points
from ..integrands import get_integrand
from ..metrics import lag1_autocorrelation
from ..results import Column, Report, table
from ..results import render as render_report
from ._sweep_file import SWEEP_KEYS, Sweep, SweepCase, _has_pyarrow, load_sweep  # noqa: F401

COLUMNS = ["case", "trial", "target", "kind", "sampler", "strategy", "spp", "rmse", "mae",
           "max_abs", "mean_error", "error_autocorr", "seconds", "rays_per_s"]


def run_case(item, seed, trials, base_dir="."):
    """All trials of one `SweepCase`: a list of row dicts (pure: runs on any worker)."""
    rows = []
    case = item.case
    if item.kind == "scene":
        target = item.target
        scene = raytrace.load_scene(target if not target.endswith(".toml")
                                    else os.path.join(base_dir, target))
        reference = raytrace.reference(scene).image
        pixels = reference.size
        for t in range(trials):
            rng = np.random.SeedSequence(seed, spawn_key=(item.index, t))
            start = time.perf_counter()
            image = raytrace.render(scene, case.sampler, case.count, strategy=case.strategy,
                                    rng=rng, workers=1)
            seconds = time.perf_counter() - start
            error = image - reference
            rows.append({"rmse": float(np.sqrt(np.mean(error**2))), "mae": float(np.abs(error).mean()),
                         "max_abs": float(np.abs(error).max()), "mean_error": float(error.mean()),
                         "error_autocorr": lag1_autocorrelation(error), "seconds": seconds,
                         "rays_per_s": pixels * case.count / seconds})
    else:
        integrand = get_integrand(item.target)
        draw = case_points(case.sampler, case.strategy, integrand.dim)
        for t in range(trials):
            gen = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(item.index, t)))
            function, exact = integrand.draw(1, gen)
            start = time.perf_counter()
            error = float(function(draw(case.count, gen, 1)).mean() - np.ravel(exact)[0])
            seconds = time.perf_counter() - start
            rows.append({"rmse": abs(error), "mae": abs(error), "max_abs": abs(error),
                         "mean_error": error, "error_autocorr": math.nan, "seconds": seconds,
                         "rays_per_s": case.count / seconds if seconds > 0 else math.inf})
    return [{"case": item.index, "trial": t, "target": item.target, "kind": item.kind,
             "sampler": case.sampler, "strategy": case.strategy, "spp": case.count, **row}
            for t, row in enumerate(rows)]


def _part_path(parts, index):
    return parts / f"case-{index:06d}.csv"


def _write_part(parts, index, rows):
    with atomic_open(_part_path(parts, index), record=False) as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def _deterministic(rows):
    """The columns that must match to the last bit on any executor (no timings)."""
    return [{k: v for k, v in r.items() if k not in ("seconds", "rays_per_s")} for r in rows]


def run_sweep(sweep, *, executor="local", scheduler=None, workers=None, resume=False,
              progress=None, log=None):
    """Run every case not already finished; return the path of the combined table.

    Parameters
    ----------
    sweep : Sweep or path
    executor : {'local', 'dask'}
    scheduler : str, optional
        Address of an existing dask.distributed scheduler; without one, 'dask' starts
        a LocalCluster for the run.
    workers : int, optional
        Local processes, or LocalCluster workers (default: all cores).
    resume : bool
        Skip the cases whose part file exists from an earlier, interrupted run.
    """
    sweep = sweep if isinstance(sweep, Sweep) else load_sweep(sweep)
    if executor == "local" or scheduler is None:          # workers on this machine
        _check_sweep_memory(sweep, workers or os.cpu_count() or 1)
    parts = Path(str(sweep.output) + ".parts")
    parts.mkdir(parents=True, exist_ok=True)
    todo = [c for c in sweep.cases if not (resume and _part_path(parts, c.index).exists())]
    if not resume:
        for old in parts.glob("case-*.csv"):
            old.unlink()
    bar = progress_bar(len(todo), progress, label=f"samplab sweep {sweep.name}")
    base = str(sweep.output.parent)
    try:
        if executor == "local":
            _run_local(sweep, todo, parts, workers, bar, base)
        elif executor == "dask":
            _run_dask(sweep, todo, parts, workers, scheduler, bar, base, log)
        else:
            raise ValueError(f"executor must be 'local' or 'dask', got {executor!r}")
    finally:
        bar.close()
    return combine(sweep, parts)


# images a scene case holds while it runs, besides the render's rays in flight: the
# reference's image and bound, the render, its error
CASE_IMAGES = 4


def _check_sweep_memory(sweep, workers):
    """ValueError before any work when a scene's cases will not fit, the check
    `samplab table` makes first (``analysis.cases._check_table_memory``): each of the
    cases in flight holds its images and a render's rays (`raytrace.render_memory`).
    An over-large scene had died in a worker, a 43-line RemoteTraceback of a MemoryError."""
    base = sweep.output.parent
    cases = [c for c in sweep.cases if c.kind == "scene"]
    for target in dict.fromkeys(c.target for c in cases):
        scene = raytrace.load_scene(target if not target.endswith(".toml") else base / target)
        mine = [c for c in cases if c.target == target]
        largest = max(c.case.count for c in mine)
        columns, rows = scene.camera.resolution
        in_flight = min(workers, len(sweep.cases))
        need = in_flight * (CASE_IMAGES * 8 * columns * rows + raytrace.render_memory(scene, largest))
        check_memory(need, f"the sweep's scene {target!r} ({columns}x{rows}, spp up to {largest}, "
                     f"{in_flight} case{'s' if in_flight > 1 else ''} at once)",
                     "; lower its resolution, the spp or --workers")


def _run_local(sweep, todo, parts, workers, bar, base):
    workers = workers or os.cpu_count() or 1
    case_rows = partial(_indexed_case, seed=sweep.seed, trials=sweep.trials, base_dir=base)
    with process_pool(workers, len(todo)) as pool:
        for index, rows in pool.imap_unordered(case_rows, todo):
            _write_part(parts, index, rows)
            bar.update()


def _indexed_case(case, seed, trials, base_dir):
    return case.index, run_case(case, seed, trials, base_dir)


def _quiet_cancellations():
    """On a dask worker: its cancelled tasks are not worth a line each."""
    logging.getLogger("distributed.worker.state_machine").setLevel(logging.ERROR)


def _run_dask(sweep, todo, parts, workers, scheduler, bar, base, log):
    try:
        from distributed import Client, LocalCluster, as_completed  # the optional [dask] extra
    except ImportError:
        raise ValueError("--executor dask needs the optional extra: pip install 'samplab[dask]'") from None
    cluster = None
    if scheduler is None:
        # the workers start with SIGINT ignored (inherited), as the local pool's do: on
        # Ctrl-C the parent alone is told and closes them, where each had printed its
        # KeyboardInterrupt traceback and its cancelled tasks' warnings
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            cluster = LocalCluster(n_workers=pool_size(workers or os.cpu_count() or 1, len(todo)),
                                   threads_per_worker=1, processes=True, dashboard_address=":0")
        finally:
            signal.signal(signal.SIGINT, previous)
    client = Client(scheduler or cluster)
    try:
        if log is not None and client.dashboard_link:
            log(f"dask dashboard: {client.dashboard_link}")
        # pure=False: each case is submitted once; retries cover lost workers
        futures = client.map(run_case, todo, seed=sweep.seed, trials=sweep.trials, base_dir=base,
                             pure=False, retries=3)
        index = {f.key: c for f, c in zip(futures, todo)}
        for future in as_completed(futures):
            case = index[future.key]
            if not _part_path(parts, case.index).exists():
                _write_part(parts, case.index, future.result())
            bar.update()
    except KeyboardInterrupt:
        # closing cancels the running cases, and each worker logged that as a WARNING
        if cluster is not None:                  # a user's scheduler's workers are theirs
            client.run(_quiet_cancellations)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def read_parts(parts):
    rows = []
    for path in sorted(Path(parts).glob("case-*.csv")):
        with open(path, newline="") as handle:
            rows.extend(csv.DictReader(handle))
    return rows


def combine(sweep, parts):
    """One tidy table of every (case, trial) row, sorted, as parquet or csv."""
    rows = read_parts(parts)
    rows.sort(key=lambda r: (int(r["case"]), int(r["trial"])))
    if len(rows) != len(sweep.cases) * sweep.trials:
        raise ValueError(f"sweep incomplete: {len(rows)} of {len(sweep.cases) * sweep.trials} "
                         "rows; run again with --resume")
    with atomic_path(sweep.output) as tmp:
        if str(sweep.output).endswith(".parquet"):
            import pyarrow as pa  # optional: parquet output
            import pyarrow.parquet as pq  # optional: parquet output

            table = pa.table({k: [_typed(k, r[k]) for r in rows] for k in COLUMNS})
            pq.write_table(table, tmp)
        else:
            with open(tmp, "w", newline="") as handle:
                writer = csv.DictWriter(handle, fieldnames=COLUMNS, lineterminator="\n")
                writer.writeheader()
                writer.writerows(rows)
    return sweep.output


def _typed(key, value):
    if key in ("case", "trial", "spp"):
        return int(value)
    if key in ("target", "kind", "sampler", "strategy"):
        return value
    return float(value)


def summary(path_or_rows):
    """Per case: mean RMSE with its SE, mean error (bias) with its SE, median seconds
    (the markdown of `summary_report`)."""
    return render_report(summary_report(path_or_rows), "markdown")


def summary_report(path_or_rows):
    """A sweep's table (a path or its rows) summarised per case as a `Report`: mean RMSE
    with its SE, mean error (bias) with its SE, median seconds a trial."""
    rows = read_table(path_or_rows) if not isinstance(path_or_rows, list) else path_or_rows
    groups = {}
    for r in rows:
        groups.setdefault(int(r["case"]), []).append(r)
    cases = []
    for case in sorted(groups):
        g = groups[case]
        rmse = np.array([float(r["rmse"]) for r in g])
        bias = np.array([float(r["mean_error"]) for r in g])
        sec = np.median([float(r["seconds"]) for r in g])
        if g[0]["kind"] == "integrand":          # one estimate per trial: RMSE over trials
            value = float(np.sqrt(np.mean(bias**2)))
            value_se = _se(bias**2) / (2 * value) if value > 0 else 0.0
        else:
            value, value_se = rmse.mean(), _se(rmse)
        cases.append({"case": case, "target": g[0]["target"], "sampler": g[0]["sampler"],
                      "strategy": g[0]["strategy"], "spp": g[0]["spp"], "rmse": float(value),
                      "rmse_se": float(value_se), "bias": float(bias.mean()), "bias_se": _se(bias),
                      "seconds": float(sec)})
    columns = [Column("case"), Column("target"), Column("sampler"), Column("strategy"),
               Column("spp"), Column("rmse", "RMSE", ".5f"), Column("rmse_se", "± SE", ".5f"),
               Column("bias", "bias", "+.5f"), Column("bias_se", "± SE", ".5f"),
               Column("seconds", "s/trial", ".4f")]
    return Report((table(columns, cases),), data=cases)


def _se(values):
    return float(np.std(values, ddof=1) / math.sqrt(len(values))) if len(values) > 1 else math.nan


def read_table(path):
    path = str(path)
    if path.endswith(".parquet"):
        import pyarrow.parquet as pq  # optional: parquet output
        return pq.read_table(path).to_pylist()
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))
