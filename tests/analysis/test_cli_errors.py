"""Careless input: one line on stderr, exit code 2, no traceback, no file, before work."""

import importlib
import json
import subprocess
import sys

import numpy as np
import pytest
from samplab_runner import samplab as run


@pytest.mark.slow
@pytest.mark.parametrize("args, message", [
    # a name left out between commas is a slip, not a shorter list (issue 36 review)
    (["table", "--samplers", "uniform,", "--trials", "2"], "has an empty name between its commas"),
    (["table", "--samplers", "uniform,,jittered", "--trials", "2"], "(uniform,jittered?)"),
    (["render", "--scene", "{tmp}", "-o", "{tmp}/r.png"], "is a folder; give a scene file"),
    (["reference", "--scene", "{tmp}", "-o", "{tmp}/r.npy"], "is a folder; give a scene file"),
    (["analyse", "{tmp}"], "is a folder; give a point file"),
    (["sweep", "{tmp}"], "Is a directory"),
    (["table", "--scene", "checker-front", "-o", "{tmp}"], "-o '{tmp}' is a folder"),
    (["render", "--scene", "checker-front", "-o", "{tmp}"], "-o '{tmp}' is a folder"),
    (["pareto", "--scene", "checker-front", "-o", "{tmp}/p.png", "--data", "{tmp}"],
     "--data '{tmp}' is a folder"),
    (["samples", "jittered", "--n", "4", "-o", "{tmp}/nowhere/p.csv"], "does not exist"),
    (["render", "--scene", "checker-front", "--resolution", "100000x100000", "-o", "{tmp}/r.png"],
     "needs about"),
    (["reference", "--scene", "checker-front", "--resolution", "100000x100000", "-o", "{tmp}/r.npy"],
     "needs about"),
    (["figures", "-o", "{tmp}/new", "--only", "foo"], "unknown figure 'foo'"),
    # issue 36: a misspelt name is answered as a misspelt scene key is
    (["table", "--samplers", "sobolowen"], "did you mean sobol-owen?"),
    (["convergence", "--integrand", "dsk", "-o", "{tmp}/c.png"], "did you mean disk?"),
    (["table", "--scene", "checker-frnt"], "did you mean checker-front?"),
    # `--samplers ''` ran all 15; a repeated option let the last win; `--sampler` was an
    # abbreviation of `--samplers`; `--seed -1` was numpy's "expected non-negative integer"
    (["table", "--samplers", ""], "--samplers '' names nothing"),
    (["table", "--seed", "1", "--seed", "2"], "argument --seed: given twice"),
    (["samples", "uniform", "-n", "4", "--n", "8"], "argument -n/--n: given twice"),
    (["table", "--sampler", "uniform"], "unrecognized arguments: --sampler"),
    (["table", "--seed", "-1"], "argument --seed: expected a non-negative integer, got '-1'"),
    (["discrepancy", "uniform", "-n", "4", "--seed", "-1"], "argument --seed: expected"),
    (["render", "--scene", "checker-front", "--seed", "-1", "-o", "{tmp}/r.png"],
     "argument --seed: expected"),
    # validation before any work: the folder was made first; the bound replaced the image
    (["figures", "-o", "{tmp}/new", "--samplers", "nosuch"], "unknown sampler 'nosuch'"),
    (["reference", "--scene", "checker-front", "-o", "{tmp}/r.npy", "--bound", "{tmp}/r.npy"],
     "name the same file"),
])
def test_one_line_exit_2_no_file(tmp_path, args, message):
    args = [a.format(tmp=tmp_path) for a in args]
    before = sorted(tmp_path.rglob("*"))
    out = run(*args)
    assert out.returncode == 2, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr
    assert message.format(tmp=tmp_path) in out.stderr
    assert sorted(tmp_path.rglob("*")) == before            # nothing written, no folder made


