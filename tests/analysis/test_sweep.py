"""Sweeps: the same bytes on any executor, resumable, and robust to a lost worker."""

import csv
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from analysis.studies.sweep import load_sweep, read_table, run_sweep

ROOT = Path(__file__).resolve().parents[2]

SWEEP = """name = "t"
seed = 5
trials = {trials}
output = "{output}"
scenes = ["checker-front"]
integrands = ["disk", "edge"]
samplers = ["uniform", "jittered"]
spp = [4, 16]
"""


def write(tmp_path, output="out.csv", trials=3):
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP.format(output=output, trials=trials))
    return path


def deterministic(path):
    return [{k: v for k, v in r.items() if k not in ("seconds", "rays_per_s")}
            for r in read_table(path)]


@pytest.mark.slow
def test_local_and_local_cluster_give_the_same_bytes(tmp_path):
    sweep = load_sweep(write(tmp_path))
    assert len(sweep.cases) == 12
    local = deterministic(run_sweep(sweep, workers=2))
    (tmp_path / "out.csv").rename(tmp_path / "local.csv")
    dask = deterministic(run_sweep(sweep, executor="dask", workers=2))
    assert local == dask and len(local) == 12 * 3


def test_resume_skips_finished_cases(tmp_path):
    sweep = load_sweep(write(tmp_path))
    full = deterministic(run_sweep(sweep, workers=1))
    parts = tmp_path / "out.csv.parts"
    for path in sorted(parts.glob("case-*.csv"))[::2]:      # as if killed half way
        path.unlink()
    kept = {p.name: p.stat().st_mtime_ns for p in parts.glob("case-*.csv")}
    again = deterministic(run_sweep(sweep, workers=1, resume=True))
    assert again == full
    assert all(parts.joinpath(name).stat().st_mtime_ns == mtime for name, mtime in kept.items())


@pytest.mark.slow
def test_a_worker_lost_mid_sweep_loses_and_duplicates_nothing(tmp_path):
    from distributed import Client, LocalCluster

    sweep = load_sweep(write(tmp_path, trials=6))
    reference = deterministic(run_sweep(sweep, workers=1))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        result = {}
        thread = threading.Thread(target=lambda: result.setdefault(
            "path", run_sweep(sweep, executor="dask", scheduler=cluster.scheduler_address)))
        thread.start()
        parts = tmp_path / "out.csv.parts"
        deadline = time.monotonic() + 60
        while not list(parts.glob("case-*.csv")) and time.monotonic() < deadline:
            time.sleep(0.05)
        victim = list(client.scheduler_info()["workers"])[0]
        pid = client.run(os.getpid, workers=[victim])[victim]
        os.kill(pid, signal.SIGKILL)           # the nanny restarts it; its tasks rerun
        thread.join(timeout=240)
        assert not thread.is_alive()
    rows = deterministic(result["path"])
    assert rows == reference
    assert len({(r["case"], r["trial"]) for r in rows}) == len(rows)


def test_bad_sweep_files_name_the_problem(tmp_path):
    path = write(tmp_path)
    text = path.read_text()
    for bad, message in [(text + 'colour = "red"\n', "colour: unknown key"),
                         (text.replace('"uniform", ', '"bogus", '), "unknown sampler 'bogus'"),
                         (text.replace('scenes = ["checker-front"]\nintegrands = ["disk", "edge"]\n', ""),
                          "scenes or integrands must name"),
                         (text.replace("trials = 3", "trials = 1"), "trials must be an integer >= 2")]:
        path.write_text(bad)
        with pytest.raises(ValueError, match=message):
            load_sweep(path)


def test_a_sweeps_samplers_are_spelled_as_in_every_study(tmp_path):
    """A sweep reads a sampler as convergence and coverage read it (analysis.cases): on a
    scene NAME+joint keeps strategy joint whatever `strategies` lists, and a case two
    spellings name runs once; on an integrand NAME+pad pairs 2D groups at random."""
    scenes, integrands = tmp_path / "scenes.toml", tmp_path / "integrands.toml"
    scenes.write_text('scenes = ["checker-front"]\nsamplers = ["jittered", "jittered+joint", '
                      '"nrooks+identity"]\nstrategies = ["shuffled", "identity", "joint"]\nspp = [4]\n')
    cases = [(c.case.sampler, c.case.strategy) for c in load_sweep(scenes).cases]
    assert cases == [("jittered", "shuffled"), ("jittered", "identity"), ("jittered", "joint"),
                     ("nrooks", "identity")]
    integrands.write_text('integrands = ["defocus-edge"]\nsamplers = ["jittered", "jittered+pad"]\n'
                          'spp = [16]\ntrials = 4\noutput = "i.csv"\n')
    sweep = load_sweep(integrands)
    assert [(c.case.strategy, c.case.count) for c in sweep.cases] == [("joint", 16), ("shuffled", 16)]
    run_sweep(sweep, workers=1)
    rows = read_table(tmp_path / "i.csv")
    assert [r["strategy"] for r in rows] == ["joint"] * 4 + ["shuffled"] * 4
    assert {r["sampler"] for r in rows} == {"jittered"}
    assert [r["mean_error"] for r in rows[:4]] != [r["mean_error"] for r in rows[4:]]
    for text, message in [(scenes.read_text().replace('"jittered+joint"', '"jittered+pad"'),
                           r"\+pad is for integrands"),
                          (integrands.read_text().replace("+pad", "+identity"),
                           r"\+identity is for scenes")]:
        scenes.write_text(text)
        with pytest.raises(ValueError, match=message):
            load_sweep(scenes)


