"""Coverage of error bars against the number of replicates R behind each one.

For every sampler, on an integrand with an exact integral and on a scene with an exact
reference: draw independent replicates, form disjoint groups of R, and count how often
each group's 95 % Student-t and bootstrap-t intervals hold the exact value. Two controls
show the failures the randomisation is there to prevent: the unscrambled Sobol points
(every replicate the same set: an interval of width 0) and Owen-scrambled Sobol points
whose replicates in a group share the scramble of their first dimension (replicates
that are not independent).
"""

from __future__ import annotations

import math

import numpy as np

import raytrace
import samplers
from samplers import check_int

from .._progress import progress_bar
from ..integrands import get_integrand
from ..defaults import COVERAGE_INTERVALS as DEFAULT_INTERVALS
from ..defaults import COVERAGE_PER_INTERVAL as DEFAULT_PER_INTERVAL
from ..defaults import COVERAGE_SAMPLERS as DEFAULT_SAMPLERS
from ..intervals import grouped, interval_coverage
from ..results import Column, Report, table
from ..cases import check_case, parse_sampler
from ..convergence import sampler_for

CONTROLS = ("unscrambled", "shared-scramble")


def _unscrambled(n, dim, count, gen):
    """The first n Sobol points, the same in every replicate (no randomisation)."""
    from scipy.stats import qmc  # on use: scipy.stats costs 0.7 s to import

    return np.broadcast_to(qmc.Sobol(dim, scramble=False).random(n), (count, n, dim))


def _shared_scramble(pool, per_interval):
    """Owen-scrambled Sobol patterns (``pool``) whose replicates share, within each group
    of ``per_interval``, the first replicate's first dimension (and so its scramble)."""
    groups = len(pool) // per_interval
    # group g holds replicates g R .. g R + R - 1 (the layout `grouped` reads)
    by_group = pool[:groups * per_interval].reshape(groups, per_interval, *pool.shape[1:]).copy()
    by_group[:, 1:, :, 0] = by_group[:, :1, :, 0]
    return by_group.reshape(-1, *pool.shape[1:])


def _errors(points, integrand, gen):
    """The errors of the estimates of ``integrand`` from patterns ``points``."""
    function, exact = integrand.draw(len(points), gen)
    return function(np.asarray(points, dtype=np.float64)).mean(axis=-1) - exact


def _tally(groups, truth, gen):
    """Coverage of one R: dict of the t and bootstrap-t coverage, their binomial SEs
    over the intervals (columns), the zero-width misses and the interval count."""
    c = interval_coverage(groups, truth, rng=gen)
    count = c["columns"]
    return {"t": c["t"], "bootstrap_t": c["bootstrap-t"],
            "t_se": math.sqrt(c["t"] * (1 - c["t"]) / count),
            "bootstrap_t_se": math.sqrt(c["bootstrap-t"] * (1 - c["bootstrap-t"]) / count),
            "constant_missed": c["constant_missed"], "intervals": count}


def _curve(rows):
    keys = ("t", "bootstrap_t", "t_se", "bootstrap_t_se", "constant_missed", "intervals")
    return {key: [row[key] for row in rows] for key in keys}


def integrand_coverage(integrand, specs, n, per_interval, intervals, root, bar, controls):
    """The integrand panel: per sampler (and control), coverage at every R."""
    largest = max(per_interval)
    out = {}
    for spec in specs:
        draw = sampler_for(spec, integrand.dim)
        gen = np.random.default_rng(root.spawn(1)[0])
        pool = _errors(draw(n, gen, intervals * largest), integrand, gen)
        # the first intervals x R errors of one pool, in groups of R, for every R
        out[spec] = _curve([_tally(grouped(pool[:intervals * r], r), 0.0, gen)
                            for r in per_interval])
        bar.update()
    for control in controls:
        rows = []
        gen = np.random.default_rng(root.spawn(1)[0])
        if control == "shared-scramble":
            pool = samplers.get("sobol-owen")(n, integrand.dim, rng=gen, batch=intervals * largest)
        for r in per_interval:
            points = (_unscrambled(n, integrand.dim, intervals * r, gen) if control == "unscrambled"
                      else _shared_scramble(pool[:intervals * r], r))
            rows.append(_tally(grouped(_errors(points, integrand, gen), r), 0.0, gen))
        out[control] = _curve(rows)
        bar.update()
    return out


