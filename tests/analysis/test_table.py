"""The error table: metrics by hand, determinism, and what it must show on built-in scenes."""

import importlib
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import samplers
from analysis.metrics import error_metrics, lag1_autocorrelation, pixel_lens_correlation
from analysis.report import to_csv, to_json, to_markdown
from analysis.table import error_table
from samplab_runner import samplab as run


def test_metrics_by_hand():
    ref = np.zeros((1, 2))
    images = np.array([[[0.3, -0.1]], [[0.1, 0.1]]])
    m = error_metrics(images, ref)
    assert m["rmse"] == pytest.approx((math.sqrt(0.05) + math.sqrt(0.01)) / 2)
    assert m["mse"] == pytest.approx(0.03)
    assert m["mae"] == pytest.approx(0.15)
    assert m["max_abs"] == pytest.approx(0.2)
    assert m["bias"] == pytest.approx(0.1)
    assert m["bias_se"] == pytest.approx(0.0)
    # pixel 0: errors 0.3, 0.1 (sample variance 0.02); pixel 1: -0.1, 0.1 (0.02)
    assert m["variance"] == pytest.approx(0.02)
    with pytest.raises(ValueError, match="trials >= 2"):
        error_metrics(images[:1], ref)


def test_autocorrelation_of_white_and_blotchy_error():
    rng = np.random.default_rng(0)
    assert abs(lag1_autocorrelation(rng.standard_normal((200, 200)))) < 0.02
    smooth = np.add.outer(np.sin(np.arange(64) / 8), np.cos(np.arange(64) / 8))
    assert lag1_autocorrelation(smooth) > 0.9
    checker = np.indices((8, 8)).sum(0) % 2 * 2.0 - 1
    assert lag1_autocorrelation(checker) == pytest.approx(-1.0)


def test_pixel_lens_correlation_of_identity_and_shuffled_pairing():
    ident = samplers.stratified_groups(16, (2, 2), rng=0, batch=500, pairing="identity")
    shuf = samplers.stratified_groups(16, (2, 2), rng=0, batch=500)
    assert pixel_lens_correlation(ident) > 0.9
    assert pixel_lens_correlation(shuf) < 0.03
    assert math.isnan(pixel_lens_correlation(shuf[..., :2]))


def test_rows_are_reproducible_alone_and_independent_of_workers():
    a = error_table("checker-front", ["uniform", "jittered"], [4], 4, seed=3, workers=1)
    b = error_table("checker-front", ["jittered"], [4], 4, seed=3, workers=2)
    row_a = [r for r in a["rows"] if r["sampler"] == "jittered"][0]
    row_b = b["rows"][0]
    for key in ("rmse", "bias", "variance", "max_abs", "error_autocorr", "pixel_lens_corr"):
        assert row_a[key] == row_b[key] or (math.isnan(row_a[key]) and math.isnan(row_b[key]))


def test_formats_carry_every_column():
    result = error_table("rect-focus", ["uniform", "jittered"], [4], 3, seed=1, workers=1)
    data = json.loads(to_json(result))
    assert set(data) >= {"scene", "arguments", "versions", "reference", "rows"}
    assert set(data["rows"][0]) >= {"rmse", "rmse_se", "mae", "max_abs", "bias", "bias_se",
                                    "variance", "error_autocorr", "pixel_lens_corr", "seconds",
                                    "rays_per_s", "efficiency", "reference_exact",
                                    "reference_bound", "sampler", "spp", "strategy"}
    assert to_csv(result).splitlines()[0].startswith("sampler,spp,strategy,rmse")
    assert "| jittered | 4 | shuffled |" in to_markdown(result)


def ratio(result, name):
    rows = {r["sampler"]: r for r in result["rows"]}
    return rows[name]["rmse"] / rows["uniform"]["rmse"]


def beats(result, better, worse):
    rows = {r["sampler"]: r for r in result["rows"]}
    a, b = rows[better], rows[worse]
    return b["rmse"] - a["rmse"] > 3 * math.hypot(a["rmse_se"], b["rmse_se"])


