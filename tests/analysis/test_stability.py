"""Every row of the stability report is also a test: its measured outcome is pinned."""

import pytest

from analysis.studies.stability import CHECKS, stability_report, to_markdown

# What each failure mode measured on the seeded quick run (see `samplab stability`).
EXPECTED = {name: "yes" for name in CHECKS}
EXPECTED["nrooks-diagonal"] = "partly"        # N-rooks keeps part of its advantage
# 17x1x1x1 is degenerate but costs little on rect-defocus: 0.81 against 0.76 of uniform
EXPECTED["grid4d-not-fourth-power"] = "partly"


@pytest.mark.parametrize("name", list(CHECKS))
def test_failure_mode(name):
    (row,) = stability_report(quick=True, only=[name])
    assert row["held"] == EXPECTED[name], row
    assert set(row) == {"mode", "tried", "predicted", "measured", "held"}


def test_report_formats_and_rejects_unknown_checks():
    rows = stability_report(quick=True, only=["nqueens-no-solution", "grazing-rays"])
    text = to_markdown(rows)
    assert text.count("\n") == 4 and "| grazing-rays |" in text
    with pytest.raises(ValueError, match="unknown check 'nope'"):
        stability_report(only=["nope"])
