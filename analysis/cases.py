"""A case, the one vocabulary of every study: a sampler, its sample count (spp on a
scene, points on an integrand) and the strategy that pairs its dimensions (`Case`),
parsed once from what a user writes (`parse_sampler`: ``NAME``, ``NAME+joint``,
``NAME+identity``, ``NAME+pad``), and checked before any work: whether each case can run
on the scene, which samplers apply, the adaptive rows, and whether an error table's
renders in flight and kept images fit in memory."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

import samplers
from raytrace import DEFAULT_STRATEGY, camera_samples, check_strategy, render_memory
from raytrace.adaptive import check_four_corners, check_variance_adaptive
from samplers import available_memory, check_memory


class Case(NamedTuple):
    """One measured case: ``sampler`` (a registered name or a plugin's spec), ``count``
    (samples per pixel on a scene, points per pattern on an integrand) and ``strategy``
    (one of `raytrace.STRATEGIES`, or 'adaptive' for an error table's budget rows)."""

    sampler: str
    count: int
    strategy: str = DEFAULT_STRATEGY


#: a sampler spec's suffix and the strategy it names; on an integrand a bare name draws
#: every dimension jointly and +pad pairs 2D groups at random (the scene's shuffled)
SUFFIXES = {"+joint": "joint", "+identity": "identity", "+pad": "shuffled"}
TARGETS = ("scene", "integrand")


def parse_sampler(spec, strategy=None, *, target="scene"):
    """``(name, strategy)`` of a sampler spec, the one reading of the suffixes: on a scene
    ``NAME`` takes ``strategy`` (default shuffled), ``NAME+joint`` and ``NAME+identity``
    theirs; on an integrand ``NAME`` is joint and ``NAME+pad`` shuffled. The name is
    resolved (`samplers.resolve`: an unknown one is a ValueError naming it and the
    known ones; a sampler given as a function is taken as it is).

    Examples
    --------
    >>> parse_sampler("jittered+joint")
    ('jittered', 'joint')
    >>> parse_sampler("sobol+pad", target="integrand")
    ('sobol', 'shuffled')
    """
    if target not in TARGETS:
        raise ValueError(f"target must be one of {', '.join(TARGETS)}, got {target!r}")
    name, suffix = spec, ""
    for ending in SUFFIXES:
        if isinstance(spec, str) and spec.endswith(ending):
            name, suffix = spec[: -len(ending)], ending
            break
    if target == "scene" and suffix == "+pad":
        raise ValueError(f"sampler {spec!r}: +pad is for integrands; a scene pads its pixel, lens "
                         f"and time groups already (strategy shuffled): write {name!r}, or "
                         f"{name + '+joint'!r} for one pattern over all dimensions")
    if target == "integrand" and suffix == "+identity":
        raise ValueError(f"sampler {spec!r}: +identity is for scenes; on an integrand write "
                         f"{name!r} (joint) or {name + '+pad'!r} (2D groups paired at random)")
    samplers.resolve(name)
    if suffix:
        return name, SUFFIXES[suffix]
    if target == "integrand":
        return name, "joint"
    return name, check_strategy(DEFAULT_STRATEGY if strategy is None else strategy)

#: the adaptive rows a table takes (adaptive=), by the samplers' names in raytrace.adaptive
ADAPTIVE = {"four-corners": "four-corners", "variance": "variance-adaptive"}


def check_case(scene, sampler, spp, strategy):
    """Raise ValueError (naming sampler, spp and strategy) if the case cannot run."""
    try:
        camera_samples(scene, sampler, spp, strategy, np.random.default_rng(0), 1)
    except ValueError as exc:
        raise ValueError(f"sampler {sampler!r} cannot make {spp} samples per pixel with "
                         f"strategy {strategy!r} on scene {scene.name!r}: {exc}") from None


def _check_adaptive(scene, name, budget):
    """Raise before any work if an adaptive row cannot run on this scene and budget."""
    if name == "four-corners":
        check_four_corners(scene, budget)
    else:
        check_variance_adaptive(budget)


def applicable_samplers(scene, spps, strategy, left_out=None):
    """Registered samplers (but the serial ones) that can run every asked case; the others
    go into ``left_out`` (a list, if given) as ``{"sampler", "reason"}``."""
    names = []
    for name in samplers.names():
        if samplers.info(name).serial:          # only when asked for by name
            if left_out is not None:
                left_out.append({"sampler": name, "reason": "serial (slow); name it in "
                                 "samplers= (--samplers) to include it"})
            continue
        try:
            for spp in spps:
                check_case(scene, name, spp, strategy)
        except ValueError as exc:
            if left_out is not None:
                left_out.append({"sampler": name, "reason": str(exc).split(": ", 1)[-1]})
            continue
        names.append(name)
    return names


def _check_table_memory(scene, cases, trials, workers):
    """ValueError before any work when the renders in flight and the kept images will not
    fit (a table at 10**8 spp died after 78 s in a worker the kernel had killed)."""
    columns, rows = scene.camera.resolution
    largest = max(spp for _, spp, _ in cases)
    # every trial's image is kept, then stacked per case (a second copy of one case)
    kept = 8 * columns * rows * (len(cases) * trials + trials)
    # when the kept images alone do not fit, no --spp or --workers will help
    hint = (f"; lower --resolution (now {columns}x{rows}), --trials or --samplers"
            if kept > available_memory() else "; lower --spp, --trials or --workers")
    check_memory(kept + min(workers, len(cases) * trials) * render_memory(scene, largest),
                 f"the table ({len(cases)} case{'s' if len(cases) > 1 else ''} x {trials} trials, "
                 f"spp up to {largest}, "
                 f"{workers} workers)", hint)


def _check_lists(spps, strategies, asked):
    """ValueError for no count, a duplicate count, strategy or sampler (duplicate
    rows), or an unknown strategy."""
    if not spps:
        raise ValueError("spp must name at least one sample count")
    for what, values in (("spp", spps), ("strategies", list(strategies)),
                         ("samplers", list(asked or ()))):
        if len(set(values)) != len(values):
            twice = next(v for v in values if values.count(v) > 1)
            raise ValueError(f"{what} names {twice} twice (duplicate rows); give each once")
    for strategy in strategies:
        check_strategy(strategy, hint=" (adaptive rows come from adaptive=, --adaptive on the "
                       "command line)")


def _table_samplers(scene, asked, spps, strategies, left_out):
    """The rows' samplers: those ``asked`` for (each resolved: an unknown name is an
    error), or every one that applies (the others into ``left_out``, with the reason)."""
    if asked is None:
        names = applicable_samplers(scene, spps, strategies[0], left_out)
    else:
        names = list(asked)
        for name in names:
            samplers.info(name)
    if not names:
        raise ValueError("no sampler applies to this scene and these sample counts")
    return names


def _adaptive_cases(scene, adaptive, budget):
    """(sampler, budget, 'adaptive') of each adaptive row, checked."""
    cases = []
    for kind in adaptive:
        if kind not in ADAPTIVE:
            raise ValueError(f"adaptive must be one of {list(ADAPTIVE)}, got {kind!r}")
        _check_adaptive(scene, ADAPTIVE[kind], budget)
        cases.append(Case(ADAPTIVE[kind], budget, "adaptive"))
    return cases