def test_cli_local_run_and_usage_errors(tmp_path):
    path = write(tmp_path)
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "sweep", str(path)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "12 cases x 3 trials" in out.stderr
    with open(tmp_path / "out.csv", newline="") as handle:
        assert len(list(csv.DictReader(handle))) == 36
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "sweep", str(path),
                          "--scheduler", "tcp://127.0.0.1:1"], capture_output=True, text=True)
    assert out.returncode == 2 and "--scheduler needs --executor dask" in out.stderr


def test_an_over_large_scene_is_refused_before_any_work_as_table_refuses_it(tmp_path):
    """Issue 36: the scene `samplab table` refuses had died in a sweep's worker (a
    43-line RemoteTraceback of a MemoryError); now one line, exit 2, nothing written."""
    scene = (ROOT / "raytrace" / "scenes" / "rect-defocus.toml").read_text()
    (tmp_path / "big.toml").write_text(scene.replace("resolution = [48, 32]",
                                                     "resolution = [1000000, 1000000]"))
    path = tmp_path / "sweep.toml"
    path.write_text('scenes = ["big.toml"]\nsamplers = ["uniform"]\nspp = [1]\noutput = "o.csv"\n')
    for command in (["table", "--scene", "big.toml", "--samplers", "uniform", "--spp", "1"],
                    ["sweep", "sweep.toml"]):
        out = subprocess.run([sys.executable, "-m", "analysis.cli", *command],
                             capture_output=True, text=True, cwd=tmp_path, timeout=120)
        assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr
        assert "needs about" in out.stderr and "GiB are available" in out.stderr, out.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.toml", "sweep.toml"]


def test_the_example_sweep_is_the_docs_and_loads_in_an_empty_folder(tmp_path):
    """Issue 36: the tour ran `samplab sweep my-sweep.toml`, a file nothing made."""
    import re

    out = subprocess.run([sys.executable, "-m", "analysis.cli", "sweep", "--example"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0 and out.stderr == ""
    docs = (ROOT / "docs" / "sweeps.md").read_text()
    assert re.findall(r"```toml\n(.*?)```", docs, re.S)[0] == out.stdout
    (tmp_path / "my-sweep.toml").write_text(out.stdout)
    sweep = load_sweep(tmp_path / "my-sweep.toml")           # every target built in
    assert len(sweep.cases) == 2 * 3 * 2 * 3 + 2 * 3 * 3 and sweep.trials == 8
    for args, message in [(["sweep"], "name a sweep FILE (samplab sweep --example prints one"),
                          (["sweep", "--example", "x.toml"], "--example prints an example")]:
        out = subprocess.run([sys.executable, "-m", "analysis.cli", *args], capture_output=True,
                             text=True, cwd=tmp_path)
        assert out.returncode == 2 and message in out.stderr and out.stdout == "", out.stderr


def test_an_interrupted_sweep_says_how_to_resume(tmp_path, monkeypatch, capsys):
    """It said "no output file was written" while the finished cases' parts were kept."""
    import analysis.studies.sweep as sweep_module
    from analysis.cli import main

    path = write(tmp_path, output=str(tmp_path / "out.csv"))

    def interrupted(sweep, **options):
        parts = tmp_path / "out.csv.parts"
        parts.mkdir()
        for index in range(5):
            (parts / f"case-{index:06d}.csv").write_text("case\n")
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep_module, "run_sweep", interrupted)
    assert main(["sweep", str(path)]) == 130
    message = capsys.readouterr().err.strip()
    assert len(message.splitlines()) == 1
    assert "5 of 12 cases are kept" in message and "--resume" in message