STRATIFIED = ["jittered", "nrooks", "multijitter", "cmj", "sobol"]


@pytest.mark.parametrize("scene", ["checker-pinhole", "rect-focus"])
def test_stratified_samplers_beat_uniform_at_16_spp(scene):
    result = error_table(scene, ["uniform"] + STRATIFIED, [16], 16, seed=0)
    for name in STRATIFIED:
        assert beats(result, name, "uniform"), name
    rows = {r["sampler"]: r for r in result["rows"]}
    assert rows["jittered"]["max_abs"] < rows["uniform"]["max_abs"]


@pytest.mark.slow
def test_nrooks_on_axis_aligned_and_diagonal_edges():
    names = ["uniform", "jittered", "nrooks", "multijitter"]
    front = error_table("checker-front", names, [16], 16, seed=0)
    tilted = error_table("checker-tilted", names, [16], 16, seed=0)
    assert beats(front, "nrooks", "jittered") and beats(front, "jittered", "uniform")
    assert beats(front, "nrooks", "uniform")
    assert beats(tilted, "jittered", "nrooks")
    assert ratio(tilted, "nrooks") >= 1.5 * ratio(front, "nrooks")
    for result in (front, tilted):         # multi-jittered at or near the best
        best = min(r["rmse"] for r in result["rows"])
        assert ratio(result, "multijitter") <= 1.15 * best / {r["sampler"]: r for r in result["rows"]}["uniform"]["rmse"] + 0.15


def test_identity_pairing_on_rect_defocus_is_correlated_biased_and_worse():
    result = error_table("rect-defocus", ["jittered"], [16, 256], 8, seed=0,
                         strategies=("shuffled", "identity"))
    row = {(r["spp"], r["strategy"]): r for r in result["rows"]}
    for spp in (16, 256):
        ident, shuf = row[(spp, "identity")], row[(spp, "shuffled")]
        assert ident["rmse"] > shuf["rmse"] and ident["pixel_lens_corr"] > 0.5 > shuf["pixel_lens_corr"]
        assert abs(shuf["bias"]) <= 3 * shuf["bias_se"]
    assert abs(row[(256, "identity")]["bias"]) > 3 * row[(256, "identity")]["bias_se"]
    # shuffled keeps converging, identity does not
    assert row[(256, "shuffled")]["rmse"] < 0.3 * row[(16, "shuffled")]["rmse"]
    assert row[(256, "identity")]["rmse"] > 0.6 * row[(16, "identity")]["rmse"]


def test_grid4d_and_padded_jittered_on_rect_defocus_are_unbiased():
    joint = error_table("rect-defocus", ["grid4d"], [16], 16, seed=1, strategies=("joint",))
    shuf = error_table("rect-defocus", ["jittered"], [16], 16, seed=1)
    for row in joint["rows"] + shuf["rows"]:
        assert abs(row["bias"]) <= 3 * row["bias_se"]


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["checker-front", "checker-tilted", "checker-pinhole",
                                   "rect-focus", "rect-defocus", "rect-disk", "motion",
                                   "stereo-left", "nonsquare"])
def test_every_unbiased_sampler_is_unbiased_on_every_builtin_scene(scene):
    """Bias within the t quantile of its SE, plus the reference's own bound where it is
    inexact. The SE comes from 16 trials (15 dof) and about 80 rows are tested, so the
    quantile keeps the family-wise false alarm at 1 % (Bonferroni: 5.2 SE); a 3 SE rule
    would fail a correct sampler somewhere about one run in four."""
    from scipy import stats

    names = [n for n in samplers.names() if samplers.info(n).unbiased]
    trials = 16
    limit = stats.t.ppf(1 - 0.01 / (2 * 81), trials - 1)
    result = error_table(scene, None, [16], trials, seed=2)
    slack = 0.0 if result["reference"]["exact"] else result["reference"]["bound"]
    for row in result["rows"]:
        if row["sampler"] in names:
            assert abs(row["bias"]) <= limit * row["bias_se"] + slack, row["sampler"]


