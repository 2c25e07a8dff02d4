"""Audit a sampler or a point set against what it claims: stratification, progressive
structure, randomisation, independent replicates, uniform marginals, even projections.

Every check reads the points alone (docs/audit.md says how each is computed and how
often it raises a false alarm); `audit_sampler` draws the replicates from the sampler
with spawned seeds, so a sampler that ignores its seed shows identical replicates.
"""

from __future__ import annotations

import numpy as np

from samplers import check_int

from .._progress import progress_bar
from . import _slopes
from ._checks import Points, measure
from ._claims import CLAIM_KEYS, evaluate_claims
from ._projections import projections
from ._randomization import randomization, xor_closed_fraction
from ._replicates import in_unit_cube, replicate_independence, uniform_p
from ._report import audit_report, to_json, to_markdown
from ._resolve import resolve_sampler
from ._structure import declared_grid, latin, lattice_closed_fraction, net_t, progressive, t_values

__all__ = ["CLAIM_KEYS", "audit_points", "audit_report", "declared_grid", "audit_sampler", "evaluate_claims", "in_unit_cube",
           "lattice_closed_fraction", "latin", "net_t", "progressive", "projections", "randomization",
           "replicate_independence", "resolve_sampler", "t_values", "to_json", "to_markdown", "uniform_p",
           "xor_closed_fraction"]


def _as_replicates(points):
    data = np.asarray(points, dtype=np.float64)
    if data.ndim == 2:
        data = data[None]
    if data.ndim != 3 or data.shape[1] < 1 or data.shape[2] < 1:
        raise ValueError(f"points must have shape (n, d) or (R, n, d), got {np.shape(points)}")
    if not np.all(np.isfinite(data)):
        raise ValueError("points must be finite")
    return data


def audit_points(points, *, name="points", claims=None, slopes=None):
    """The report card of replicates (R, n, d) (or one pattern (n, d)) as a dict:
    ``{"sampler", "n", "dim", "replicates"}``, then the entries of every check of
    `_checks.CHECKS` (``"latin", "t_value", "progressive", "randomization", "lattice",
    "grid", "replicates_independent", "replicate_details", "uniform_p", "in_unit_cube",
    "projections", "best_known_star", "slopes"``) and ``"claims"``. ``claims`` (a dict of
    `CLAIM_KEYS`) are checked against the measurements; None checks none. ``slopes`` are
    RMSE slopes measured by `audit_sampler` (a point file has none)."""
    data = _as_replicates(points)
    count, n, dim = data.shape
    measured = Points(data, np.clip(data, 0.0, np.nextafter(1.0, 0.0)), in_unit_cube(data),
                      claims or {}, slopes)
    report = {"sampler": name, "n": n, "dim": dim, "replicates": count, **measure(measured)}
    report["claims"] = evaluate_claims(report, claims or {})
    return report


def audit_sampler(sampler, n, dim=None, *, replicates=32, rng=0, slopes=True, return_points=False,
                  progress=None):
    """Audit a registered name, ``module:function``, ``path.py:function`` or a callable
    with the sampler signature: ``replicates`` patterns of ``n`` points in ``dim``
    dimensions, each from its own seed spawned from ``rng``; a registered sampler's
    claims are checked. ``slopes`` also measures RMSE slopes at 16 .. 1024 points on
    an edge and a smooth integrand (`_slopes`), which a serial sampler pays for;
    ``return_points`` returns (report, replicates); ``progress`` draws a bar of the three
    steps (replicates, slopes, checks) on stderr (None: only on a terminal)."""
    fn, name, info = resolve_sampler(sampler)
    n = check_int(n, "n")
    replicates = check_int(replicates, "replicates")
    dim = (info.default_dim if info is not None else 2) if dim is None else check_int(dim, "dim")
    if info is not None and not info.accepts(n):
        fn(n, dim, rng=0)                     # the sampler's own words for its sizes
    root = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    seeds = root.spawn(replicates)
    bar = progress_bar(3, progress, label="samplab audit: replicates")
    data = np.stack([np.asarray(fn(n, dim, rng=np.random.default_rng(s)), dtype=np.float64)
                     .reshape(n, dim) for s in seeds])
    claims = info.claims if info is not None else {}
    measured = None
    # slopes go through the checked sampler call, which refuses points outside [0, 1):
    # their RMSE would mean nothing, and the report says so (in_unit_cube False)
    if slopes and in_unit_cube(data) and (info is None or info.default_dim >= 2 or dim >= 2):
        bar.update()
        bar.set_description("samplab audit: RMSE slopes")
        measured = _slopes_of(fn, root.spawn(1)[0])
    bar.update(2 - bar.n)
    bar.set_description("samplab audit: checks")
    report = audit_points(data, name=name, claims=claims, slopes=measured)
    bar.update()
    bar.close()
    return (report, data) if return_points else report


def _slopes_of(fn, seed):
    """RMSE slopes of the sampler function ``fn`` in 2D (`_slopes.slopes`)."""
    def one_at_a_time(n, dim=2, *, rng=None, batch=None):
        # a pattern per call, each from its own generator: a function that ignores
        # ``batch`` (or its seed) is measured as it behaves
        gens = np.random.default_rng(rng).spawn(batch or 1)
        points = np.stack([np.asarray(fn(n, 2, rng=g), dtype=np.float64).reshape(n, 2)
                           for g in gens])
        return points if batch else points[0]
    return _slopes.slopes(one_at_a_time, rng=seed)
