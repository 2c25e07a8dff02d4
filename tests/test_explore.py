"""The explorer: its numbers are the library's, and the page works in a real browser."""

import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from explore_driver import (ROOT, browser_page, change, row_cells, served, set_input, settled,
                            started)


def _table_json(scene, width, sampler, spp, trials, seed, strategy="shuffled"):
    """`samplab table --format json` for the case, at the explorer's resolution."""
    from analysis.explore import scene_at

    columns, rows = scene_at(scene, width).camera.resolution
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "table", "--scene", scene,
                          "--resolution", f"{columns}x{rows}", "--samplers", sampler, "--spp",
                          str(spp), "--trials", str(trials), "--seed", str(seed), "--strategy",
                          strategy, "--format", "json", "--workers", "1", "--no-progress"],
                         capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)["rows"][0]


def test_a_side_is_the_rows_samplab_table_prints():
    from analysis.explore import compute_side, row_cells, scene_at, what_changed
    from analysis.timing import TIMED_KEYS as timed

    scene = scene_at("rect-defocus", 32)
    a = compute_side(scene, "uniform", 4, "shuffled", 3, 4)
    b = compute_side(scene, "multijitter", 4, "shuffled", 3, 4)
    expected = _table_json("rect-defocus", 32, "multijitter", 4, 4, 3)
    for key, value in expected.items():               # the json keeps every printed column
        if key not in timed:
            assert b.row[key] == value or (value != value and b.row[key] != b.row[key]), key
    cells = row_cells(b.row, a.row)
    assert cells[3] == f"{expected['rmse']:.5f}" and cells[5] == f"{b.row['rmse'] / a.row['rmse']:.2f}"
    # timed as `samplab table` times it, on the engine the table names (issue 36)
    assert cells[-1] == b.row["engine"] == expected["engine"]
    # the error image is the render minus the reference; the pattern one pixel's samples
    assert b.error.shape == b.render.shape == scene.camera.resolution[::-1]
    assert b.pattern.shape == (4, 2) and np.all((b.pattern >= 0) & (b.pattern < 1))
    sentence = what_changed(a, b)
    winner = "multijitter" if b.row["rmse"] < a.row["rmse"] else "uniform"
    assert sentence.startswith(f"{winner} wins")
    ratio = max(a.row["rmse"], b.row["rmse"]) / min(a.row["rmse"], b.row["rmse"])
    assert f"{ratio:.2f}x lower" in sentence


def test_a_screen_sampler_is_drawn_joint_and_bad_input_is_one_line():
    from analysis.explore import compute_side, scene_at

    scene = scene_at("checker-tilted", 32)
    assert compute_side(scene, "zsobol", 4, "shuffled", 0, 2).strategy == "joint"
    for sampler, spp, message in [("bogus", 4, "unknown sampler 'bogus'"),
                                  ("oa", 8, "sampler 'oa' cannot make 8 samples per pixel")]:
        with pytest.raises(ValueError, match=message):
            compute_side(scene, sampler, spp, "shuffled", 0, 2)
    with pytest.raises(ValueError, match="resolution must be one of"):
        scene_at("checker-tilted", 50)


@pytest.mark.parametrize("args, message", [
    (["--samplers", "uniform"], "the explorer shows two samplers"),
    (["--samplers", "uniform,bogus"], "unknown sampler 'bogus'"),
    (["--samplers", "oa,uniform", "--spp", "8"], "spp=8 is not a sample count"),
    (["--scene", "nowhere.toml"], "nowhere.toml"),
    (["--width", "50"], "--width 50"),
    (["--port", "70000"], "--port 70000")])
def test_bad_command_lines_are_one_line_and_exit_2_before_serving(args, message):
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "explore", "--no-browser", *args],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 2 and message in out.stderr, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and out.stdout == ""


def _blank(png):
    import matplotlib.image

    pixels = matplotlib.image.imread(io.BytesIO(png))[..., :3]
    return float(pixels.std()) < 0.02