def test_adaptive_blur_trades_variance_for_bias():
    result = error_table("rect-defocus", ["jittered"], [16], 8, seed=0, adaptive_blur=True)
    plain, blurred = result["rows"]
    assert blurred["sampler"] == "jittered+blur"
    assert blurred["variance"] < 0.5 * plain["variance"]
    assert abs(blurred["bias"]) > 3 * blurred["bias_se"] + abs(plain["bias"])


@pytest.mark.parametrize("args, message", [
    (["--samplers", "bogus"], "unknown sampler 'bogus'"),
    (["--scene", "nope"], "unknown scene 'nope'"),
    (["--spp", "0"], "spp must be an integer >= 1"),
    (["--trials", "1"], "trials must be an integer >= 2"),
    (["--samplers", "nqueens", "--spp", "3"], "cannot make 3 samples per pixel"),
    (["--strategy", "diagonal"], "--strategy must be one of shuffled, joint, identity, got 'diagonal'"),
])
def test_table_errors_exit_2_before_work_and_write_nothing(tmp_path, args, message):
    out = run("table", *args, "-o", str(tmp_path / "t.md"))
    assert out.returncode == 2 and message in out.stderr, out.stderr
    assert list(tmp_path.iterdir()) == []


def test_grid4d_at_17_spp_is_allowed_and_degenerates():
    result = error_table("rect-defocus", ["grid4d"], [17], 2, seed=0, strategies=("joint",))
    assert result["rows"][0]["spp"] == 17


@pytest.mark.slow
def test_table_cli_json_and_pareto_and_variance(tmp_path):
    out = run("table", "--scene", "rect-focus", "--samplers", "uniform,jittered", "--spp", "4",
              "--trials", "2", "--format", "json", "-o", str(tmp_path / "t.json"))
    assert out.returncode == 0, out.stderr
    assert json.loads((tmp_path / "t.json").read_text())["scene"] == "rect-focus"
    out = run("pareto", "--scene", "rect-focus", "--samplers", "uniform,jittered", "--spp", "1,4,16",
              "--trials", "2", "-o", str(tmp_path / "p.png"), "--data", str(tmp_path / "p.csv"))
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "p.csv").read_text().count("\n") == 7
    out = run("variance", "--scene", "rect-focus", "--trials", "3", "-o", str(tmp_path / "v.png"))
    assert out.returncode == 0 and (tmp_path / "v.png").read_bytes()[:4] == b"\x89PNG"


def test_the_header_states_the_reference_bound_as_mean_worst_and_count():
    """The header said "reference bounded by 0.81" (the worst pixel) beside an RMSE of
    0.015; it now says how many pixels are bounded, their mean bound and the worst."""
    import dataclasses

    import raytrace
    from analysis.report import to_markdown
    from analysis.table import error_table

    scene = raytrace.load_scene("checker-pinhole")
    scene = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(24, 16)))
    result = error_table(scene, ["uniform"], [1], 2, workers=1, progress=False)
    ref = raytrace.reference(scene)
    got = result["reference"]
    assert got["bounded_pixels"] == np.count_nonzero(ref.bound) > 0
    assert got["pixels"] == 24 * 16 and got["bound_mean"] == pytest.approx(ref.bound.mean())
    header = to_markdown(result).splitlines()[0]
    assert f"{got['bounded_pixels']} of 384 pixels bounded" in header
    assert f"mean bound {got['bound_mean']:.2g}" in header and f"worst pixel {got['bound']:.2g}" in header