def test_a_bad_output_is_refused_before_any_work(tmp_path, monkeypatch):
    """A folder as -o was found after 6 s of table work, which was then lost."""
    import analysis.table
    from analysis.cli import main

    def no_work(*args, **kwargs):
        raise AssertionError("the table was computed before the output was checked")

    monkeypatch.setattr(analysis.table, "error_table", no_work)
    assert main(["table", "--scene", "checker-front", "-o", str(tmp_path)]) == 2


def test_a_table_too_big_is_refused_before_its_cases_are_checked(monkeypatch):
    """Issue 36: at 10**8 spp each sampler's case check drew a pixel's 10**8 samples first
    (3-11 s, minutes when memory is short), then the memory check refused the table."""
    import analysis.table
    from analysis.cli import main

    def no_work(*args, **kwargs):
        raise AssertionError("a case was checked before the table's memory")

    monkeypatch.setattr(analysis.table, "check_case", no_work)
    for samplers in ("all", "uniform,jittered"):
        assert main(["table", "--scene", "checker-front", "--spp", "100000000",
                     "--samplers", samplers]) == 2


def test_explain_checks_every_sampler_before_the_first_ones_work(monkeypatch):
    """Issue 36: `explain --samplers uniform,nosuch` measured uniform, then refused nosuch."""
    import analysis.explain
    from analysis.cli import main

    def no_work(*args, **kwargs):
        raise AssertionError("a sampler was measured before every name was checked")

    monkeypatch.setattr(analysis.explain, "predicted_variance", no_work)
    assert main(["explain", "--samplers", "uniform,nosuch"]) == 2


@pytest.mark.slow
def test_figures_only_keeps_the_other_rows_of_the_index(tmp_path):
    """`figures --only X` rewrote index.md with X alone."""
    from analysis.figures import make_figures

    make_figures(tmp_path, quick=True, only=["disk-maps"], progress=False)
    make_figures(tmp_path, quick=True, only=["gallery"], progress=False)
    index = (tmp_path / "index.md").read_text()
    assert "![disk-maps](disk-maps.png)" in index and "![gallery](gallery.png)" in index
    assert index.index("![gallery]") < index.index("![disk-maps]")     # in FIGURES order


def test_every_option_says_what_it_does():
    """24 options had no help text (render's --sampler/--spp/--strategy/--seed, ...)."""
    import argparse

    from analysis.cli import _build_parser

    parser = _build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    bare = [f"{name} {action.option_strings[-1] if action.option_strings else action.dest}"
            for name, sub in commands.choices.items() for action in sub._actions
            if not action.help and "-h" not in action.option_strings]
    assert not bare
    for name, sub in commands.choices.items():
        assert sub.format_help()                              # every help renders
        assert commands._choices_actions[list(commands.choices).index(name)].help, name


def test_integrands_lists_what_integrand_options_take():
    import analysis

    out = run("integrands")
    assert out.returncode == 0
    assert [line.split()[0] for line in out.stdout.splitlines()] == list(analysis.INTEGRANDS)
    assert "integrands` lists them" in " ".join(run("convergence", "--help").stdout.split())


def test_table_strategy_errors_point_at_adaptive_rows():
    out = run("table", "--strategy", "foo")
    assert out.returncode == 2 and "shuffled, joint, identity" in out.stderr
    assert "--adaptive" in out.stderr


@pytest.mark.slow
def test_counts_of_one_are_singular(tmp_path):
    """"wrote 1 figures", "1 realisations"."""
    out = run("figures", "-o", str(tmp_path / "f"), "--only", "disk-maps", "--quick", "--no-progress")
    assert out.returncode == 0 and "wrote 1 figure and index.md" in out.stdout
    assert run("samples", "jittered", "--n", "64", "--seed", "1", "--format", "utk",
               "-o", str(tmp_path / "p.txt")).returncode == 0
    out = run("analyse", str(tmp_path / "p.txt"))
    assert out.returncode == 0 and ": 1 realisation of 64 points" in out.stdout


# Issue 36, outside the command line: what a user of the notebooks sees and commits.