def test_the_page_in_chromium(tmp_path):
    """Loads the page in headless Chromium (Debian's), checks that every picture is drawn
    and the table shown, changes sampler and spp and reads the RMSE against the
    library's, feeds a bad scene file, an unknown sampler and an spp the sampler cannot
    take, and sees one-line messages while the server keeps serving."""
    with served("--samplers", "uniform,jittered", "--spp", "16", "--width", "64") as (url, process):
        with browser_page(url) as (page, requests):
            settled(page, 0)
            cells = row_cells(page, "jittered", 16)
            figures = page.locator(".bk-Figure")
            assert figures.count() == 8
            for i in range(8):
                assert not _blank(figures.nth(i).screenshot()), f"picture {i} is blank"
            page.screenshot(path=str(tmp_path / "explore.png"))
            assert not _blank((tmp_path / "explore.png").read_bytes())
            # every asset from this server: no CDN
            assert {u.split("/")[2] for u in requests if u.startswith("http")} == {url.split("/")[2]}
            expected = _table_json("checker-tilted", 64, "jittered", 16, 8, 0)
            assert cells[3] == f"{expected['rmse']:.5f}" and cells[4] == f"{expected['rmse_se']:.5f}"

            assert change(page, "right", "multijitter") is None
            cells = row_cells(page, "multijitter", 16)
            assert cells[3] == f"{_table_json('checker-tilted', 64, 'multijitter', 16, 8, 0)['rmse']:.5f}"
            assert change(page, "spp", 64) is None
            cells = row_cells(page, "multijitter", 64)
            assert cells[3] == f"{_table_json('checker-tilted', 64, 'multijitter', 64, 8, 0)['rmse']:.5f}"
            changed = page.locator(".samplab-changed").inner_text()
            assert "wins" in changed and "64 spp" in changed
            # a newer request replaces an older one still running (64 trials take seconds):
            # the page ends on the newer one's rows
            change(page, "trials", 64)
            first = started(page, set_input(page, "spp", 4))
            set_input(page, "spp", 9)
            settled(page, first)
            assert row_cells(page, "multijitter", 9) is not None
            assert row_cells(page, "multijitter", 4) is None
            assert change(page, "trials", 8) is None
            assert change(page, "spp", 64) is None

            bad = tmp_path / "bad.toml"
            bad.write_text("[camera\nresolution = ")
            for which, value, words, row in [
                    ("scene", str(bad), "bad.toml", None),
                    ("scene", "checker-tilted", None, ("uniform", 64)),
                    ("right", "bogus", "unknown sampler 'bogus'", None),
                    ("right", "oa", None, ("oa", 64)),
                    ("spp", 8, "sampler 'oa' cannot make 8 samples per pixel", None),
                    ("spp", 25, None, ("oa", 25))]:          # and the server still serves
                message = change(page, which, value)
                if row is not None:
                    assert message is None and row_cells(page, *row) is not None, message
                    continue
                assert message is not None and words in message, message
                assert "\n" not in message.strip(), message
            assert process.poll() is None
    assert "Traceback" not in process.stderr_text and "Error" not in process.stderr_text, \
        process.stderr_text


def test_without_panel_the_command_says_what_to_install(monkeypatch, capsys):
    from analysis.cli import main

    monkeypatch.setitem(sys.modules, "panel", None)          # import panel raises ImportError
    assert main(["explore", "--no-browser"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "samplab: error: samplab explore needs Panel: pip install 'samplab[explore]' (or make explore)"


def test_positive_error_is_red_as_in_every_figure():
    """One sign convention (issue 36): the page's error palette is the figures'
    `ERROR_CMAP` sampled from its negative end (blue) to its positive end (red)."""
    from matplotlib.colors import to_rgb

    from analysis.explore._page import Column
    from analysis.figures.style import ERROR_CMAP, error_palette

    palette = Column("A").error_mapper.palette
    low, high = to_rgb(palette[0]), to_rgb(palette[-1])
    assert low[2] > low[0] and high[0] > high[2], (palette[0], palette[-1])   # blue .. red
    assert list(palette) == error_palette(len(palette)) and ERROR_CMAP == "RdBu_r"
    notebooks = Path(ROOT, "notebooks").glob("*.ipynb")
    assert not [p.name for p in notebooks if 'cmap=\\"RdBu\\"' in p.read_text()]