def test_samplers_the_table_leaves_out_are_named_with_the_reason():
    """`table --adaptive ... --spp 8` dropped oa and oa-jittered without a word."""
    from analysis.report import to_markdown
    from analysis.table import error_table

    result = error_table("checker-front", None, [8], 2, workers=1, progress=False)
    left = {o["sampler"]: o["reason"] for o in result["left_out"]}
    assert {"oa", "oa-jittered", "poisson"} <= set(left)
    assert "square of a prime power" in left["oa"]
    shown = {r["sampler"] for r in result["rows"]}
    assert not shown & set(left)
    assert "Left out (no sampler named): " in to_markdown(result)
    named = error_table("checker-front", ["uniform"], [8], 2, workers=1, progress=False)
    assert named["left_out"] == []


def test_one_row_alone_is_the_tables_row():
    """`case_row` (the explorer's row, plan / run / rows of one case) gives the numbers
    the whole table gives for that case (all but the timings)."""
    from analysis.table import case_row, error_table

    table = error_table("checker-tilted", ["jittered", "uniform"], [4], 3, seed=5, workers=1,
                        progress=False)
    row, images = case_row("checker-tilted", "uniform", 4, "shuffled", 3, seed=5)
    expected = next(r for r in table["rows"] if r["sampler"] == "uniform")
    from analysis.timing import TIMED_KEYS

    assert images.shape[0] == 3
    assert row.keys() == expected.keys()
    for key in row.keys() - set(TIMED_KEYS):    # NaN (no lens) equal to NaN
        assert row[key] == expected[key] or (row[key] != row[key] and expected[key] != expected[key]), key


def test_a_cancelled_run_stops_between_trials():
    """The explorer's newer request replaces an older one: `run_plan(cancelled=)` asks
    before every trial and stops with `Cancelled` once it says so."""
    from analysis.table import Cancelled, plan_table, run_plan

    plan = plan_table("checker-tilted", ["uniform"], [4], 5, workers=1)
    asked = []

    def cancelled():
        asked.append(1)
        return len(asked) > 2
    with pytest.raises(Cancelled):
        run_plan(plan, False, cancelled=cancelled)
    assert len(asked) == 3                    # two trials ran, the third was refused
    assert len(run_plan(plan, False, cancelled=lambda: False)) == 5


# --- one engine, named, and one way of timing (issue 36, item 4) ---------------------------
# Before, 'auto' chose the engine from the table's total rays and never said which: the
# same case (checker-tilted, uniform, 16 spp) read 0.28 ms a render in `make demo`
# (compiled) and 14 ms in `samplab table --samplers uniform` (numpy). These tests check
# structure (which engine traced, what the output names, how often a render is timed),
# never a time.

def _engines_used(monkeypatch):
    """The engine of every render from now on, as the renderer chose it."""
    module = importlib.import_module("raytrace.renderer")
    used, choose = [], module.choose_engine

    def spy(engine, world, rays):
        used.append(choose(engine, world, rays))
        return used[-1]
    monkeypatch.setattr(module, "choose_engine", spy)
    return used


def test_every_row_is_on_one_engine_named_in_markdown_csv_and_json():
    result = error_table("checker-front", ["uniform", "jittered"], [1, 4], 2, seed=0, workers=1,
                         progress=False)
    engine = result["timing"]["engine"]
    assert engine in ("numpy", "numba")
    assert {row["engine"] for row in result["rows"]} == {engine}
    header = to_markdown(result).splitlines()[0]
    assert f"on engine {engine} (" in header and "steady state" in header
    data = json.loads(to_json(result))
    assert data["timing"]["engine"] == engine and data["arguments"]["engine"] == "auto"
    assert {row["engine"] for row in data["rows"]} == {engine}
    lines = to_csv(result).splitlines()
    column = lines[0].split(",").index("engine")
    assert {line.split(",")[column] for line in lines[1:]} == {engine}
    for row in result["rows"]:              # timed the documented way: repeats, a fixed cost
        assert row["timed_renders"] >= row["trials"] and row["fixed_seconds"] > 0


