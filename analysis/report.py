"""An error-table result as a `Report` (`table_report`), and in each format."""

from __future__ import annotations

from .results import Column, Report, render, table

ROW_KEYS = ["sampler", "spp", "strategy", "rmse", "rmse_se", "mae", "max_abs", "bias", "bias_se",
            "variance", "error_autocorr", "pixel_lens_corr", "seconds", "rays_per_pixel", "rays_per_s",
            "efficiency", "t_coverage", "bootstrap_t_coverage", "constant_pixels",
            "constant_missed", "reference_exact", "reference_bound", "trials", "engine",
            "fixed_seconds", "timed_renders"]


def to_json(result) -> str:
    return render(table_report(result), "json")


def to_csv(result) -> str:
    return render(table_report(result), "csv")


def timing_sentence(result) -> str:
    """How the table's times were taken, its engine named (a result from before the
    timing record says only what it timed)."""
    timing = result.get("timing")
    if timing is None:
        return "times are per render, sample generation included."
    return (f"times are per render, sample generation included, on {timing['description']} "
            "(docs/metrics.md).")


def _reference_sentence(ref):
    if ref["exact"]:
        return "exact"
    # the worst pixel alone read as the whole image's error (0.81 beside an RMSE of 0.015)
    where = (f"{ref['bounded_pixels']} of {ref['pixels']} pixels bounded, the rest exact; "
             if "bounded_pixels" in ref else "")
    level = ("" if ref.get("confidence") is None
             else f" at {ref['confidence']:.1%} confidence per pixel, statistical")
    mean = f"mean bound {ref['bound_mean']:.2g}, " if "bound_mean" in ref else ""
    return f"bounded ({where}{mean}worst pixel {ref['bound']:.2g}{level}; {ref['method']})"


def _with_ratio(rows):
    """Each row with its RMSE over uniform's at the same spp and strategy (adaptive rows:
    uniform's at the same budget)."""
    uniform = {(r["spp"], r["strategy"]): r["rmse"] for r in rows if r["sampler"] == "uniform"}
    out = []
    for r in rows:
        base = uniform.get((r["spp"], r["strategy"])) or uniform.get((r["spp"], "shuffled"))
        out.append({**r, "x_uniform": r["rmse"] / base if base else None,
                    "ms_per_render": r["seconds"] * 1e3, "mrays_per_s": r["rays_per_s"] / 1e6})
    return out


COLUMNS = (
    Column("sampler"), Column("spp"), Column("strategy"),
    Column("rmse", "RMSE", ".5f"), Column("rmse_se", "± SE", ".5f"),
    Column("x_uniform", "x uniform", ".2f", csv=False),
    Column("mae", "MAE", ".5f"), Column("max_abs", "max err", ".4f"),
    Column("bias", "bias", "+.5f"), Column("bias_se", "± SE", ".5f"),
    Column("variance", "variance", ".3g"), Column("error_autocorr", "err autocorr", ".2g"),
    Column("pixel_lens_corr", "pixel-lens r", ".2g"),
    Column("rays_per_pixel", "rays/pixel", ".2f"),
    Column("ms_per_render", "ms/render", ".2f", csv=False),
    Column("mrays_per_s", "Mrays/s", ".1f", csv=False), Column("efficiency", "efficiency", ".3g"),
    Column("t_coverage", "t cover", ".3f"), Column("bootstrap_t_coverage", "boot-t cover", ".3f"),
    Column("constant_missed", "0-width miss", ".3f"),
    *(Column(key, shown=False) for key in ("seconds", "rays_per_s", "constant_pixels",
                                           "reference_exact", "reference_bound", "trials",
                                           "engine", "fixed_seconds", "timed_renders")),
)


def table_report(result):
    """The error table `error_table` returns as a `Report` (`analysis.results.render`)."""
    args = result["arguments"]
    title = (f"Scene {result['scene']}: reference {_reference_sentence(result['reference'])}; "
             f"{args['trials']} trials, seed {args['seed']}; {timing_sentence(result)}")
    notes = ["RMSE: mean over trials of each render's pixel RMSE; bias: mean signed "
             "error (within 3 SE of 0 for an unbiased sampler); efficiency: 1 / (MSE x "
             "seconds); t cover, boot-t cover: the fraction of pixels whose 95 % Student-t or "
             "bootstrap-t interval from the trials holds the reference, 0-width miss: pixels "
             "whose trials all agree and miss it (docs/coverage.md). "
             "Metrics are explained in docs/metrics.md."]
    if result.get("left_out"):
        notes.append("Left out (no sampler named): " + "; ".join(
            f"{o['sampler']}: {o['reason']}" for o in result["left_out"]) + ".")
    # the json rows: the csv's keys (strict JSON: dumps writes NaN as null)
    rows = [{k: row[k] for k in ROW_KEYS} for row in result["rows"]]
    return Report((table(COLUMNS, _with_ratio(result["rows"]), title, notes, csv_keys=ROW_KEYS),),
                  data={**result, "rows": rows})


def to_markdown(result) -> str:
    return render(table_report(result), "markdown")