def test_no_notebook_cell_prints_a_return_value():
    """Cells of 02, 04 and 05 ended on a call whose value Jupyter prints under the figure
    (``Text(0.5, 1.0, '...')``, ``<matplotlib.legend.Legend ...>``)."""
    import ast
    import json
    from pathlib import Path

    shows = {"print", "display", "show", "app"}       # None, or meant to be shown
    leaks = []
    for notebook in sorted((Path(__file__).parents[2] / "notebooks").glob("*.ipynb")):
        cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
        for number, cell in enumerate(cells):
            code = "".join(line for line in cell["source"] if not line.lstrip().startswith("%"))
            body = ast.parse(code).body if cell["cell_type"] == "code" else []
            if not body or code.rstrip().endswith(";") or not isinstance(body[-1], ast.Expr):
                continue
            call = body[-1].value
            name = getattr(getattr(call, "func", None), "id", None) or getattr(
                getattr(call, "func", None), "attr", None)
            if not isinstance(call, ast.Call) or name not in shows:
                leaks.append(f"{notebook.name} cell {number}: {ast.unparse(call)[:60]}")
    assert not leaks


def test_jupyter_checkpoints_are_ignored():
    from pathlib import Path

    out = subprocess.run(["git", "check-ignore", "-q",
                          "notebooks/.ipynb_checkpoints/01-camera-checkpoint.ipynb"],
                         cwd=Path(__file__).parents[2])
    assert out.returncode == 0


@pytest.mark.slow
@pytest.mark.parametrize("args, written", [
    (["render", "--scene", "checker-front", "--resolution", "8x6", "-o", "{tmp}/r.png"], ["r.png"]),
    (["pareto", "--scene", "checker-front", "--resolution", "8x6", "--samplers", "uniform",
      "--spp", "1,2", "--trials", "2", "-o", "{tmp}/p.png", "--data", "{tmp}/p.csv"], ["p.png", "p.csv"]),
    (["variance", "--scene", "checker-front", "--resolution", "8x6", "--trials", "2",
      "-o", "{tmp}/v.png"], ["v.png"]),
    (["error-spectrum", "--scene", "checker-front", "--resolution", "16x16", "--samplers", "uniform",
      "--trials", "2", "-o", "{tmp}/e.png"], ["e.png"]),
    (["periodogram", "jittered", "-n", "16", "--trials", "2", "-o", "{tmp}/g.png"], ["g.png"]),
])
def test_a_command_that_writes_a_file_says_so(tmp_path, args, written):
    """Issue 36: these five printed nothing at all, where `figures` says what it wrote."""
    out = run(*[a.format(tmp=tmp_path) for a in args])
    assert out.returncode == 0, out.stderr
    assert out.stderr.splitlines()[-1] == "samplab: wrote " + ", ".join(
        str(tmp_path / name) for name in written)


def test_samples_follows_the_suffix_of_o_or_refuses_it(tmp_path):
    """Issue 36: `samples -o pts.png` wrote csv text into pts.png."""
    import numpy as np

    out = run("samples", "jittered", "-n", "4", "-o", str(tmp_path / "pts.png"))
    assert out.returncode == 2 and "not a picture" in out.stderr and not list(tmp_path.iterdir())
    out = run("samples", "jittered", "-n", "4", "-o", str(tmp_path / "p.json"), "--format", "csv")
    assert out.returncode == 2 and "names json, --format says csv" in out.stderr
    assert run("samples", "jittered", "-n", "4", "-o", str(tmp_path / "p.npy")).returncode == 0
    assert np.load(tmp_path / "p.npy").shape == (4, 2)
    assert run("samples", "jittered", "-n", "4", "-o", str(tmp_path / "p.json")).returncode == 0
    assert len(json.loads((tmp_path / "p.json").read_text())) == 4


