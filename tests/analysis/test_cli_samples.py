"""The installed console script, run the way a user runs it."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import samplers

SAMPLAB = [sys.executable, "-m", "analysis.cli"]


def run(*args, cwd=None):
    return subprocess.run([*SAMPLAB, *args], capture_output=True, text=True, cwd=cwd)


def test_samples_csv_round_trips_every_bit():
    out = run("samples", "multijitter", "--n", "16", "--seed", "3")
    assert out.returncode == 0, out.stderr
    got = np.array([[float(v) for v in line.split(",")] for line in out.stdout.splitlines()])
    assert np.array_equal(got, samplers.multijitter(16, rng=3))


def test_samples_json_and_npy(tmp_path):
    out = run("samples", "grid4d", "--n", "16", "--seed", "1", "--format", "json")
    assert np.array_equal(np.array(json.loads(out.stdout)), samplers.grid4d(16, rng=1))
    target = tmp_path / "p.npy"
    out = run("samples", "nrooks", "--n", "8", "--dim", "3", "--seed", "2", "--format", "npy",
              "-o", str(target))
    assert out.returncode == 0, out.stderr
    assert np.array_equal(np.load(target), samplers.nrooks(8, 3, rng=2))
    assert os.listdir(tmp_path) == ["p.npy"]          # no temporary file left behind


@pytest.mark.parametrize("args, message", [
    (["samples", "bogus", "--n", "4"], "unknown sampler 'bogus'"),
    (["samples", "uniform", "--n", "0"], "n must be an integer >= 1, got 0"),
    (["samples", "nqueens", "--n", "3"], "n must be 1 or >= 4"),
    (["samples", "cmj", "--n", "4", "--dim", "3"], "dim must be one of 2"),
    (["samples", "uniform", "--n", "4", "--format", "npy"], "needs -o FILE"),
    (["samples", "uniform", "--n", "four"], "expected comma-separated integers, got 'four'"),
])
def test_bad_input_is_one_line_exit_2_and_no_file(tmp_path, args, message):
    out = run(*args, "-o", str(tmp_path / "out.csv")) if "--format" not in args else run(*args)
    assert out.returncode == 2
    assert message in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_samplers_lists_every_name():
    out = run("samplers")
    assert [line.split()[0] for line in out.stdout.splitlines()] == samplers.names()


def test_console_script_is_installed_and_reports_its_version():
    exe = os.path.join(os.path.dirname(sys.executable), "samplab")
    out = subprocess.run([exe, "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.startswith("samplab ")


@pytest.mark.slow
def test_integrand_demo_shows_jittered_beating_uniform():
    out = run("demo", "--integrand", "disk", "--trials", "400", "--n", "16")
    assert out.returncode == 0, out.stderr
    rows = {line.split("|")[1].strip(): line.split("|") for line in out.stdout.splitlines()
            if line.startswith("| ") and "sampler" not in line}
    assert float(rows["jittered"][4]) < 0.7      # RMSE ratio to uniform at n = 16


def test_help_and_version_do_not_import_numpy():
    code = ("import sys, contextlib, io, analysis.cli as c\n"
            "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
            "    c.main(['--version'])\n"
            "print('numpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr
