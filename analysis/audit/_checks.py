"""The audit's checks as one table: what each measures, the claim it settles, and its
lines of the report card.

A check is a `Check`: ``measure(points)`` adds its entries to the report (it may read
the entries of the checks before it), ``verdict(report, expected)`` returns (measured,
holds) for its claim (holds None where the claim does not apply), and ``rows(report)``
its rows of the report card, (check, result) pairs. `audit_points`, `evaluate_claims` and the card are loops
over `CHECKS`; a new claim is one `Check` here (and its default in
`samplers._registry.DEFAULT_CLAIMS` if every sampler should claim it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from samplers import fibonacci_index

from ..best_known import TABULATED, compare_star
from ._projections import projections
from ._randomization import randomization
from ._replicates import replicate_independence, uniform_p
from ._slopes import class_holds
from ._structure import declared_grid, latin, lattice_closed_fraction, progressive, t_values

# a pooled KS p-value below this fails an 'unbiased' claim (false alarm 1e-3 a dimension)
UNIFORM_ALPHA = 1e-3


@dataclass(frozen=True)
class Points:
    """What every check reads: the replicates (R, n, d) as given and clipped into
    [0, 1), whether they were inside, the claims (for a declared grid) and the slopes
    measured by `audit_sampler` (None for a point file)."""

    data: np.ndarray
    clipped: np.ndarray
    inside: bool
    claims: dict
    slopes: dict | None

    @property
    def count(self):
        return self.data.shape[0]

    @property
    def n(self):
        return self.data.shape[1]

    @property
    def dim(self):
        return self.data.shape[2]


@dataclass(frozen=True)
class Check:
    """One check: its name (the claim it settles, if any), ``measure(points, report)`` ->
    report entries, ``verdict(report, expected)`` -> (measured, holds) or None for a
    check no sampler claims, ``rows(report)`` -> its (check, result) rows of the card."""

    name: str
    measure: Callable
    verdict: Callable | None
    rows: Callable


def power_of_two(n):
    return n >= 1 and n & (n - 1) == 0


def short(value):
    """A measured value as the card prints it."""
    if isinstance(value, float):
        return f"{value:.3g}"
    if isinstance(value, list):
        return "[" + ", ".join(short(v) for v in value) + "]"
    if isinstance(value, dict):
        return ", ".join(f"{k}: {short(v)}" for k, v in value.items())
    return str(value)


# -- Latin -------------------------------------------------------------------------

def _latin(points, report):
    flags = [latin(r) for r in points.clipped]
    return {"latin": [all(f[k] for f in flags) for k in range(points.dim)]}


def _latin_verdict(report, expected):
    applies = expected is True or (expected == "power-of-two" and power_of_two(report["n"]))
    return report["latin"], all(report["latin"]) if applies else None


def _latin_rows(report):
    return [("Latin (one point per 1/n interval), per dimension", report["latin"])]


# -- the t-value of each 2D projection ---------------------------------------------

def _t_value(points, report):
    # a point outside [0, 1) has no digits to count: no t-value for such a set
    if not (points.n >= 2 and power_of_two(points.n) and points.dim >= 2 and points.inside):
        return {"t_value": None}
    worst = {}
    for r in points.clipped:
        for pair, t in t_values(r).items():
            worst[pair] = max(worst.get(pair, 0), t)
    return {"t_value": worst}


def _t_value_verdict(report, expected):
    measured = None if report["t_value"] is None else report["t_value"].get("0,1")
    return measured, None if measured is None else measured <= expected


def _t_value_rows(report):
    t = report["t_value"]
    return [("t-value of each 2D projection (base 2, n = 2^m)",
             short(t) if t is not None else "n/a (n not a power of two)")]


# -- progressive prefixes and blocks -----------------------------------------------

def _progressive(points, report):
    if points.dim < 2 or points.n < 2:
        return {"progressive": None}
    results = [progressive(r) for r in points.clipped]
    return {"progressive": {"prefixes": all(p["prefixes"] for p in results),
                            "blocks": all(p["blocks"] for p in results)}}


def _progressive_verdict(report, expected):
    measured = report["progressive"]
    return measured, None if measured is None else (measured["prefixes"] and measured["blocks"]) == expected


def _progressive_rows(report):
    prog = report["progressive"]
    text = "n/a" if prog is None else f"{prog['prefixes']} / {prog['blocks']}"
    return [("power-of-two prefixes / aligned blocks are (0, m, 2)-nets", text)]


# -- randomisation -----------------------------------------------------------------

def _randomization(points, report):
    nets = [tuple(int(v) for v in pair.split(","))
            for pair, t in (report["t_value"] or {}).items() if t == 0]
    return {"randomization": randomization(points.clipped, net_pairs=nets)}


def _randomization_verdict(report, expected):
    # a scramble of a base-2 net is told apart on 2^m points only
    applies = not (expected in ("owen", "affine") and (report["t_value"] is None or report["n"] < 4))
    return report["randomization"], report["randomization"] == expected if applies else None


def _randomization_rows(report):
    return [("randomisation", report["randomization"])]


# -- rank-1 lattices ---------------------------------------------------------------

def _lattice(points, report):
    # the smallest fraction over replicates of random triples x_i - x_j + x_k that land
    # on a point (1 for every shifted rank-1 lattice)
    if points.n < 2:
        return {"lattice": None}
    return {"lattice": min(lattice_closed_fraction(r, rng=index)
                           for index, r in enumerate(points.clipped))}


def _lattice_verdict(report, expected):
    # 'rules': a lattice at 2^m points, and at Fibonacci numbers in 2D (the counts the
    # lattice sampler has rules for; other counts are a sequence's prefix)
    measured, n = report.get("lattice"), report["n"]
    applies = expected is True or (expected == "rules" and (
        power_of_two(n) or (report["dim"] == 2 and fibonacci_index(n) is not None)))
    return measured, None if measured is None or not applies else measured == 1.0


def _lattice_rows(report):
    if report.get("lattice") is None:
        return []
    return [("lattice: triples x_i - x_j + x_k that land on a point (1 for a shifted lattice)",
             f"{report['lattice']:.3g}")]


# -- a declared grid ---------------------------------------------------------------

def _grid(points, report):
    declared = points.claims.get("grid")
    if declared is None:
        return {"grid": None}
    cards = [declared_grid(r, declared) for r in points.clipped]
    return {"grid": {"declared": declared, "cells": cards[0]["cells"],
                     "one_per_cell": all(c["one_per_cell"] for c in cards),
                     "max_count": max(c["max_count"] for c in cards)}}


def _grid_verdict(report, expected):
    measured = report.get("grid")
    return measured, None if measured is None else measured["one_per_cell"]


def _grid_rows(report):
    grid = report.get("grid")
    if not grid:
        return []
    return [(f"declared grid ({grid['declared']}, cells {grid['cells']}): one point per cell",
             f"{grid['one_per_cell']} (largest count {grid['max_count']})")]


# -- independent replicates --------------------------------------------------------

def _replicates(points, report):
    if points.count > 1:
        independent, details = replicate_independence(points.clipped)
    else:
        independent, details = None, {"identical": None, "same_sets": [], "shared_dimensions": [],
                                      "lag1": [], "lag1_p": None, "alpha": None}
    return {"replicates_independent": independent, "replicate_details": details}


def _replicates_verdict(report, expected):
    measured = report["replicates_independent"]
    return measured, None if measured is None else measured == expected


def _replicates_rows(report):
    if report["replicates"] == 1:
        return [("replicates independent", "n/a (one replicate)")]
    details = report["replicate_details"]
    lag = (f"lag-1 correlations {short(details['lag1'])}, permutation p = "
           f"{details['lag1_p']:.3g} (alarm below {details['alpha']:g})"
           if details["lag1_p"] is not None else
           "lag-1 test: not possible with fewer than 7 replicates")
    return [("replicates independent",
             f"{report['replicates_independent']} (the same point set twice: "
             f"{short(details['same_sets']) if details['same_sets'] else 'no'}; a dimension "
             f"shared: {short(details['shared_dimensions']) if details['shared_dimensions'] else 'no'}; "
             f"{lag})")]


# -- uniform marginals and the unit cube -------------------------------------------

def _uniform(points, report):
    return {"uniform_p": uniform_p(points.clipped)}


def _uniform_verdict(report, expected):
    p = report["uniform_p"]
    return p, (p > UNIFORM_ALPHA) if expected else None


def _uniform_rows(report):
    return [("uniform marginals, smallest KS p-value", f"{report['uniform_p']:.3g}")]


def _inside(points, report):
    return {"in_unit_cube": points.inside}


def _inside_verdict(report, expected):
    return report["in_unit_cube"], report["in_unit_cube"] == expected


def _inside_rows(report):
    return [("every point in [0, 1)", report["in_unit_cube"])]


# -- 2D projections and the best known discrepancy ---------------------------------

def _projections(points, report):
    return {"projections": projections(points.clipped) if points.dim >= 2 else {}}


def _projections_verdict(report, expected):
    flagged = sorted(pair for pair, p in report["projections"].items() if p["flagged"])
    return flagged, (not flagged) == expected if report["dim"] > 2 else None


def _projections_rows(report):
    found = report["projections"]
    if not found:
        return []
    flagged = [pair for pair, p in found.items() if p["flagged"]]
    worst = max(found.items(), key=lambda item: item[1]["star"])
    return [("2D projections: worst star discrepancy",
             f"{worst[0]}: {worst[1]['star']:.4f}"
             f"{'; flagged: ' + ', '.join(flagged) if flagged else ''}"),
            ("2D projections: low-frequency power (white noise 1), largest anisotropy",
             "; ".join(f"{pair}: {p['low_power']:.3g}, {p['anisotropy_db']:.1f} dB"
                       for pair, p in found.items()))]


def _best_known(points, report):
    """The replicates' mean star discrepancy against the lowest known for their n."""
    if points.dim != 2:
        return {"best_known_star": None}
    return {"best_known_star": compare_star(report["projections"]["0,1"]["star"], points.n)}


