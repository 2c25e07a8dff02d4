"""Convergence rates: RMSE against sample count, with fitted slopes and their CIs."""

from __future__ import annotations

import numpy as np
from scipy import stats

import raytrace
import samplers
from raytrace import DEFAULT_STRATEGY, check_strategy
from samplers import check_int

from ._progress import progress_bar
from .cases import parse_sampler
from .integrands import get_integrand
from .intervals import grouped, interval_coverage

DEFAULT_COUNTS = tuple(2**k for k in range(4, 13))      # 16 .. 4096: powers of two for Sobol


def sampler_for(spec: str, dim: int):
    """A function ``(n, rng, batch) -> points (batch, n, dim)`` for a sampler spec
    (`analysis.cases.parse_sampler` on an integrand).

    ``NAME`` draws all ``dim`` dimensions jointly; ``NAME+pad`` draws 2D groups (and a
    1D remainder) stratified alone and paired by random permutations
    (`samplers.stratified_groups`), the shuffled 2D x 2D of the lecture.
    """
    return case_points(*parse_sampler(spec, target="integrand"), dim)


def case_points(name, strategy, dim):
    """`sampler_for` of a parsed case: ``strategy`` 'joint' draws the ``dim`` dimensions
    of sampler ``name`` jointly, 'shuffled' as 2D groups paired at random."""
    if strategy == "shuffled":
        groups = (2,) * (dim // 2) + ((1,) if dim % 2 else ())
        return lambda n, rng, batch: samplers.stratified_groups(n, groups, sampler=name,
                                                                rng=rng, batch=batch)
    fn = samplers.resolve(name)       # checked: a plugin's points are refused, not averaged
    return lambda n, rng, batch: fn(n, dim, rng=rng, batch=batch)


def fit_slope(counts, rmse, confidence=0.95):
    """Least-squares slope of log RMSE on log n, with a t-based confidence interval.

    Examples
    --------
    >>> s, (lo, hi) = fit_slope([16, 64, 256], [0.25, 0.125, 0.0625])
    >>> round(s, 12), round(lo, 12), round(hi, 12)
    (-0.5, -0.5, -0.5)
    """
    x, y = np.log(np.asarray(counts, float)), np.log(np.asarray(rmse, float))
    if len(x) < 3:
        raise ValueError(f"a slope with a confidence interval needs >= 3 sample counts, got {len(x)}")
    fit = stats.linregress(x, y)
    half = stats.t.ppf(0.5 + confidence / 2, len(x) - 2) * fit.stderr
    return float(fit.slope), (float(fit.slope - half), float(fit.slope + half))


def integration_errors(draw, n, integrand, trials, gen):
    """Signed errors of ``trials`` independent estimates of ``integrand`` with ``n`` samples.

    ``draw(n, gen, batch)`` returns points ``(batch, n, dim)``; the integrand is drawn
    first (the random edge is a new one per trial), then the patterns.
    """
    function, exact = integrand.draw(trials, gen)
    return function(draw(n, gen, trials)).mean(axis=-1) - exact


def convergence(integrand, sampler_specs, counts=DEFAULT_COUNTS, trials=64, *, rng=None,
                progress=None, replicates=None):
    """RMSE of every sampler at every sample count on an exact integrand.

    Parameters
    ----------
    integrand : str or Integrand
        A name from `analysis.INTEGRANDS`.
    sampler_specs : sequence of str
        Sampler names, or ``NAME+pad`` for padded 2D groups (see `sampler_for`).
    counts : sequence of int
        Sample counts, at least three.
    trials : int
        Independent estimates per (sampler, count), ``>= 2``.
    rng : {None, int, SeedSequence}, optional
        Root seed; every (sampler, count) gets its own spawned `SeedSequence`, so any
        one point of the curve can be reproduced alone.
    progress : bool, optional
        Progress bar on stderr (default: only on a terminal).
    replicates : int, optional
        R of the coverage columns: the trials, in disjoint groups of R, give
        ``trials // R`` intervals of the integral at each count
        (`analysis.intervals.interval_coverage`). Default: 8, or all the trials when
        there are fewer.

    Returns
    -------
    dict
        ``{"integrand": name, "trials": T, "replicates": R, "samplers": {spec: {"n",
        "rmse", "rmse_se", "slope", "slope_ci", "t_coverage", "bootstrap_t_coverage",
        "intervals"}}}``: coverage is the fraction of the ``intervals`` groups whose 95 %
        interval holds the exact integral.

    References
    ----------
    .. [1] A. Pilleboue, G. Singh, D. Coeurjolly, M. Kazhdan, V. Ostromoukhov,
       "Variance analysis for Monte Carlo integration", SIGGRAPH 2015.
    .. [2] P. Christensen, A. Kensler, C. Kilpatrick, "Progressive multi-jittered
       sample sequences", Computer Graphics Forum 37(4), 2018.
    """
    integrand = get_integrand(integrand) if isinstance(integrand, str) else integrand
    trials = check_int(trials, "trials", minimum=2)
    replicates = min(8, trials) if replicates is None else check_int(replicates, "replicates",
                                                                      minimum=2)
    if replicates > trials:
        raise ValueError(f"replicates must be at most trials ({trials}) to make one interval, "
                         f"got {replicates}")
    counts = [check_int(c, "counts[i]") for c in counts]
    specs = list(sampler_specs)
    draws = [sampler_for(spec, integrand.dim) for spec in specs]
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    children = iter(root.spawn(len(specs) * len(counts)))
    result = {"integrand": integrand.name, "dim": integrand.dim, "trials": trials,
              "replicates": replicates, "samplers": {}}
    bar = progress_bar(len(specs) * len(counts), progress, label="samplab convergence")
    for spec, draw in zip(specs, draws):
        errors = []
        for n in counts:
            seed = next(children)
            errors.append(integration_errors(draw, n, integrand, trials, np.random.default_rng(seed)))
            bar.update()
        curve = _curve(counts, [e ** 2 for e in errors])
        # an error is an estimate minus the exact integral: intervals of the errors hold 0
        # exactly when intervals of the estimates hold the integral (the random edge too)
        curve.update(_coverage([grouped(e, replicates) for e in errors], 0.0, seed))
        result["samplers"][spec] = curve
    bar.close()
    return result


def _coverage(replicate_sets, truth, seed):
    """The coverage columns of one curve: per count, the fraction of columns of
    ``replicate_sets[i]`` (R, ...) whose interval holds ``truth``; the bootstrap draws
    from a child of ``seed``, the curve's last `SeedSequence`."""
    gen = np.random.default_rng(seed.spawn(1)[0])
    per = [interval_coverage(x, truth, rng=gen) for x in replicate_sets]
    return {"t_coverage": [c["t"] for c in per],
            "bootstrap_t_coverage": [c["bootstrap-t"] for c in per],
            "constant_missed": [c["constant_missed"] for c in per],
            "intervals": [c["columns"] for c in per]}


def _curve(counts, squared):
    """RMSE, its standard error and the fitted slope from per-trial squared errors.

    ``squared[i]`` holds one squared error per trial at ``counts[i]``; the SE of the
    root comes from the delta method, se(sqrt(m)) = se(m) / (2 sqrt(m)).
    """
    rmse, rmse_se = [], []
    for values in squared:
        mse = float(np.mean(values))
        rmse.append(float(np.sqrt(mse)))
        rmse_se.append(float(np.std(values, ddof=1) / np.sqrt(len(values)) / (2 * np.sqrt(mse)))
                       if mse > 0 else 0.0)
    slope, ci = fit_slope(counts, rmse)
    return {"n": list(counts), "rmse": rmse, "rmse_se": rmse_se, "slope": slope,
            "slope_ci": list(ci)}


DEFAULT_SCENE_COUNTS = (4, 16, 64, 256)


def scene_convergence(scene, sampler_specs, counts=DEFAULT_SCENE_COUNTS, trials=8, *, rng=None,
                      strategy=DEFAULT_STRATEGY, workers=None, progress=None):
    """Pixel RMSE of renders against the scene's reference, at every spp.

    ``strategy`` is that of a spec without a suffix (``NAME+joint`` and
    ``NAME+identity`` keep theirs); ``workers`` threads render each image; ``progress``
    draws a bar on stderr (None: only on a terminal).

    The RMSE is over all pixels and trials; every (sampler, spp) gets its own spawned
    seed. The reference's own bound is reported beside the curves (0 when exact):
    a measured RMSE is within that bound of the true one.

    Returns
    -------
    dict
        Like `convergence`, with ``"scene"``, ``"reference_exact"`` and
        ``"reference_bound"`` in place of the integrand; the coverage columns count
        pixels (each pixel's ``trials`` renders are its replicates).
    """
    scene = raytrace.load_scene(scene)
    trials = check_int(trials, "trials", minimum=2)
    counts = [check_int(c, "counts[i]") for c in counts]
    check_strategy(strategy)
    specs = [(spec, *parse_sampler(spec, strategy)) for spec in sampler_specs]
    ref = raytrace.reference(scene)
    bar = progress_bar(len(specs) * len(counts) * trials, progress, label="samplab convergence")
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    children = iter(root.spawn(len(specs) * len(counts)))
    result = {"scene": scene.name, "trials": trials, "reference_exact": ref.exact,
              "reference_bound": ref.max_bound, "samplers": {}}
    for spec, name, used in specs:
        squared, covered = [], []
        for n in counts:
            child = next(children)
            images = []
            for seed in child.spawn(trials):
                images.append(raytrace.render(scene, name, n, strategy=used, rng=seed,
                                              workers=workers))
                bar.update()
            squared.append([np.mean((image - ref.image) ** 2) for image in images])
            # every pixel's trials are R = trials replicates: the fraction of pixels
            # covered, counted now so that one count's renders are held at a time
            covered.append(_coverage([np.stack(images)], ref.image, child))
            del images
        curve = _curve(counts, squared)
        curve.update({key: [c[key][0] for c in covered] for key in covered[0]})
        result["samplers"][spec] = curve
    bar.close()
    return result
