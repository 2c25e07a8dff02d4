"""The audit as a report card a person reads in one screen: a `Report` (markdown by
default, or text, JSON, csv through `analysis.results.render`)."""

from __future__ import annotations

from ..results import Column, Report, render, table
from ._checks import CHECKS, short as _short


def _mark(holds):
    return {True: "holds", False: "**FAILS**", None: "n/a"}[holds]


def audit_report(report):
    """The report card of `audit_points` / `audit_sampler`'s ``report`` as a `Report`:
    the claims (if any were checked) and every check's result."""
    count = report["replicates"]
    heading = (f"Audit of `{report['sampler']}`: {count} replicate{'s' if count != 1 else ''} "
               f"of {report['n']} points in {report['dim']} dimension"
               f"{'s' if report['dim'] != 1 else ''}")
    tables = []
    claims = report["claims"]
    if claims:
        failed = [c["claim"] for c in claims if c["holds"] is False]
        verdict = ("**every claim holds**" if not failed else
                   f"**{len(failed)} claim(s) fail: {', '.join(failed)}**")
        rows = [{**c, "measured_text": _short(c["measured"]), "verdict": _mark(c["holds"])}
                for c in claims]
        tables.append(table([Column("claim"), Column("expected"),
                             Column("measured_text", "measured", csv=False),
                             Column("measured", shown=False), Column("verdict", csv=False),
                             Column("holds", shown=False)], rows, title=verdict))
    checks = [{"check": label, "result": result} for check in CHECKS
              for label, result in check.rows(report)]
    tables.append(table([Column("check"), Column("result")], checks))
    return Report(tuple(tables), data=report, heading=heading)


def to_json(report):
    return render(audit_report(report), "json")


def to_markdown(report):
    return render(audit_report(report), "markdown")