def scene_coverage(scene, specs, spp, per_interval, trials, root, bar, workers):
    """The scene panel: per sampler, ``trials`` renders; every pixel's renders in
    disjoint groups of R, coverage over groups and pixels, at every R."""
    reference = raytrace.reference(scene)
    out = {}
    for spec in specs:
        name, strategy = parse_sampler(spec)
        child = root.spawn(1)[0]
        images = []
        for seed in child.spawn(trials):
            images.append(raytrace.render(scene, name, spp, strategy=strategy, rng=seed,
                                          workers=workers))
            bar.update()
        images = np.stack(images)
        gen = np.random.default_rng(child.spawn(1)[0])
        out[spec] = _curve([_tally(grouped(images, r), reference.image, gen)
                            for r in per_interval])
    return out, reference


def _check_cases(specs, integrand, n, scene, spp):
    """Every sampler on the integrand and the scene, tried once before any work."""
    for spec in specs:
        if integrand is not None:
            draw = sampler_for(spec, integrand.dim)
            try:
                draw(n, 0, 1)
            except ValueError as exc:
                raise ValueError(f"sampler {spec!r} cannot draw n={n} points in "
                                 f"{integrand.dim}D for {integrand.name!r}: {exc}") from None
        if scene is not None:
            name, strategy = parse_sampler(spec)
            check_case(scene, name, spp, strategy)


def _check_counts(per_interval, trials):
    """(the values of R, the scene's trials), checked: each R >= 2 and named once, the
    trials (default: the largest R) enough for one interval of the largest."""
    per_interval = [check_int(r, "per_interval[i]", minimum=2) for r in per_interval]
    if not per_interval:
        raise ValueError("per_interval must name at least one R >= 2")
    if len(set(per_interval)) != len(per_interval):
        raise ValueError(f"per_interval names an R twice: {per_interval}")
    trials = max(per_interval) if trials is None else check_int(trials, "trials", minimum=2)
    if trials < max(per_interval):
        raise ValueError(f"trials must be at least the largest R ({max(per_interval)}) to make "
                         f"one interval of it, got {trials}")
    return per_interval, trials


def coverage_study(integrand="sum-ueu", scene="checker-tilted", samplers=DEFAULT_SAMPLERS, *,
                   n=256, spp=16, per_interval=DEFAULT_PER_INTERVAL, intervals=DEFAULT_INTERVALS,
                   trials=None, controls=CONTROLS, rng=None, workers=None, progress=None):
    """Empirical coverage of 95 % Student-t and bootstrap-t intervals against R.

    Parameters
    ----------
    integrand : str or Integrand or None
        An integrand with an exact integral (`analysis.INTEGRANDS`); None skips it.
    scene : str or Scene or None
        A scene with an exact reference; None skips it.
    samplers : sequence of str
        Sampler names (or ``module:function``) drawn ``n`` points per pattern on the
        integrand and ``spp`` samples per pixel on the scene.
    n, spp : int
    per_interval : sequence of int
        The values of R, each >= 2.
    intervals : int
        Intervals per R on the integrand (each from its own R replicates).
    trials : int, optional
        Renders per sampler on the scene (default: the largest R); a pixel's renders in
        groups of R give ``trials // R`` intervals per pixel.
    controls : sequence of {'unscrambled', 'shared-scramble'}
        Failure controls on the integrand (see the module docstring).
    rng : {None, int, SeedSequence}
        Root seed; every sampler and control draws from its own spawned child.
    workers : int, optional
        Threads per render.
    progress : bool, optional

    Returns
    -------
    dict
        ``{"level", "per_interval", "integrand": {"name", "n", "intervals", "curves"} or
        None, "scene": {"name", "spp", "trials", "reference_exact", "curves"} or None}``;
        each curve holds per R the coverage ``t`` and ``bootstrap_t``, their binomial
        SEs, ``constant_missed`` and the interval count.

    References
    ----------
    .. [1] P. L'Ecuyer, M. K. Nakayama, A. B. Owen, B. Tuffin, "Confidence intervals for
       randomized quasi-Monte Carlo estimators", Proc. 2023 Winter Simulation
       Conference, 445-456.
    .. [2] A. B. Owen, "Practical Quasi-Monte Carlo Integration", 2023, chapter 17.
    """
    per_interval, trials = _check_counts(per_interval, trials)
    n, spp = check_int(n, "n"), check_int(spp, "spp")
    intervals = check_int(intervals, "intervals", minimum=1)
    specs = list(samplers)
    if not specs:
        raise ValueError("samplers must name at least one sampler")
    unknown = [c for c in controls if c not in CONTROLS]
    if unknown:
        raise ValueError(f"controls must be from {list(CONTROLS)}, got {unknown[0]!r}")
    if integrand is None and scene is None:
        raise ValueError("give an integrand, a scene or both")
    integrand = get_integrand(integrand) if isinstance(integrand, str) else integrand
    scene = raytrace.load_scene(scene) if scene is not None else None
    _check_cases(specs, integrand, n, scene, spp)
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    steps = ((len(specs) + len(controls)) if integrand is not None else 0) + \
        (len(specs) * trials if scene is not None else 0)
    bar = progress_bar(steps, progress, label="samplab coverage")
    result = {"level": 0.95, "per_interval": per_interval, "integrand": None, "scene": None}
    try:
        if integrand is not None:
            curves = integrand_coverage(integrand, specs, n, per_interval, intervals,
                                        root.spawn(1)[0], bar, list(controls))
            result["integrand"] = {"name": integrand.name, "dim": integrand.dim, "n": n,
                                   "intervals": intervals, "curves": curves}
        if scene is not None:
            curves, reference = scene_coverage(scene, specs, spp, per_interval, trials,
                                               root.spawn(1)[0], bar, workers)
            result["scene"] = {"name": scene.name, "spp": spp, "trials": trials,
                               "pixels": int(reference.image.size),
                               "reference_exact": reference.exact, "curves": curves}
    finally:
        bar.close()
    return result