def test_a_small_and_a_large_table_use_the_same_engine_under_auto():
    """In a fresh process (no kernels loaded), 3072 rays then 3.1 M: the old 'auto'
    traced the first on numpy and the second compiled."""
    script = """
import importlib, json, sys
import raytrace
from analysis.table import error_table
module = importlib.import_module("raytrace.renderer")
used, choose = [], module.choose_engine
module.choose_engine = lambda engine, world, rays: used.append(choose(engine, world, rays)) or used[-1]
engines = []
for spp, trials in ((1, 2), (256, 8)):
    used.clear()
    result = error_table("checker-front", ["uniform"], [spp], trials, workers=1, progress=False)
    engines.append([sorted(set(used)), result.get("timing", {}).get("engine")])
print(json.dumps(engines))
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    (small, small_named), (large, large_named) = json.loads(out.stdout)
    assert small == large and len(small) == 1, (small, large)
    assert small_named == large_named == small[0]
    from samplers.kernels import available
    assert small[0] == ("numba" if available() else "numpy")


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_an_explicit_engine_is_honoured_by_table_and_row(monkeypatch, engine):
    from analysis.table import case_row
    from samplers.kernels import available

    if engine == "numba" and not available():
        pytest.skip("numba is not importable here")
    used = _engines_used(monkeypatch)
    result = error_table("checker-tilted", ["uniform"], [16], 2, workers=1, progress=False,
                         engine=engine)
    assert set(used) == {engine} and result["timing"]["engine"] == engine
    assert result["rows"][0]["engine"] == engine
    used.clear()
    row, _ = case_row("checker-tilted", "uniform", 16, "shuffled", 2, engine=engine)
    assert set(used) == {engine} and row["engine"] == engine


def test_bad_engines_are_refused_before_work():
    from analysis.table import plan_table

    with pytest.raises(ValueError, match=r"engine must be one of \('auto', 'numpy', 'numba'\), "
                       "got 'cuda'"):
        plan_table("checker-front", ["uniform"], [4], 2, engine="cuda")
    # the adaptive rows trace with numpy only, and a table's rows share one engine
    with pytest.raises(ValueError, match="engine 'numba' cannot time the adaptive rows"):
        plan_table("checker-pinhole", ["uniform"], [4], 2, adaptive=("four-corners",),
                   engine="numba")
    plan = plan_table("checker-pinhole", ["uniform"], [4], 2, adaptive=("four-corners",))
    assert plan.engine == "numpy" and {job[-1] for job in plan.jobs} == {"numpy"}


def test_the_table_and_pareto_commands_take_engine_and_print_it(tmp_path):
    from analysis.cli import _build_parser
    from raytrace import ENGINES as library

    parser = _build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("table", "pareto"):
        assert next(a for a in commands[name]._actions if a.dest == "engine").choices == library
    pareto = parser.parse_args(["pareto", "-o", "p.png", "--engine", "numpy"])
    assert pareto.engine == "numpy"
    out = run("table", "--scene", "rect-focus", "--samplers", "uniform", "--spp", "4",
              "--trials", "2", "--engine", "numpy")
    assert out.returncode == 0, out.stderr
    assert "on engine numpy (numpy arrays) for every row" in out.stdout.splitlines()[0]


def test_a_render_is_timed_until_enough_time_is_measured():
    """`steady_seconds` on a fake clock: repeats until MIN_SECONDS are timed, at most
    MAX_REPEATS, at least ``min_repeats``."""
    import analysis.timing as timing

    def clock(step):
        now = [0.0]

        def read():
            now[0] += step                  # a render measures one step
            return now[0]
        return read
    calls = []
    for step, expected in ((0.004, 3), (0.00001, timing.MAX_REPEATS), (0.5, 1)):
        calls.clear()
        result, seconds, count = timing.steady_seconds(lambda: calls.append(1) or "first",
                                                       clock=clock(step))
        assert (result, count, len(calls)) == ("first", expected, expected)
        assert seconds == pytest.approx(step)
    assert timing.steady_seconds(lambda: None, min_repeats=5, statistic=min,
                                 clock=clock(0.5))[2] == 5
