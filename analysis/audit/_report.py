"""The audit as a report card a person reads in one screen (markdown) or as JSON."""

from __future__ import annotations

from .._io import dumps
from ._checks import CHECKS, short as _short


def _mark(holds):
    return {True: "holds", False: "**FAILS**", None: "n/a"}[holds]


def to_json(report):
    return dumps(report, indent=1) + "\n"


def to_markdown(report):
    count = report["replicates"]
    lines = [f"# Audit of `{report['sampler']}`: {count} replicate{'s' if count != 1 else ''} of "
             f"{report['n']} points in {report['dim']} dimension{'s' if report['dim'] != 1 else ''}", ""]
    claims = report["claims"]
    if claims:
        failed = [c["claim"] for c in claims if c["holds"] is False]
        lines += ["**" + ("every claim holds" if not failed else
                          f"{len(failed)} claim(s) fail: {', '.join(failed)}") + "**", "",
                  "| claim | expected | measured | verdict |", "|---|---|---|---|"]
        for c in claims:
            lines.append(f"| {c['claim']} | {c['expected']} | {_short(c['measured'])} | {_mark(c['holds'])} |")
        lines.append("")
    lines += ["| check | result |", "|---|---|"]
    for check in CHECKS:
        lines += check.rows(report)
    lines.append("")
    return "\n".join(lines)