def pool_coverage(pool, truth=0.0, per_interval=(5, 10, 20), intervals=20000, *, rng=None):
    """Coverage of intervals from R values drawn with replacement from a pool of
    independent estimates: the second stage of L'Ecuyer et al. (2023), who stored
    10,000 RQMC estimates per case and drew each interval's R replicates from them.

    Parameters
    ----------
    pool : array_like, shape (N,)
        Independent estimates (for example one of their RepsRQMC files, or
        samplab's errors of one sampler on `analysis.INTEGRANDS`).
    truth : float
    per_interval : sequence of int
    intervals : int
        Intervals per R.
    rng : seed of the draws and the bootstrap.

    Returns
    -------
    dict
        ``{R: {"t", "bootstrap_t", "t_se", "bootstrap_t_se", "constant_missed",
        "intervals"}}``, plus ``"variance"``, ``"skewness"`` and ``"excess_kurtosis"``
        of the pool.
    """
    from scipy import stats  # on use: scipy.stats costs 0.7 s to import
    values = np.asarray(pool, dtype=np.float64).ravel()
    if values.size < 2:
        raise ValueError(f"pool must hold at least 2 estimates, got {values.size}")
    intervals = check_int(intervals, "intervals", minimum=1)
    gen = np.random.default_rng(rng)
    out = {"variance": float(values.var(ddof=1)), "skewness": float(stats.skew(values)),
           "excess_kurtosis": float(stats.kurtosis(values))}
    for r in per_interval:
        r = check_int(r, "per_interval[i]", minimum=2)
        draws = values[gen.integers(0, values.size, (r, intervals))]
        out[r] = _tally(draws, truth, gen)
    return out


def coverage_report(result):
    """`coverage_study`'s result as a `Report`: a table per part (integrand, scene), a
    row per sampler, a column per R showing 't / bootstrap-t' (csv: each value apart)."""
    per = result["per_interval"]
    columns = [Column("sampler")]
    for r in per:
        columns += [Column(f"R={r}", csv=False), Column(f"t_R{r}", shown=False),
                    Column(f"bootstrap_t_R{r}", shown=False)]
    tables = []
    for key in ("integrand", "scene"):
        part = result[key]
        if part is None:
            continue
        what = (f"integrand {part['name']}, n = {part['n']}, {part['intervals']} intervals "
                "per R" if key == "integrand" else
                f"scene {part['name']}, {part['spp']} spp, {part['pixels']} pixels x "
                f"{part['trials']} renders")
        if key == "scene" and not part["reference_exact"]:
            what += " (the reference is bounded, not exact: coverage is against it)"
        rows = []
        for spec, curve in part["curves"].items():
            row = {"sampler": spec}
            for r, t, b in zip(per, curve["t"], curve["bootstrap_t"]):
                row.update({f"R={r}": f"{t:.3f} / {b:.3f}", f"t_R{r}": t, f"bootstrap_t_R{r}": b})
            rows.append(row)
        tables.append(table(columns, rows,
                            f"Coverage of 95 % intervals (Student-t / bootstrap-t), {what}:"))
    note = ("Binomial SE of a coverage near 0.95 over m intervals: sqrt(0.95 x 0.05 / m) "
            "(0.011 at m = 400); the --data json has every SE and the zero-width misses.")
    return Report(tuple(tables), data=result, notes=(note,))
