"""Every point-set metric of a stack of realisations, in one dict (``samplab analyse``),
and the discrepancies of samplers' patterns (``samplab discrepancy``), with their reports."""

from __future__ import annotations

import math

import numpy as np

import samplers

from ._progress import progress_bar
from .best_known import TABULATED, best_known_star, compare_star
from .defaults import POINT_BYTES
from .discrepancy import discrepancies, discrepancy_summary, left_out_note
from .results import Column, Report, table
from .spatial import spatial_statistics
from .spectrum import _power, anisotropy, effective_nyquist, oscillation, radial_average

# The oscillation window of PSA reaches nu_osc + 5 sqrt(N); 6 sqrt(N) frequencies cover
# it for blue noise. Past 512 the exact periodogram costs seconds per pattern, so a
# larger window is left to an explicit k_max (the result then says it was cut).
SPECTRAL_K_MAX_CAP = 512


def default_k_max(n: int) -> int:
    """Frequencies of the periodogram behind the spectral metrics of n-point patterns."""
    return max(16, min(math.ceil(6 * math.sqrt(n)), SPECTRAL_K_MAX_CAP))


def point_metrics(patterns, k_max=None, progress=None):
    """Every metric of a stack of 2D realisations (k, n, 2), averaged over realisations.

    Discrepancies (scipy's L2 closed forms, O(n log n) in 2D, and the exact star),
    spatial statistics (torus
    distances in d_hex units, bond-orientational order), and from the mean exact
    periodogram: PSA's effective Nyquist frequency and oscillation (in PSA's unit),
    the mean radial power below half the grid Nyquist frequency and the mean
    anisotropy up to 2 sqrt(N) (at least 16 frequencies). ``progress`` draws a bar on
    stderr, two steps per realisation (None: only on a terminal).
    """
    patterns = np.asarray(patterns, dtype=np.float64)
    if patterns.ndim != 3 or patterns.shape[2] != 2:
        raise ValueError(f"point files must hold 2D points, got shape {patterns.shape[1:]}")
    n = patterns.shape[1]
    k_max = k_max or default_k_max(n)
    # The periodogram first: its chunks of exponentials (about 240 MB at k_max = 512)
    # are then freed before the discrepancies load their compiled kernels (numba and
    # LLVM, about 150 MB), so the two never add up in the peak memory (65,536 points:
    # 490 MB the other way round, 310 MB this way).
    bar = progress_bar(2 * len(patterns), progress, label="samplab analyse")
    mean_p = 0.0
    for p in patterns:
        mean_p = mean_p + _power(p[None], k_max)[0]
        bar.update()
    mean_p = mean_p / len(patterns)
    rows = []
    for p in patterns:
        rows.append({**discrepancies(p), **spatial_statistics(p)})
        bar.update()
    bar.close()
    metrics = {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}
    low_k = min(k_max, max(16, int(2 * np.sqrt(n))))
    window = mean_p[k_max - low_k:k_max + low_k + 1, k_max - low_k:k_max + low_k + 1]
    _, radial = radial_average(window)
    _, aniso = anisotropy(window)
    low = radial[1:max(2, int(0.5 * np.sqrt(n)))]
    osc = oscillation(mean_p, n)
    best = compare_star(metrics["star"], n)
    metrics.update({"star_best_known": best["best_known"], "star_ratio": best["ratio"]})
    metrics.update({"realisations": len(patterns), "n": n, "k_max": k_max,
                    "effective_nyquist": effective_nyquist(mean_p, n),
                    "oscillation": osc["oscillation"], "nu_osc": osc["nu_osc"],
                    "oscillation_window_complete": int(osc["window_complete"]),
                    "radial_power_low_mean": float(low.mean()),
                    "anisotropy_db_mean": float(np.nanmean(aniso[1:]))})
    return metrics


def sampler_discrepancies(names, n, dim=None, trials=16, *, seed=0, on_plan=None):
    """Mean and spread of every discrepancy (`discrepancy_summary`) over ``trials``
    patterns of ``n`` points of each sampler in ``names`` (in its default dimension, or
    ``dim``): a list of ``{"sampler", "n", "dim", "trials", "seed", "discrepancy"}``.
    Every input is checked before any pattern is drawn; ``on_plan(notes, patterns)`` is
    then called with the lines a report prints first (the discrepancies left out) and
    the number of 2D-or-less patterns whose cost grows as n log^2 n."""
    infos = [samplers.info(name) for name in names]
    trials = samplers.check_int(trials, "--trials", minimum=2)
    dims = [info.default_dim if dim is None else dim for info in infos]
    for d in sorted(set(dims)):
        samplers.check_memory(float(n) * d * trials * POINT_BYTES["binary"],
                              f"--n {n} x {trials} patterns in {d} dimensions")
    for info in infos:
        info.check_spp(n, "-n")
    notes = [note for note in (left_out_note(n, d) for d in sorted(set(dims))) if note]
    if on_plan is not None:
        on_plan(notes, trials * sum(d <= 2 for d in dims))
    results = []
    seeds = np.random.SeedSequence(seed).spawn(len(names))
    for name, info, d, child in zip(names, infos, dims, seeds):
        # one sampler alone keeps the seed it always had, so its numbers do not move
        patterns = info(n, d, rng=seed if len(names) == 1 else child, batch=trials)
        results.append({"sampler": name, "n": n, "dim": d, "trials": trials, "seed": seed,
                        "discrepancy": discrepancy_summary(patterns)})
    return results


def discrepancy_report(results):
    """`sampler_discrepancies`' results as a `Report`: a table per sampler."""
    columns = [Column("discrepancy"), Column("mean", format=".6g"), Column("std", format=".3g")]
    tables = [table(columns, [{"discrepancy": key, "sampler": r["sampler"], **s}
                              for key, s in r["discrepancy"].items()],
                    title=f"{r['sampler']}, n = {r['n']}, dim = {r['dim']}, {r['trials']} "
                          f"patterns, seed {r['seed']}")
              for r in results]
    return Report(tuple(tables), data=results[0] if len(results) == 1 else results)


def point_metrics_report(metrics, source):
    """`point_metrics`' dict of the point file ``source`` as a `Report`."""
    count = metrics["realisations"]
    title = (f"{source}: {count} realisation{'s' if count != 1 else ''} of {metrics['n']} "
             f"points (periodogram to k_max = {metrics['k_max']})")
    rows = [{"metric": key, "value": value} for key, value in metrics.items()
            if key not in ("realisations", "n", "k_max") and value is not None]
    best = best_known_star(metrics["n"])
    if best is None:
        note = (f"(no best-known star discrepancy is tabulated for n = {metrics['n']}; "
                f"the table holds {TABULATED})")
    else:
        what = "optimal" if best["optimal"] else "lowest published"
        note = (f"star_best_known: the {what} star discrepancy of {metrics['n']} points in "
                f"2D, {best['source']}; star_ratio = star / star_best_known")
    return Report((table([Column("metric"), Column("value", format=".6g")], rows, title),),
                  data=metrics, notes=(note,))