@pytest.mark.slow
def test_audit_of_point_files_refuses_the_options_of_a_sampler(tmp_path):
    """Issue 36: `audit FILE --n 16` audited the file's points, its -n silently unused."""
    for name in ("a.csv", "b.csv"):
        assert run("samples", "jittered", "-n", "16", "-o", str(tmp_path / name)).returncode == 0
    files = [str(tmp_path / "a.csv"), str(tmp_path / "b.csv")]
    out = run("audit", *files, "--n", "16")
    assert out.returncode == 2 and "-n does not apply to point files" in out.stderr
    out = run("audit", *files, "--dim", "2", "--seed", "3")
    assert out.returncode == 2 and "--dim, --seed do not apply" in out.stderr
    assert run("audit", *files, "--format", "json").returncode == 0


def test_help_says_the_defaults_the_docs_say():
    """Issue 36: a required -n showed "default: auto", explore's --width no default, and
    render's auto engine a threshold (2**20) the engine no longer used."""
    from analysis.explore import DEFAULTS
    from raytrace.engine.choice import NUMBA_MIN_RAYS

    for command in ("samples", "periodogram", "discrepancy"):
        text = " ".join(run(command, "--help").stdout.split())
        assert "default" not in text.split("-n N, --n N")[1].split(" --")[0], command
    width = " ".join(run("explore", "--help").stdout.split()).split("--width WIDTH")[-1]
    assert f"(default: {DEFAULTS['resolution']})" in width.split("--port")[0]
    engine = " ".join(run("render", "--help").stdout.split())
    assert f"2**{NUMBA_MIN_RAYS.bit_length() - 1}" in engine


def test_a_reference_is_named_exact_only_when_it_is():
    """Issue 36: checker-pinhole's reference, bounded at the horizon, said exact-checkerboard."""
    from raytrace import load_scene, reference
    from analysis.cli._options import with_resolution

    for name in ("checker-pinhole", "checker-front", "rect-focus", "motion"):
        ref = reference(with_resolution(load_scene(name), "12x8"))
        assert ref.method.startswith("exact-") == ref.exact, (name, ref.method, ref.max_bound)
    assert not reference(with_resolution(load_scene("checker-pinhole"), "12x8")).exact


@pytest.mark.parametrize("args, words", [
    (["table", "--scene", "checker-front", "--samplers", "uniform", "--trials", "20000"],
     "20000 renders: about"),
    (["discrepancy", "uniform", "-n", "4000000", "--trials", "2"], "2 patterns of 4000000 points: about"),
    (["periodogram", "uniform", "-n", "65536", "-o", "{tmp}/p.png"], "64 periodograms of 65536 points"),
])
def test_a_run_of_minutes_says_how_long_before_it_starts(tmp_path, args, words):
    """Issue 36: these ran for minutes (hours at 10**6 points) without a word."""
    import os
    import select
    import signal

    proc = subprocess.Popen([sys.executable, "-m", "analysis.cli", *[a.format(tmp=tmp_path) for a in args]],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        ready, _, _ = select.select([proc.stderr], [], [], 60)
        line = proc.stderr.readline() if ready else ""
    finally:
        os.killpg(proc.pid, signal.SIGKILL)          # the run itself is not the test
        proc.wait()
        proc.stderr.close()
    assert words in line and "here; Ctrl-C stops it" in line, line


def test_a_cold_kernel_cache_is_named_before_the_compile(monkeypatch, capsys):
    """Issue 36: the first table after an install sat silent for ~30 s while numba
    compiled; once a process, a note on stderr says so (cached kernels: no note)."""
    import dataclasses
    import logging
    import os

    import raytrace._compile_note as note
    import raytrace.engine.choice
    from analysis.cli import _tell_library_notes
    from raytrace import load_scene, render

    calls = []
    monkeypatch.setattr(importlib.import_module("raytrace.renderer"), "tell_if_compiling",
                        lambda: calls.append(1))
    scene = load_scene("checker-front")
    one = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(1, 1)))
    render(one, "uniform", 1, engine="numpy")
    render(one, "uniform", 1, engine="numba")
    assert calls == [1]                       # asked on the compiled path only

    monkeypatch.setattr(raytrace.engine.choice, "kernels_loaded", lambda: False)
    logger = logging.getLogger("raytrace")
    real = os.path.exists
    ours = [h for h in logger.handlers if getattr(h, "samplab", False)]
    for handler in ours:                       # an earlier main() bound another stderr
        logger.removeHandler(handler)
    _tell_library_notes()
    try:
        for cold in (False, True):
            monkeypatch.setattr(note, "_told", [])
            monkeypatch.setattr(os.path, "exists",
                                lambda p, cold=cold: not cold if str(p).endswith(".nbi") else real(p))
            note.tell_if_compiling()
            note.tell_if_compiling()
            said = capsys.readouterr().err
            assert said == ("samplab: compiling the kernels (first use only, ~30 s)\n" if cold else "")
    finally:
        for handler in [h for h in logger.handlers if getattr(h, "samplab", False)]:
            logger.removeHandler(handler)
        for handler in ours:
            logger.addHandler(handler)


