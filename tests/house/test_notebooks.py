"""The lecture notebooks run top to bottom (small sizes) and are stored without outputs."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).parents[2] / "notebooks").glob("*.ipynb"))
URL = re.compile(r"https?://[^\s\"'\\)<>]+")
# the URLs Panel's notebook loader fetches scripts, style sheets and modules from
LOADER = re.compile(r"(?:js_urls|css_urls|js_modules)\s*=\s*\[([^\]]*)\]")


def fetched_urls(book):
    """The network addresses the outputs of ``book`` load from: in the loader's lists,
    and anywhere in an HTML output (its embedded page names its style sheets) but in a
    ``//`` comment line. The inlined bundles' own code names URLs of features the page
    never asks for (MathJax, an icon font), so the JavaScript is read in the lists only."""
    found = set()
    for cell in book.cells:
        for out in cell.get("outputs", []):
            for kind, data in out.get("data", {}).items():
                text = data if isinstance(data, str) else json.dumps(data)
                if kind == "text/html":
                    code = [line for line in text.splitlines() if not line.strip().startswith("//")]
                    found |= set(URL.findall("\n".join(code)))
                else:
                    for listed in LOADER.findall(text):
                        found |= set(URL.findall(listed))
    return found


def test_fetched_urls_finds_what_a_cdn_page_loads():
    """The scan of the explorer notebook's outputs, on what pn.extension() wrote there."""
    import nbformat

    cell = nbformat.v4.new_code_cell("")
    cell.outputs = [nbformat.v4.new_output("display_data", {
        "application/javascript": 'const js_urls = ["https://cdn.bokeh.org/bokeh/b.js"];\n'
                                  'const css_urls = [];\nt.src="https://cdn.jsdelivr.net/m.js"',
        "text/html": '<script>\n  // see: https://jupyterlab.readthedocs.io/x\n'
                     '{"attributes":{"url":"https://cdn.holoviz.org/panel/default.css"}}</script>'})]
    book = nbformat.v4.new_notebook(cells=[cell])
    assert fetched_urls(book) == {"https://cdn.bokeh.org/bokeh/b.js",
                                  "https://cdn.holoviz.org/panel/default.css"}


def test_there_are_six_lecture_notebooks():
    assert [p.stem for p in NOTEBOOKS] == ["01-camera", "02-stratification",
                                            "03-pixel-and-lens", "04-speed-vs-accuracy",
                                            "05-explain", "06-explore"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_without_outputs(path):
    cells = json.loads(path.read_text())["cells"]
    assert all(not c.get("outputs") and not c.get("execution_count")
               for c in cells if c["cell_type"] == "code")


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_runs_top_to_bottom(path, monkeypatch):
    import nbformat
    from nbclient import NotebookClient

    monkeypatch.setenv("SAMPLAB_NOTEBOOK_QUICK", "1")
    book = nbformat.read(path, as_version=4)
    NotebookClient(book, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    assert any(c.get("outputs") for c in book.cells if c.cell_type == "code")
    # every cell that draws shows its picture (a forced Agg backend showed none)
    drawing = [c for c in book.cells if c.cell_type == "code"
               and any(w in c.source for w in ("plt.", "imshow", "display(Image"))]
    assert drawing
    for cell in drawing:
        kinds = {kind for out in cell.outputs for kind in out.get("data", {})}
        assert kinds & {"image/png", "image/gif"}, cell.source[:80]
    if path.stem == "06-explore":                         # the page itself, as Panel shows it
        kinds = {kind for out in book.cells[1].outputs for kind in out.get("data", {})}
        assert any("holoviews" in kind or kind == "text/html" for kind in kinds), kinds
        # offline (issue 36): Bokeh and Panel inline, not from cdn.bokeh.org / cdn.holoviz.org
        assert fetched_urls(book) == set(), sorted(fetched_urls(book))[:5]
    if path.stem == "03-pixel-and-lens":
        kinds = {kind for c in book.cells for out in c.get("outputs", []) for kind in out.get("data", {})}
        assert "image/gif" in kinds                       # the focus sweep itself


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_tables_end_in_a_conclusion(path):
    """A printed table or list of numbers is followed by a sentence that says what it
    shows (computed from the numbers, so it stays true)."""
    cells = json.loads(path.read_text())["cells"]
    for cell in cells:
        text = "".join(cell["source"])
        if cell["cell_type"] == "code" and ("to_markdown" in text or "discrepancy of" in text):
            assert any(w in text for w in ("wins", "beats", "Lowest")), text[:80]
