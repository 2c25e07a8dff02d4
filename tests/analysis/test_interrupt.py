"""Ctrl-C (issue 24): the command stops, says what it kept, and nothing else.

Before: Ctrl-C during a sweep printed a 23-line worker traceback before the clean
message (every pool worker got the signal and printed its own), and Ctrl-C during
``figures`` said "no output file was written" after gallery.png was written. A
terminal sends SIGINT to the whole process group; so do these tests.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

SWEEP = """name = "stop"
seed = 1
trials = 4
output = "{output}"
scenes = ["checker-front", "checker-tilted"]
samplers = ["uniform", "jittered", "multijitter", "sobol-owen"]
spp = [16, 64]
"""


def _as_a_terminal_starts_it():
    """A new process group with SIGINT at its default, as a terminal's foreground command
    has it: a shell's background job (and so a test run started with ``&``) ignores
    SIGINT, and a child that inherits the ignored signal never sees Ctrl-C (every test
    here then saw the command finish with exit 0)."""
    os.setsid()
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt_when(args, ready, cwd, timeout=120):
    """Run ``samplab ARGS`` in its own process group; SIGINT the group once ``ready()``."""
    process = subprocess.Popen([sys.executable, "-m", "analysis.cli", *args], cwd=cwd,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=_as_a_terminal_starts_it)
    deadline = time.monotonic() + timeout
    while not ready() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert process.poll() is None, "the command ended before it could be interrupted"
    os.killpg(process.pid, signal.SIGINT)
    try:
        out, err = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)      # a hung run must not outlive the test
        process.communicate()
        raise
    return process.returncode, out, err


@pytest.mark.slow
def test_an_interrupted_sweep_prints_one_line_and_no_worker_traceback(tmp_path):
    (tmp_path / "s.toml").write_text(SWEEP.format(output="out.csv"))
    parts = tmp_path / "out.csv.parts"
    code, _, err = interrupt_when(["sweep", "s.toml", "--workers", "2", "--no-progress"],
                                  lambda: parts.is_dir() and any(parts.glob("case-*.csv")), tmp_path)
    assert code == 130
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "--resume" in lines[0], err
    assert not (tmp_path / "out.csv").exists()


@pytest.mark.slow
def test_an_interrupted_dask_sweep_prints_one_line_too(tmp_path):
    """Issue 36: on Dask each worker printed its KeyboardInterrupt traceback and a warning
    per cancelled case before the line."""
    import pytest

    pytest.importorskip("distributed")
    (tmp_path / "s.toml").write_text(SWEEP.format(output="out.csv").replace("trials = 4", "trials = 200"))
    parts = tmp_path / "out.csv.parts"
    code, _, err = interrupt_when(["sweep", "s.toml", "--executor", "dask", "--workers", "2",
                                   "--no-progress"],
                                  lambda: parts.is_dir() and any(parts.glob("case-*.csv")), tmp_path)
    assert code == 130
    lines = [line for line in err.strip().splitlines() if not line.startswith("dask dashboard:")]
    assert len(lines) == 1 and "--resume" in lines[0], err


@pytest.mark.slow
def test_an_interrupted_figures_run_names_what_it_wrote(tmp_path):
    out = tmp_path / "figs"
    code, _, err = interrupt_when(["figures", "-o", str(out), "--quick", "--no-progress"],
                                  lambda: (out / "gallery.png").exists(), tmp_path)
    assert code == 130 and "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "gallery.png" in lines[0] and "no output file was written" not in lines[0]
    for name in os.listdir(out):                 # what it names exists, nothing half-written
        assert not name.startswith(".samplab-")
