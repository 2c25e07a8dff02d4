"""Render an error-table result as markdown, csv or json."""

from __future__ import annotations

import csv
import io
import math
from ._io import dumps

ROW_KEYS = ["sampler", "spp", "strategy", "rmse", "rmse_se", "mae", "max_abs", "bias", "bias_se",
            "variance", "error_autocorr", "pixel_lens_corr", "seconds", "rays_per_pixel", "rays_per_s",
            "efficiency", "t_coverage", "bootstrap_t_coverage", "constant_pixels",
            "constant_missed", "reference_exact", "reference_bound", "trials", "engine",
            "fixed_seconds", "timed_renders"]


def _clean(value):
    """NaN and infinity become null in json (they are not json numbers)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_json(result) -> str:
    rows = [{k: _clean(row[k]) for k in ROW_KEYS} for row in result["rows"]]
    return dumps({**result, "rows": rows}, indent=1) + "\n"


def to_csv(result) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=ROW_KEYS, lineterminator="\n")
    writer.writeheader()
    for row in result["rows"]:
        writer.writerow({k: ("" if _clean(row[k]) is None else row[k]) for k in ROW_KEYS})
    return out.getvalue()


def _g(value, digits=3):
    return "-" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}g}"


def _cover(value):
    return "-" if value is None else f"{value:.3f}"


def timing_sentence(result) -> str:
    """How the table's times were taken, its engine named (a result from before the
    timing record says only what it timed)."""
    timing = result.get("timing")
    if timing is None:
        return "times are per render, sample generation included."
    return (f"times are per render, sample generation included, on {timing['description']} "
            "(docs/metrics.md).")


def to_markdown(result) -> str:
    ref = result["reference"]
    args = result["arguments"]
    if ref["exact"]:
        exact = "exact"
    else:
        # the worst pixel alone read as the whole image's error (0.81 beside an RMSE of 0.015)
        where = (f"{ref['bounded_pixels']} of {ref['pixels']} pixels bounded, the rest exact; "
                 if "bounded_pixels" in ref else "")
        level = ("" if ref.get("confidence") is None
                 else f" at {ref['confidence']:.1%} confidence per pixel, statistical")
        mean = f"mean bound {ref['bound_mean']:.2g}, " if "bound_mean" in ref else ""
        exact = (f"bounded ({where}{mean}worst pixel {ref['bound']:.2g}{level}; "
                 f"{ref['method']})")
    lines = [f"Scene {result['scene']}: reference {exact}; {args['trials']} trials, seed "
             f"{args['seed']}; {timing_sentence(result)}", "",
             "| sampler | spp | strategy | RMSE | ± SE | x uniform | MAE | max err | bias | ± SE "
             "| variance | err autocorr | pixel-lens r | rays/pixel | ms/render | Mrays/s | efficiency "
             "| t cover | boot-t cover | 0-width miss |",
             "|" + "---|" * 20]
    uniform = {(r["spp"], r["strategy"]): r["rmse"] for r in result["rows"] if r["sampler"] == "uniform"}
    for r in result["rows"]:
        # adaptive rows compare with uniform at the same budget
        base = uniform.get((r["spp"], r["strategy"])) or uniform.get((r["spp"], "shuffled"))
        ratio = f"{r['rmse'] / base:.2f}" if base else "-"
        lines.append(
            f"| {r['sampler']} | {r['spp']} | {r['strategy']} | {r['rmse']:.5f} | {r['rmse_se']:.5f} "
            f"| {ratio} | {r['mae']:.5f} | {r['max_abs']:.4f} | {r['bias']:+.5f} | {r['bias_se']:.5f} "
            f"| {r['variance']:.3g} | {_g(r['error_autocorr'], 2)} | {_g(r['pixel_lens_corr'], 2)} "
            f"| {r['rays_per_pixel']:.2f} | {r['seconds'] * 1e3:.2f} | {r['rays_per_s'] / 1e6:.1f} | {r['efficiency']:.3g} "
            f"| {_cover(r.get('t_coverage'))} | {_cover(r.get('bootstrap_t_coverage'))} "
            f"| {_cover(r.get('constant_missed'))} |")
    lines += ["", "RMSE: mean over trials of each render's pixel RMSE; bias: mean signed "
              "error (within 3 SE of 0 for an unbiased sampler); efficiency: 1 / (MSE x "
              "seconds); t cover, boot-t cover: the fraction of pixels whose 95 % Student-t or "
              "bootstrap-t interval from the trials holds the reference, 0-width miss: pixels "
              "whose trials all agree and miss it (docs/coverage.md). "
              "Metrics are explained in docs/metrics.md."]
    if result.get("left_out"):
        lines += ["", "Left out (no sampler named): " + "; ".join(
            f"{o['sampler']}: {o['reason']}" for o in result["left_out"]) + "."]
    return "\n".join(lines) + "\n"


FORMATS = {"markdown": to_markdown, "csv": to_csv, "json": to_json}