def _best_known_rows(report):
    best = report.get("best_known_star")
    if best is None:
        return []
    if best["best_known"] is None:
        result = (f"{best['star']:.4f}; none tabulated for n = {best['n']} (the table holds "
                  f"{TABULATED})")
    else:
        result = (f"{best['star']:.4f} = {best['ratio']:.2f} x {best['best_known']:.4f} "
                  f"({'optimal' if best['optimal'] else 'best known'}; {best['source']})")
    return [(f"star discrepancy against the best known for n = {best['n']}", result)]


# -- RMSE slopes -------------------------------------------------------------------

def _slopes(points, report):
    return {"slopes": points.slopes}


def _slopes_verdict(report, expected):
    measured = report.get("slopes")
    return (None if measured is None else {k: round(v["slope"], 2) for k, v in measured.items()},
            None if measured is None else class_holds(measured, expected))


def _slopes_rows(report):
    if not report.get("slopes"):
        return []
    return [("RMSE slopes, 16 .. 1024 points (95 % CI)", "; ".join(
        f"{k} {v['slope']:.2f} [{v['slope_ci'][0]:.2f}, {v['slope_ci'][1]:.2f}]"
        for k, v in report["slopes"].items()))]


#: every check, in the order of the report card (each may read the entries of those
#: before it: randomisation the t-values, the best known discrepancy the projections)
CHECKS = (
    Check("latin", _latin, _latin_verdict, _latin_rows),
    Check("t_value", _t_value, _t_value_verdict, _t_value_rows),
    Check("progressive", _progressive, _progressive_verdict, _progressive_rows),
    Check("randomization", _randomization, _randomization_verdict, _randomization_rows),
    Check("lattice", _lattice, _lattice_verdict, _lattice_rows),
    Check("grid", _grid, _grid_verdict, _grid_rows),
    Check("replicates_independent", _replicates, _replicates_verdict, _replicates_rows),
    Check("unbiased", _uniform, _uniform_verdict, _uniform_rows),
    Check("in_unit_cube", _inside, _inside_verdict, _inside_rows),
    Check("projections_even", _projections, _projections_verdict, _projections_rows),
    Check("best_known_star", _best_known, None, _best_known_rows),
    Check("rmse_class", _slopes, _slopes_verdict, _slopes_rows),
)
#: the claims a sampler may make: the checks that settle one
CLAIMS = {check.name: check for check in CHECKS if check.verdict is not None}


def measure(points):
    """The report entries of every check, in `CHECKS` order."""
    report = {}
    for check in CHECKS:
        report.update(check.measure(points, report))
    return report
