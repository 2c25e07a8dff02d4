"""The stability report: every known failure mode, tried and measured.

Each check returns ``{"mode", "tried", "predicted", "measured", "held"}``; ``held`` is
"yes", "partly" or "no", decided from the measurement, never asserted from memory.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np

import samplers
from raytrace import ThinLensCamera, reference, render
from raytrace.scene import SCENE_DIR, scene_from_dict
from raytrace.worlds import shade

from .._progress import progress_bar
from ..results import Column, Report, table
from ..results import render as render_report
from ..table import error_table

CHECKS = {}


def check(name):
    def register(fn):
        CHECKS[name] = fn
        return fn
    return register


def _ratio_rows(scene, names, spp, trials, **kw):
    result = error_table(scene, names, [spp], trials, seed=0, workers=1, **kw)
    rows = {(r["sampler"], r["strategy"]): r for r in result["rows"]}
    return rows


def _scene(name, **camera):
    data = tomllib.loads((SCENE_DIR / f"{name}.toml").read_text())
    data["camera"].update(camera)
    return data, scene_from_dict(data)


@check("nrooks-diagonal")
def nrooks_diagonal(quick):
    trials = 8 if quick else 32
    ratios = {}
    for scene in ("checker-front", "checker-tilted"):
        rows = _ratio_rows(scene, ["uniform", "jittered", "nrooks"], 16, trials)
        u = rows[("uniform", "shuffled")]["rmse"]
        ratios[scene] = (rows[("nrooks", "shuffled")]["rmse"] / u,
                         rows[("jittered", "shuffled")]["rmse"] / u)
    front, tilted = ratios["checker-front"], ratios["checker-tilted"]
    held = "yes" if tilted[0] > 0.9 else ("partly" if tilted[0] > 1.5 * front[0] else "no")
    return {"tried": "N-rooks and jittered, 16 spp, on a board with axis-aligned edges and on "
                     "the same board at 45 degrees (RMSE / uniform)",
            "predicted": "N-rooks anti-aliases diagonal edges like uniform (ratio near 1)",
            "measured": f"N-rooks {front[0]:.2f} axis-aligned, {tilted[0]:.2f} diagonal; "
                        f"jittered {front[1]:.2f} and {tilted[1]:.2f}",
            "held": held}


@check("jittered-prime")
def jittered_prime(quick):
    trials = 8 if quick else 32
    out = {}
    for spp in (16, 17):
        result = error_table("checker-tilted", ["uniform", "jittered"], [spp], trials, seed=0, workers=1)
        rows = {r["sampler"]: r for r in result["rows"]}
        out[spp] = rows["jittered"]["rmse"] / rows["uniform"]["rmse"]
    strata = samplers.balanced_factors(17, 2)
    return {"tried": "jittered at 16 and at the prime 17 samples per pixel, checker-tilted",
            "predicted": "a prime count has only the grid 17 x 1: strata in x alone",
            "measured": f"grid {strata[0]} x {strata[1]}; RMSE / uniform {out[16]:.2f} at 16, "
                        f"{out[17]:.2f} at 17",
            "held": "yes" if strata == (17, 1) and out[17] > out[16] * 1.1 else "no"}


@check("grid4d-not-fourth-power")
def grid4d_not_fourth_power(quick):
    trials = 8 if quick else 32
    out, se = {}, {}
    for spp in (16, 17):
        rows = _ratio_rows("rect-defocus", ["uniform", "grid4d"], spp, trials, strategies=("joint",))
        u, g = rows[("uniform", "joint")], rows[("grid4d", "joint")]
        out[spp] = g["rmse"] / u["rmse"]
        se[spp] = out[spp] * math.hypot(g["rmse_se"] / g["rmse"], u["rmse_se"] / u["rmse"])
    degenerate = samplers.balanced_factors(17, 4) == (17, 1, 1, 1)
    costly = out[17] - out[16] > 3 * math.hypot(se[16], se[17])
    return {"tried": "grid4d (joint pixel + lens) at 16 = 2x2x2x2 and 17 spp, rect-defocus",
            "predicted": "17 is no fourth power: the grid degenerates to 17x1x1x1 and loses "
                         "its stratification",
            "measured": f"grid {samplers.balanced_factors(17, 4)}; RMSE / uniform "
                        f"{out[16]:.2f} ± {se[16]:.2f} at 16, {out[17]:.2f} ± {se[17]:.2f} at 17",
            "held": "yes" if degenerate and costly else ("partly" if degenerate else "no")}


@check("identity-pairing")
def identity_pairing(quick):
    trials = 6 if quick else 16
    rows = {}
    for spp in (16, 256):
        rows[spp] = _ratio_rows("rect-defocus", ["jittered"], spp, trials,
                                strategies=("shuffled", "identity"))
    ident = rows[256][("jittered", "identity")]
    shuf = rows[256][("jittered", "shuffled")]
    biased = abs(ident["bias"]) > 3 * ident["bias_se"]
    stalls = ident["rmse"] > 0.6 * rows[16][("jittered", "identity")]["rmse"]
    return {"tried": "jittered pixel and lens patterns paired in index order, rect-defocus",
            "predicted": "correlated, biased, and not converging (worse than shuffled)",
            "measured": f"RMSE identity {rows[16][('jittered', 'identity')]['rmse']:.4f} -> "
                        f"{ident['rmse']:.4f} (16 -> 256 spp), shuffled "
                        f"{rows[16][('jittered', 'shuffled')]['rmse']:.4f} -> {shuf['rmse']:.4f}; "
                        f"pixel-lens r {ident['pixel_lens_corr']:.2f} vs {shuf['pixel_lens_corr']:.2f}; "
                        f"bias {ident['bias']:+.5f} ± {ident['bias_se']:.5f}",
            "held": "yes" if biased and stalls and ident["pixel_lens_corr"] > 0.5 else "no"}


def _raises(fn, text):
    try:
        fn()
    except ValueError as exc:
        return text in str(exc), str(exc)
    return False, "no error"


def _clear_errors(tried, predicted, calls, text):
    """A row for inputs that must be refused: every call raises ValueError with ``text``."""
    outcomes = [_raises(call, text) for call in calls]
    return {"tried": tried, "predicted": predicted, "measured": outcomes[0][1],
            "held": "yes" if all(ok for ok, _ in outcomes) else "no"}


@check("nqueens-no-solution")
def nqueens_no_solution(quick):
    return _clear_errors("nqueens with n = 2 and n = 3", "no arrangement exists: a clear error",
                         [lambda n=n: samplers.nqueens(n) for n in (2, 3)], "n must be 1 or >= 4")


@check("focus-at-or-inside-f")
def focus_inside_f(quick):
    data, _ = _scene("rect-focus")

    def at(d0):
        data["camera"]["focus_distance_m"] = d0
        return scene_from_dict(data)

    return _clear_errors("focus_distance_m = F (0.05 m) and < F (0.03 m) with F = 50 mm",
                         "d1 = F d0 / (d0 - F) is infinite or negative: a clear error",
                         [lambda: at(0.05), lambda: at(0.03)], "must exceed the focal length")


@check("focus-at-infinity")
def focus_at_infinity(quick):
    _, scene = _scene("rect-defocus", focus_distance_m="inf")
    cam = ThinLensCamera(scene.camera)
    o, d = cam.generate_rays(np.tile([[10.5, 7.5]], (32, 1)), np.random.default_rng(0).random((32, 2)))
    unit = d / np.linalg.norm(d, axis=1, keepdims=True)
    spread = float(np.abs(unit - unit[0]).max())
    return {"tried": "focus_distance_m = \"inf\" with a lens",
            "predicted": "d1 = F and all rays from one film point are parallel",
            "measured": f"d1 = {cam.film_distance_m * 1000:.3f} mm, largest direction spread {spread:.1e}",
            "held": "yes" if math.isclose(cam.film_distance_m, 0.05) and spread < 1e-12 else "no"}


@check("radius-zero-vs-pinhole")
def radius_zero(quick):
    _, lens = _scene("rect-focus", f_number=0.0)
    data, _ = _scene("rect-focus")
    data["camera"].pop("f_number")
    data["camera"]["aperture_radius_mm"] = 1e-12
    tiny = scene_from_dict(data)
    diff = float(np.abs(reference(lens).image - reference(tiny).image).max())
    return {"tried": "exact reference with R = 0 against a square lens of R = 1e-12 mm",
            "predicted": "identical to rounding",
            "measured": f"max difference {diff:.1e}",
            "held": "yes" if diff < 1e-12 else "no"}


@check("horizon")
def horizon(quick):
    _, scene = _scene("checker-pinhole")
    ref = reference(scene)
    trials = 3 if quick else 8
    counts = (4, 16, 64)
    top, bottom = [], []
    for spp in counts:
        err = np.stack([render(scene, "jittered", spp, rng=s) - ref.image for s in range(trials)])
        top.append(np.sqrt(np.mean(err[:, 8:12] ** 2)))       # just below the horizon
        bottom.append(np.sqrt(np.mean(err[:, -8:] ** 2)))     # near checks, resolved
    slope = lambda r: float(np.polyfit(np.log(counts), np.log(r), 1)[0])
    s_top, s_bottom = slope(top), slope(bottom)
    return {"tried": "checker-pinhole, jittered, RMSE of the rows just below the horizon "
                     "and of the bottom rows at 4, 16, 64 spp",
            "predicted": "near the horizon the checks are far below a pixel: the error falls "
                         "like unstratified noise until they are resolved",
            "measured": f"slope {s_top:.2f} near the horizon, {s_bottom:.2f} in the near rows; "
                        f"reference bound there {ref.max_bound:.2g}",
            "held": "yes" if s_top > s_bottom + 0.1 else "no"}


@check("grazing-rays")
def grazing(quick):
    _, scene = _scene("checker-pinhole")
    world = scene.world
    origins = np.array([[0.0], [0.0], [0.0]])                       # on the plane y = 0
    directions = np.array([[1.0, 0.0, 1.0], [0.0, 0.0, 0.0], [0.0, 1.0, -1.0]])
    values = shade(world, origins, directions)
    ok = np.all(np.isfinite(values)) and np.all(values == world.background)
    return {"tried": "rays in the checkerboard's plane (parallel to it, from a point on it)",
            "predicted": "no hit (t is undefined): background, no NaN, no warning",
            "measured": f"values {values.tolist()}",
            "held": "yes" if ok else "no"}


@check("float32-samples")
def float32_samples(quick):
    def jittered32(n, dim=2, *, rng=None, batch=None):
        return samplers.jittered(n, dim, rng=rng, batch=batch).astype(np.float32)

    def jittered64(n, dim=2, *, rng=None, batch=None):
        return samplers.jittered(n, dim, rng=rng, batch=batch)

    # both user samplers, so both draw the same numbers from the same tile generators
    # (the built-in jittered draws from the render's Philox streams instead)
    samplers.register("test-jittered32", jittered32, replace=True)
    samplers.register("test-jittered64", jittered64, replace=True)
    try:
        _, scene = _scene("checker-front")
        ref = reference(scene).image
        e64 = np.sqrt(np.mean([(render(scene, "test-jittered64", 16, rng=s) - ref) ** 2 for s in range(6)]))
        e32 = np.sqrt(np.mean([(render(scene, "test-jittered32", 16, rng=s) - ref) ** 2 for s in range(6)]))
    finally:
        samplers.unregister("test-jittered32")
        samplers.unregister("test-jittered64")
    return {"tried": "a user sampler returning float32 (24-bit) samples, checker-front, 16 spp",
            "predicted": "samples widen to float64 in the camera; only 2^-24 quantisation, no "
                         "visible change",
            "measured": f"RMSE {e32:.5f} with float32 against {e64:.5f} with float64 (same seeds)",
            "held": "yes" if abs(e32 - e64) < 0.02 * e64 else "no"}


@check("extreme-sizes")
def extreme_sizes(quick):
    ok = all(samplers.get(n)(1, samplers.info(n).default_dim, rng=0).shape[0] == 1
             for n in samplers.names())
    big = 2**16 if quick else 2**20
    p = samplers.nrooks(big, rng=0)
    rooks = np.array_equal(np.sort(np.floor(p[:, 1] * big)), np.arange(big))
    s = samplers.sobol(big, rng=0)
    return {"tried": f"n = 1 for every sampler; n = {big} for nrooks and sobol",
            "predicted": "valid points; strata intact at large n",
            "measured": f"n = 1 ok: {ok}; nrooks strata intact: {rooks}; sobol in [0, 1): "
                        f"{bool(s.min() >= 0 and s.max() < 1)}",
            "held": "yes" if ok and rooks and s.max() < 1 else "no"}


@check("four-corners-slivers")
def four_corners_slivers(quick):
    trials = 4 if quick else 16
    result = error_table("slivers", ["jittered"], [8], trials, seed=0, workers=1,
                         adaptive=("four-corners",), budget=8)
    rows = {r["sampler"]: r for r in result["rows"]}
    fc, jit = rows["four-corners"], rows["jittered"]
    missed = abs(fc["bias"]) > 3 * max(fc["bias_se"], jit["bias_se"]) and fc["rmse"] > jit["rmse"]
    return {"tried": "four-corner adaptive supersampling, budget 8 rays per pixel, on "
                     "rectangles thinner than a pixel (slivers)",
            "predicted": "features between the corners are never seen: biased, worse than "
                         "jittered at the same budget",
            "measured": f"four-corners bias {fc['bias']:+.5f} (deterministic), RMSE {fc['rmse']:.4f} "
                        f"with {fc['rays_per_pixel']:.2f} rays per pixel; jittered bias "
                        f"{jit['bias']:+.5f} ± {jit['bias_se']:.5f}, RMSE {jit['rmse']:.4f}",
            "held": "yes" if missed else "no"}


def stability_report(*, quick=False, only=None, progress=None):
    """Run the checks (all, or ``only``) and return their rows; ``progress`` draws a bar
    on stderr, a step per check (None: only on a terminal)."""
    names = list(CHECKS) if only is None else list(only)
    for name in names:                         # every name checked before any work
        if name not in CHECKS:
            raise ValueError(f"unknown check {name!r}; valid names: {', '.join(CHECKS)}")
    rows = []
    with progress_bar(len(names), progress, label="samplab stability") as bar:
        for name in names:
            rows.append({"mode": name, **CHECKS[name](quick)})
            bar.update()
    return rows


def stability_table(rows):
    """`stability_report`'s rows as a `Report` (`analysis.results.render`)."""
    columns = [Column("mode", "failure mode"), Column("tried"), Column("predicted"),
               Column("measured"), Column("held")]
    return Report((table(columns, rows),), data=rows)


def to_markdown(rows):
    return render_report(stability_table(rows), "markdown")
