"""The process pool starts no more processes than there are tasks or cores (issue 36)."""

import multiprocessing
import os

import pytest

from analysis import _pool


def test_pool_size_is_the_tasks_or_the_cores_and_says_so_only_for_an_asked_count(capsys):
    cores = os.cpu_count() or 1
    assert _pool.pool_size(cores + 60, 1) == 1
    assert capsys.readouterr().err == (f"samplab: workers {cores + 60} capped at 1 (this "
                                       f"machine's {cores} cores, 1 tasks to run)\n")
    # 1000 workers for many tasks: the cores, not hundreds of processes sharing them
    assert _pool.pool_size(1000, 240) == min(cores, 240)
    assert f"workers 1000 capped at {min(cores, 240)}" in capsys.readouterr().err
    assert _pool.pool_size(cores, 1) == 1 and _pool.pool_size(1, 10) == 1
    assert _pool.pool_size(cores, 0) == 1             # a resumed sweep with nothing left
    assert _pool.pool_size(cores, 10 * cores) == cores
    assert capsys.readouterr().err == ""              # the default capped: no line


@pytest.fixture
def started(monkeypatch):
    """The process counts of the pools started while the test runs."""
    counts = []
    fork = multiprocessing.get_context("fork")

    class Context:
        def Pool(self, processes, **kwargs):
            counts.append(processes)
            return fork.Pool(processes, **kwargs)

    monkeypatch.setattr(_pool.multiprocessing, "get_context", lambda method: Context())
    return counts


def test_a_table_with_64_workers_for_2_trials_forks_2(started, capsys):
    from analysis.explore import scene_at
    from analysis.table import error_table

    result = error_table(scene_at("checker-front", 32), ["uniform"], [4], 2, workers=64,
                         progress=False)
    assert len(result["rows"]) == 1 and started == [min(2, os.cpu_count() or 1)]
    assert "workers 64 capped at" in capsys.readouterr().err


def test_a_sweep_with_64_workers_for_2_cases_forks_2(started, tmp_path, capsys):
    from analysis.studies.sweep import load_sweep, run_sweep

    path = tmp_path / "s.toml"
    path.write_text('integrands = ["disk"]\nsamplers = ["uniform", "jittered"]\nspp = [4]\n'
                    'trials = 2\noutput = "s.csv"\n')
    run_sweep(load_sweep(path), workers=64, progress=False)
    assert started == [min(2, os.cpu_count() or 1)]
    assert "workers 64 capped at" in capsys.readouterr().err
