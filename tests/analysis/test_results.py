"""One result model and one renderer (`analysis.results`): every command that prints a
table takes ``--format text|markdown|json|csv``, and what it prints parses as that."""

import contextlib
import csv
import io
import json
import math

import numpy as np
import pytest

from analysis.cli import _build_parser, main
from analysis.defaults import FORMATS
from analysis.results import Column, Report, render, table

REPORT = Report((table([Column("name"), Column("value", "v", ".3f"), Column("raw", shown=False),
                        Column("ratio", "x", ".1f", csv=False)],
                       [{"name": "a", "value": 1.23456, "raw": 7, "ratio": 2.0},
                        {"name": "bb", "value": math.nan, "raw": None, "ratio": None}],
                       title="A title", notes=("A note.",)),),
                heading="Heading")


def strict_json(text):
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")
    return json.loads(text, parse_constant=refuse)


def test_markdown_shows_the_formatted_cells_and_dashes_for_missing_values():
    assert render(REPORT, "markdown") == (
        "# Heading\n\nA title\n\n| name | v | x |\n|---|---|---|\n| a | 1.235 | 2.0 |\n"
        "| bb | - | - |\n\nA note.\n")


def test_text_aligns_the_columns():
    lines = render(REPORT, "text").splitlines()
    assert lines[:5] == ["Heading", "", "A title", "name  v      x", "a     1.235  2.0"]
    assert lines[5] == "bb    -      -"


def test_csv_writes_the_raw_values_of_the_csv_columns_and_json_the_rows_strictly():
    rows = list(csv.DictReader(io.StringIO(render(REPORT, "csv"))))
    assert rows == [{"name": "a", "value": "1.23456", "raw": "7"},
                    {"name": "bb", "value": "", "raw": ""}]
    assert strict_json(render(REPORT, "json"))[1] == {"name": "bb", "value": None, "raw": None,
                                                      "ratio": None}


def test_several_tables_make_one_csv_with_a_table_column():
    two = Report((table(["a"], [{"a": 1}], title="first"), table(["b"], [{"b": 2}], title="second")))
    rows = list(csv.DictReader(io.StringIO(render(two, "csv"))))
    assert rows == [{"table": "first", "a": "1", "b": ""}, {"table": "second", "a": "", "b": "2"}]


def test_an_unknown_format_is_refused_by_name():
    with pytest.raises(ValueError, match="format must be one of text, markdown, json, csv, got 'xml'"):
        render(REPORT, "xml")


def _commands():
    parser = _build_parser()
    return next(a for a in parser._actions if a.dest == "command").choices


# --format means something else here: a point file's format, a figure's
OTHER_FORMATS = {"samples", "figures"}


def test_every_command_with_a_format_offers_every_format():
    with_format = {}
    for name, sub in _commands().items():
        for action in sub._actions:
            if action.dest == "format":
                with_format[name] = tuple(action.choices)
    assert {n for n, c in with_format.items() if c != FORMATS} == OTHER_FORMATS
    assert set(with_format) - OTHER_FORMATS == set(TABLE_COMMANDS)


TABLE_COMMANDS = {
    "samplers": [], "scenes": [], "integrands": [],
    "discrepancy": ["jittered", "--n", "16", "--trials", "2"],
    "analyse": ["{points}", "--k-max", "8"],
    "audit": ["jittered", "--n", "16", "--trials", "4", "--no-slopes"],
    "stability": ["--quick", "--only", "nqueens-no-solution"],
    "explain": ["--samplers", "uniform,jittered", "-n", "16", "--trials", "8", "--k-max", "4"],
    "error-spectrum": ["--scene", "checker-front", "--samplers", "uniform", "--spp", "1",
                       "--trials", "2", "--resolution", "8x8"],
    "table": ["--scene", "checker-front", "--samplers", "uniform,jittered", "--spp", "1",
              "--trials", "2", "--resolution", "8x8"],
    "demo": ["--integrand", "disk", "--trials", "8", "--n", "16"],
    "coverage": ["--only", "integrand", "--samplers", "uniform", "--per-interval", "2",
                 "--intervals", "8", "-n", "16", "-o", "{figure}"],
    "sweep": ["{sweep}"],
}

SWEEP = """name = "t"
seed = 5
trials = 2
output = "{output}"
integrands = ["disk"]
samplers = ["uniform", "jittered"]
spp = [4]
"""


@pytest.mark.slow
@pytest.mark.parametrize("command", sorted(TABLE_COMMANDS))
def test_every_table_command_prints_each_format(command, tmp_path, capsys):
    np.save(tmp_path / "p.npy", np.random.default_rng(0).random((16, 2)))
    outputs = {}
    for fmt in FORMATS:
        sweep = tmp_path / f"sweep-{fmt}.toml"
        sweep.write_text(SWEEP.format(output=tmp_path / f"out-{fmt}.csv"))
        args = [a.format(points=tmp_path / "p.npy", figure=tmp_path / f"c-{fmt}.png", sweep=sweep)
                for a in TABLE_COMMANDS[command]]
        with contextlib.redirect_stderr(io.StringIO()):
            assert main([command, *args, "--format", fmt]) == 0
        outputs[fmt] = capsys.readouterr().out
    strict_json(outputs["json"])
    assert list(csv.DictReader(io.StringIO(outputs["csv"])))
    assert "|---|" in outputs["markdown"] and "|---|" not in outputs["text"]
    assert outputs["text"].strip()
