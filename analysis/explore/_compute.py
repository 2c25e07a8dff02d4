"""What the explorer shows for one sampler, computed by the library (no page code here).

Every number is the library's own: the error-table row is `analysis.table.case_row`,
the row `samplab table` prints for the same scene, sampler, spp, strategy, trials and
seed; the render is that row's first trial, the error image its difference from the
exact reference, the pattern the samples the render traces in its centre pixel
(`raytrace.render_samples`), the periodogram
`analysis.spectrum.mean_periodogram` of the sampler's patterns.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import threading
from dataclasses import dataclass

import numpy as np

import raytrace
import samplers
from raytrace import Cancelled as RenderCancelled, cancellable, render_samples
from samplers import check_int

from ..figures.strata import guaranteed_strata
from ..spectrum import mean_periodogram
from ..table import Cancelled, case_row, case_seed, plan_table

RESOLUTIONS = (32, 64, 128, 256)
DEFAULTS = {"scene": "checker-tilted", "samplers": ("uniform", "jittered"), "spp": 16,
            "strategy": "shuffled", "seed": 0, "resolution": 64, "trials": 8}
PERIODOGRAM_PATTERNS, PERIODOGRAM_K = 64, 16
# the periodogram's points at most (64 patterns up to 1024 spp, fewer above): its cost is
# points x (2K + 1)**2, 0.3 s at this count; 64 patterns of 100000 points took 21 s
PERIODOGRAM_POINTS = 1 << 16
TRIALS_MAX = 64          # a change stays seconds long; larger tables are `samplab table`'s
LONG_RAYS = 10**8        # the rays of a request past which the page says it takes a while

_references: dict = {}
_lock = threading.Lock()


def scene_at(scene, width):
    """The scene (a built-in name or a scene file) rendered ``width`` pixels wide, its
    aspect ratio kept; ValueError naming a width not in RESOLUTIONS."""
    if width not in RESOLUTIONS:
        raise ValueError(f"resolution must be one of {RESOLUTIONS} pixels wide, got {width!r}")
    loaded = raytrace.load_scene(scene)
    columns, rows = loaded.camera.resolution
    shape = (width, max(1, round(width * rows / columns)))
    return dataclasses.replace(loaded, camera=dataclasses.replace(loaded.camera, resolution=shape))


def reference_of(scene):
    """The scene's reference (`raytrace.reference`), computed once a process per scene
    and resolution."""
    key = (scene.name, scene.source, scene.camera.resolution)
    with _lock:
        if key not in _references:
            _references[key] = raytrace.reference(scene)
        return _references[key]


def _integer(value, name, minimum, maximum=None):
    """``value`` (typed text or an int) as an int in [minimum, maximum], checked as the
    library checks it (`samplers.check_int`); ValueError naming the box and the value."""
    if isinstance(value, str):
        try:
            value = int(value.strip())
        except ValueError:
            raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}") from None
    if value is None:
        raise ValueError(f"{name} must be an integer >= {minimum}, got nothing")
    value = check_int(value, name, minimum=minimum)
    if maximum is not None and value > maximum:
        raise ValueError(f"{name} must be at most {maximum} on the page, got {value} "
                         "(samplab table takes more)")
    return value


def check_request(request):
    """The page's ``request`` (a dict: scene, left, right, spp, strategy, seed,
    resolution, trials) with spp, seed and trials, typed text or ints, made ints:
    spp >= 1, seed >= 0, trials 2 .. `TRIALS_MAX`. ValueError (one line) otherwise."""
    return {**request, "spp": _integer(request["spp"], "spp", 1),
            "seed": _integer(request["seed"], "seed", 0),
            "trials": _integer(request["trials"], "trials", 2, TRIALS_MAX)}


def check_sides(scene, names, spp, strategy, trials, seed):
    """Every ValueError of the page's cases before any of their work, as `samplab table`
    raises them (`analysis.table.plan_table`: the sampler, the spp it takes, the memory
    of the renders and kept trials); returns the names resolved."""
    entries = [samplers.resolve(n.strip() if isinstance(n, str) else n) for n in names]
    for entry in entries:
        plan_table(scene, [entry.name], [spp], trials, seed=seed, workers=1,
                   strategies=("joint" if entry.screen else strategy,))
    return [entry.name for entry in entries]


def request_notes(scene, names, spp, trials):
    """What the page says beside 'computing...': a serial sampler is slow (poisson took
    15-28 s a change), and a request of more than `LONG_RAYS` rays takes a while."""
    notes = [f"{name} draws its points one at a time (serial): expect tens of seconds"
             for name in dict.fromkeys(names) if samplers.info(name).serial]
    columns, rows = scene.camera.resolution
    rays = columns * rows * spp * trials * (len(set(names)) + ("uniform" not in names))
    if rays > LONG_RAYS:
        notes.append(f"{rays:.1e} rays: this takes a while; any change stops it")
    return notes


def periodogram_patterns(spp):
    """The periodogram's patterns at ``spp``: 64, fewer past `PERIODOGRAM_POINTS` points."""
    return max(1, min(PERIODOGRAM_PATTERNS, PERIODOGRAM_POINTS // spp))


@dataclass(frozen=True)
class Side:
    """One sampler's column of the page."""
    sampler: str
    strategy: str
    row: dict                 # the error-table row (analysis.table.case_row)
    render: np.ndarray        # (rows, columns): the row's first trial
    error: np.ndarray         # render minus the exact reference
    pattern: np.ndarray       # (spp, 2): the render's pixel samples in its centre pixel
    strata: object            # analysis.figures.strata.Strata the claims guarantee
    periodogram: np.ndarray   # (2K + 1, 2K + 1) mean periodogram of the sampler's patterns


def compute_side(scene, sampler, spp, strategy, seed, trials, *, cancelled=None):
    """The `Side` of ``sampler``: its error-table row and pictures. A screen sampler
    (zsobol, dithered) is rendered with strategy 'joint', the only one it takes.
    ValueError (one line) for a sampler, spp or strategy the case cannot take.
    ``cancelled``, a callable, is asked before each render chunk (milliseconds apart,
    `raytrace.cancellable`) and between the steps; `analysis.table.Cancelled` once it
    says True."""
    def check():
        if cancelled is not None and cancelled():
            raise Cancelled("a newer request replaced this one")

    entry = samplers.resolve(sampler.strip() if isinstance(sampler, str) else sampler)
    strategy = "joint" if entry.screen else strategy
    reference = reference_of(scene)
    check()
    try:
        # between trials is not enough: one trial at 100000 spp renders for seconds
        with cancellable(cancelled) if cancelled is not None else contextlib.nullcontext():
            row, images = case_row(scene, entry.name, spp, strategy, trials, seed=seed,
                                   reference=reference, cancelled=cancelled)
    except RenderCancelled:
        raise Cancelled("a newer request replaced this one") from None
    check()
    # the samples the render shown (the row's first trial, seeded as case_row seeds it)
    # traces in its centre pixel
    columns, rows = scene.camera.resolution
    pattern = render_samples(scene, entry.name, spp, strategy=strategy,
                             rng=case_seed(seed, entry.name, spp, strategy, 0),
                             pixels=[(columns // 2, rows // 2)])[0, :, :2]
    check()
    periodogram = mean_periodogram(entry, spp, periodogram_patterns(spp), PERIODOGRAM_K,
                                   rng=seed, dim=max(2, entry.default_dim) if entry.dims is None
                                   else entry.dims[0], checkpoint=check)
    return Side(entry.name, strategy, row, images[0], images[0] - reference.image, pattern,
                guaranteed_strata(entry.name, spp, dim=2 if entry.dims is None else entry.dims[0]),
                periodogram)


def ratio_to_uniform(row, uniform_row):
    """RMSE over uniform's at the same spp and strategy, as `samplab table` prints it."""
    return row["rmse"] / uniform_row["rmse"] if uniform_row and uniform_row["rmse"] > 0 else math.nan


def what_changed(left, right):
    """One sentence: which sampler's RMSE is lower, by what factor and by how many
    standard errors of the difference (computed from the two rows)."""
    a, b = left.row, right.row
    if a["rmse"] == b["rmse"]:
        return f"{left.sampler} and {right.sampler} have the same RMSE ({a['rmse']:.5f})."
    win, lose = (left, right) if a["rmse"] < b["rmse"] else (right, left)
    w, l_ = win.row, lose.row
    se = math.hypot(w["rmse_se"], l_["rmse_se"])
    sigmas = (l_["rmse"] - w["rmse"]) / se if se > 0 else math.inf
    verdict = "a clear difference" if sigmas >= 3 else "within noise" if sigmas < 2 else "likely"
    return (f"{win.sampler} wins: RMSE {w['rmse']:.5f} ± {w['rmse_se']:.5f} against "
            f"{lose.sampler}'s {l_['rmse']:.5f} ± {l_['rmse_se']:.5f}, "
            f"{l_['rmse'] / w['rmse']:.2f}x lower, {sigmas:.1f} SE apart ({verdict}); "
            f"at {w['spp']} spp, {w['trials']} trials each.")


TABLE_COLUMNS = ("sampler", "spp", "strategy", "RMSE", "± SE", "x uniform", "bias",
                 "ms/render", "efficiency", "engine")


def row_cells(row, uniform_row):
    """The page's table cells of a row, formatted as `samplab table` formats them; the
    time is the table's (`analysis.timing`), on the engine the last cell names."""
    ratio = ratio_to_uniform(row, uniform_row)
    return (row["sampler"], str(row["spp"]), row["strategy"], f"{row['rmse']:.5f}",
            f"{row['rmse_se']:.5f}", "-" if math.isnan(ratio) else f"{ratio:.2f}",
            f"{row['bias']:+.5f}", f"{row['seconds'] * 1e3:.2f}", f"{row['efficiency']:.3g}",
            row["engine"])
