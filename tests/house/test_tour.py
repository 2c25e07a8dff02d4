"""The README's tour and the tutorial run as written (issue 25): read from the files
themselves, so they cannot drift; each in order, in one folder that starts empty, so
every file a line reads comes from an earlier line and the installed package (issue
36: a wheel user has no docs/scenes or raytrace/scenes to copy). Their times are
`benchmarks/tour.py`'s to print, not this test's."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location(
    "tour", Path(__file__).resolve().parents[2] / "benchmarks" / "tour.py")
tour = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tour)

COMMANDS = tour.tour_commands()


def test_the_tour_is_read_from_the_docs():
    sources = {source for source, _ in COMMANDS}
    assert sources == {"README.md", "docs/tutorial.md"}
    assert len(COMMANDS) >= 30
    assert any("samplab table" in c for _, c in COMMANDS if _ == "docs/tutorial.md")
    # nothing read from the repository: the files named are made by the lines themselves
    assert not [c for _, c in COMMANDS if "docs/" in c or "raytrace/" in c or c.startswith("cp ")]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("tour")               # empty: nothing copied in


# one folder, the commands in their order (a later one reads what an earlier one wrote):
# make test's --dist loadgroup keeps the group on one worker
@pytest.mark.slow
@pytest.mark.xdist_group("tour")
@pytest.mark.parametrize("source, command", COMMANDS, ids=[c for _, c in COMMANDS])
def test_each_command_runs_as_written(folder, source, command):
    done, _ = tour.run(command, folder)
    assert done.returncode == 0, f"{source}: {command}\n{done.stderr[-1500:]}"
    assert "Traceback" not in done.stderr
