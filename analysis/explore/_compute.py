"""What the explorer shows for one sampler, computed by the library (no page code here).

Every number is the library's own: the error-table row is `analysis.table.case_row`,
the row `samplab table` prints for the same scene, sampler, spp, strategy, trials and
seed; the render is that row's first trial, the error image its difference from the
exact reference, the pattern the samples the render traces in its centre pixel
(`raytrace.render_samples`), the periodogram
`analysis.spectrum.mean_periodogram` of the sampler's patterns.
"""

from __future__ import annotations

import dataclasses
import math
import threading
from dataclasses import dataclass

import numpy as np

RESOLUTIONS = (32, 64, 128, 256)
DEFAULTS = {"scene": "checker-tilted", "samplers": ("uniform", "jittered"), "spp": 16,
            "strategy": "shuffled", "seed": 0, "resolution": 64, "trials": 8}
PERIODOGRAM_PATTERNS, PERIODOGRAM_K = 64, 16

_references: dict = {}
_lock = threading.Lock()


def scene_at(scene, width):
    """The scene (a built-in name or a scene file) rendered ``width`` pixels wide, its
    aspect ratio kept; ValueError naming a width not in RESOLUTIONS."""
    import raytrace

    if width not in RESOLUTIONS:
        raise ValueError(f"resolution must be one of {RESOLUTIONS} pixels wide, got {width!r}")
    loaded = raytrace.load_scene(scene)
    columns, rows = loaded.camera.resolution
    shape = (width, max(1, round(width * rows / columns)))
    return dataclasses.replace(loaded, camera=dataclasses.replace(loaded.camera, resolution=shape))


def reference_of(scene):
    """The scene's reference (`raytrace.reference`), computed once a process per scene
    and resolution."""
    import raytrace

    key = (scene.name, scene.source, scene.camera.resolution)
    with _lock:
        if key not in _references:
            _references[key] = raytrace.reference(scene)
        return _references[key]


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
    ValueError (one line) for a sampler, spp or strategy the case cannot take."""
    import samplers

    from ..figures.strata import guaranteed_strata
    from ..spectrum import mean_periodogram
    from ..table import case_row, case_seed
    from raytrace import render_samples

    entry = samplers.resolve(sampler.strip() if isinstance(sampler, str) else sampler)
    strategy = "joint" if entry.screen else strategy
    reference = reference_of(scene)
    row, images = case_row(scene, entry.name, spp, strategy, trials, seed=seed,
                           reference=reference, cancelled=cancelled)
    # the samples the render shown (the row's first trial, seeded as case_row seeds it)
    # traces in its centre pixel
    columns, rows = scene.camera.resolution
    pattern = render_samples(scene, entry.name, spp, strategy=strategy,
                             rng=case_seed(seed, entry.name, spp, strategy, 0),
                             pixels=[(columns // 2, rows // 2)])[0, :, :2]
    periodogram = mean_periodogram(entry, spp, PERIODOGRAM_PATTERNS, PERIODOGRAM_K, rng=seed,
                                   dim=max(2, entry.default_dim) if entry.dims is None
                                   else entry.dims[0])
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
