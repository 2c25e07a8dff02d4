"""One model of what a command prints, and one way to print it in every format.

A `Report` is a heading, one or more `Table`\\ s of rows of one kind (dicts keyed by the
tables' `Column`\\ s) and closing notes, beside ``data``: the whole result, which
``json`` prints as it is (strict JSON: NaN and infinities as null). `render` writes a
report as ``text`` (aligned columns), ``markdown`` (pipe tables), ``json`` or ``csv``
(the rows' raw values, unformatted; several tables become one with a ``table`` column).
The module loads no numpy, so the command line imports it before it parses.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from typing import Callable

from ._io import dumps

FORMATS = ("text", "markdown", "json", "csv")


@dataclass(frozen=True)
class Column:
    """A row key, its header, and how text and markdown show its value: a format spec
    (``".5f"``) or a callable; None (or NaN) shows as ``-``. ``shown=False`` keeps a
    column in csv only; ``csv=False`` in text and markdown only (a derived ratio)."""

    key: str
    header: str | None = None
    format: str | Callable | None = None
    shown: bool = True
    csv: bool = True

    def cell(self, row):
        value = row.get(self.key)
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return "-"
        if callable(self.format):
            return self.format(value)
        return format(value, self.format) if self.format else str(value)


@dataclass(frozen=True)
class Table:
    columns: tuple
    rows: tuple
    title: str = ""
    notes: tuple = ()
    #: the csv's columns and their order, where they differ from the shown ones
    csv_keys: tuple = ()
    #: text shows the headers above the rows (a listing of names, one a line, does not)
    header: bool = True

    def shown(self):
        return [c for c in self.columns if c.shown]


@dataclass(frozen=True)
class Report:
    tables: tuple
    data: object = None
    heading: str = ""
    notes: tuple = ()


def table(columns, rows, title="", notes=(), csv_keys=(), header=True):
    """A `Table`; a column given as a string is ``Column(key)``, as a tuple ``Column(*it)``."""
    cols = tuple(c if isinstance(c, Column) else Column(c) if isinstance(c, str) else Column(*c)
                 for c in columns)
    return Table(cols, tuple(rows), title, tuple(notes), tuple(csv_keys), header)


def render(report, format="markdown"):
    """``report`` as text in ``format`` (one of `FORMATS`), ending in a newline."""
    if format not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {format!r}")
    return _WRITERS[format](report)


def _json(report):
    data = report.data if report.data is not None else (
        [dict(r) for r in report.tables[0].rows] if len(report.tables) == 1 else
        {t.title or str(i): [dict(r) for r in t.rows] for i, t in enumerate(report.tables)})
    return dumps(data, indent=1) + "\n"


def _raw(value):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    return value


def _csv(report):
    out = io.StringIO()
    several = len(report.tables) > 1
    keys = [] if not several else ["table"]
    for t in report.tables:
        keys += [k for k in _csv_keys(t) if k not in keys]
    writer = csv.DictWriter(out, fieldnames=keys, lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    for i, t in enumerate(report.tables):
        for row in t.rows:
            cells = {k: _raw(row.get(k)) for k in _csv_keys(t)}
            if several:
                cells["table"] = t.title or str(i)
            writer.writerow(cells)
    return out.getvalue()


def _csv_keys(t):
    return list(t.csv_keys) or [c.key for c in t.columns if c.csv]


def _markdown(report):
    parts = [f"# {report.heading}"] if report.heading else []
    for t in report.tables:
        cols = t.shown()
        lines = [t.title, ""] if t.title else []
        lines += ["| " + " | ".join(c.header or c.key for c in cols) + " |",
                  "|" + "---|" * len(cols)]
        lines += ["| " + " | ".join(c.cell(row) for c in cols) + " |" for row in t.rows]
        parts.append("\n".join(lines + [n for note in t.notes for n in ("", note)]))
    parts += list(report.notes)
    return "\n\n".join(parts) + "\n"


def _text(report):
    parts = [report.heading] if report.heading else []
    for t in report.tables:
        cols = t.shown()
        grid = [[c.cell(row) for c in cols] for row in t.rows]
        if t.header:
            grid.insert(0, [c.header or c.key for c in cols])
        widths = [max((len(line[i]) for line in grid), default=0) for i in range(len(cols))]
        lines = [t.title] if t.title else []
        lines += ["  ".join(cell.ljust(w) for cell, w in zip(line, widths)).rstrip() for line in grid]
        parts.append("\n".join(lines + [n for note in t.notes for n in ("", note)]))
    parts += list(report.notes)
    return "\n\n".join(parts) + "\n"


_WRITERS = {"text": _text, "markdown": _markdown, "json": _json, "csv": _csv}
