"""The documentation's code runs as written."""

import re
from pathlib import Path

import pytest

import samplers

DOCS = Path(__file__).parents[2] / "docs"


@pytest.mark.slow
def test_tutorial_sampler_snippet_runs(capsys):
    code = re.findall(r"```python\n(.*?)```", (DOCS / "tutorial.md").read_text(), re.S)
    assert code
    try:
        exec(compile(code[0], "tutorial.md", "exec"), {})
        # its compiled form rebuilds its samples: both engines render the same image
        import numpy as np
        from raytrace import render
        a = render("rect-defocus", "rotated-grid", 16, rng=1, engine="numba")
        b = render("rect-defocus", "rotated-grid", 16, rng=1, engine="numpy")
        assert np.max(np.abs(a - b)) <= 1e-12
    finally:
        if "rotated-grid" in samplers.names():
            samplers.unregister("rotated-grid")
    assert "| rotated-grid | 16 | shuffled |" in capsys.readouterr().out


def test_tutorial_compiled_pattern_snippet_runs_at_parity():
    """The tutorial's plugin with a compiled pattern: its checks pass, and it renders
    from the streams on both engines, every window the same pixels as the whole."""
    import numpy as np
    from raytrace import render
    from raytrace.engine.plan import stream_plan

    code = re.findall(r"```python\n(.*?)```", (DOCS / "tutorial.md").read_text(), re.S)
    exec(compile(code[1], "tutorial.md", "exec"), {})
    assert stream_plan(samplers.info("shifted-grid"), "shuffled", (2, 2), 16) is not None
    whole = render("rect-defocus", "shifted-grid", 16, rng=1, engine="numpy")
    assert np.array_equal(whole, render("rect-defocus", "shifted-grid", 16, rng=1, engine="numba"))
    window = render("rect-defocus", "shifted-grid", 16, rng=1, engine="numba", region=(5, 3, 30, 20))
    assert np.array_equal(window, whole[3:20, 5:30])


def test_readme_links_every_doc_page():
    readme = (DOCS.parent / "README.md").read_text()
    for page in DOCS.glob("*.md"):
        assert f"docs/{page.name}" in readme, page.name


def test_readme_and_sampler_docs_list_every_registered_sampler():
    readme = (DOCS.parent / "README.md").read_text()
    guide = (DOCS / "samplers.md").read_text()
    for name in samplers.names():
        assert f"| `{name}` |" in readme, name
        assert f"`{name}`" in guide, name


def test_the_grid_examples_in_the_sampler_docs_are_what_grid4d_uses():
    """docs/samplers.md once said 24 gives 4x3x2x1; balanced_factors gives 3x2x2x2."""
    guide = (DOCS / "samplers.md").read_text()
    claims = re.findall(r"(\d+) gives `(\d+(?:x\d+){3})`", guide)
    assert len(claims) >= 3
    for n, grid in claims:
        assert "x".join(map(str, samplers.balanced_factors(int(n), 4))) == grid, n


def test_the_analysis_pages_result_snippet_prints_its_table(capsys):
    code = re.findall(r"```python\n(.*?)```", (DOCS / "analysis.md").read_text(), re.S)
    snippet = next(c for c in code if "render(table_report" in c)
    exec(compile(snippet, "analysis.md", "exec"), {})
    lines = capsys.readouterr().out.splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("sampler"))
    assert lines[header].split()[:3] == ["sampler", "spp", "strategy"]
    assert [line.split()[0] for line in lines[header + 1:header + 3]] == ["uniform", "jittered"]