@pytest.mark.slow
def test_figures_label_their_lines_and_keep_legends_and_titles_readable(tmp_path, monkeypatch):
    """Issue 36: coverage's 95 % line had no label and its legend drew the dashed controls
    solid, over the curves; periodogram colour bars had no label; the error spectrum's
    title ran off the figure and its legend covered the low frequencies; nrooks-shuffle's
    title was one line wider than the figure."""
    import json as json_module

    import analysis.figures.lecture as lecture
    import analysis.figures.plots as plots

    drawn = []
    monkeypatch.setattr(plots, "save", lambda fig, path: drawn.append(fig))
    monkeypatch.setattr(lecture, "save", lambda fig, path: drawn.append(fig))
    assert run("coverage", "--per-interval", "2,4", "--intervals", "8", "--trials", "4", "--spp", "2",
               "--resolution", "4x3", "-o", str(tmp_path / "c.png"), "--data",
               str(tmp_path / "c.json")).returncode == 0
    plots.coverage_figure(json_module.loads((tmp_path / "c.json").read_text()), "unused.png")
    legend = drawn[-1].axes[1].get_legend()
    entries = {t.get_text(): h for t, h in zip(legend.get_texts(), legend.legend_handles)}
    assert "nominal 95%" in entries and entries["shared-scramble"].get_linestyle() == "--"
    assert legend.get_bbox_to_anchor().x0 > drawn[-1].axes[1].get_window_extent().x1 - 1
    plots.periodogram_figure(np.random.default_rng(0).random((16, 2)), np.ones((9, 9)), "t",
                             "unused.png")
    assert "mean power" in drawn[-1].axes[-1].get_ylabel()             # the colour bar
    result = {"scene": "s", "spp": 4, "trials": 2, "samplers": {"uniform": {
        "radial": {"frequency": [0.1, 0.2], "power": [1.0, 1.1]}, "low_frequency_power": 1.0,
        "low_frequency_power_se": 0.1, "rmse": 0.1}}}
    plots.error_spectrum_figure(result, "unused.png")
    assert "\n" in drawn[-1].axes[0].get_title() and drawn[-1].legends
    assert drawn[-1].axes[0].get_legend() is None
    lecture.nrooks_shuffle("unused.png", quick=True)
    assert "\n" in drawn[-1].get_suptitle()


def test_a_reader_that_stops_early_is_no_error():
    """`samplab scenes | head -1`: the reader closes the pipe, which is its right, not
    samplab's error (it printed 'samplab: error: Broken pipe' and exited 2)."""
    command = f"{sys.executable} -m analysis.cli scenes | true"
    for _ in range(3):                  # `true` exits before samplab's start-up is over
        done = subprocess.run(["bash", "-c", f"set -o pipefail; {command}"], capture_output=True,
                              text=True, timeout=120)
        assert done.returncode == 0 and done.stderr == "", done.stderr
