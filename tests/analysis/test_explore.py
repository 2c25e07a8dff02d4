"""The explorer: its numbers are the library's, and the page works in a real browser."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from explore_driver import ROOT, table_json


@pytest.mark.slow
def test_a_side_is_the_rows_samplab_table_prints():
    from analysis.explore import compute_side, row_cells, scene_at, what_changed
    from analysis.timing import TIMED_KEYS as timed

    scene = scene_at("rect-defocus", 32)
    a = compute_side(scene, "uniform", 4, "shuffled", 3, 4)
    b = compute_side(scene, "multijitter", 4, "shuffled", 3, 4)
    expected = table_json("rect-defocus", 32, "multijitter", 4, 4, 3)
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


@pytest.mark.slow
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


@pytest.mark.parametrize("box, typed, message", [
    ("spp", "0", "spp must be an integer >= 1, got 0"),
    ("spp", "-4", "spp must be an integer >= 1, got -4"),
    ("spp", "abc", "spp must be an integer >= 1, got 'abc'"),
    ("spp", "", "spp must be an integer >= 1, got ''"),
    ("trials", "1", "trials must be an integer >= 2, got 1"),
    ("trials", "100000", "trials must be at most 64 on the page, got 100000"),
    ("seed", "-1", "seed must be an integer >= 0, got -1")])
def test_out_of_range_input_is_one_line_before_any_work(box, typed, message):
    """Issue 36: the page had kept 0, -4, abc, 1, 100000 and -1 in the boxes and its old
    results marked done; the compute layer now refuses each in one line."""
    from analysis.explore._compute import check_request

    request = {"scene": "checker-tilted", "left": "uniform", "right": "jittered",
               "spp": "16", "strategy": "shuffled", "seed": "0", "resolution": 64, "trials": "8"}
    assert check_request(request) == {**request, "spp": 16, "seed": 0, "trials": 8}
    assert check_request({**request, "spp": " 64 ", "seed": 3})["spp"] == 64
    with pytest.raises(ValueError, match=f"^{message}"):
        check_request({**request, box: typed})


def test_the_tables_checks_apply_on_the_page_before_any_work():
    from analysis.explore import scene_at
    from analysis.explore._compute import check_sides, request_notes

    scene = scene_at("checker-tilted", 64)
    assert check_sides(scene, ("uniform", " jittered"), 16, "shuffled", 8, 0) == ["uniform", "jittered"]
    # samplab table's memory check, in its words: 10**9 spp's rays in flight do not fit
    with pytest.raises(ValueError, match=r"the table \(1 case x 8 trials, spp up to 1000000000.*GiB"):
        check_sides(scene, ("uniform", "jittered"), 10**9, "shuffled", 8, 0)
    with pytest.raises(ValueError, match="sampler 'oa' cannot make 8 samples per pixel"):
        check_sides(scene, ("uniform", "oa"), 8, "shuffled", 8, 0)
    assert request_notes(scene, ["uniform", "jittered"], 16, 8) == []
    assert request_notes(scene, ["poisson", "uniform"], 16, 8) == [
        "poisson draws its points one at a time (serial): expect tens of seconds"]
    assert request_notes(scene, ["uniform", "jittered"], 100000, 8) == [
        "4.4e+09 rays: this takes a while; any change stops it"]   # 64 x 43 x 100000 x 8 x 2


def test_a_newer_request_stops_an_absurd_one_inside_its_first_render(monkeypatch):
    """Issue 36: the older request stopped only between trials (seconds each at 100000
    spp); now before each render chunk and each periodogram chunk. Counted, not timed:
    the newer request arrives as the first full-size render starts, and that render
    must not finish."""
    import raytrace
    from analysis.explore import compute_side, scene_at
    from analysis.explore._compute import periodogram_patterns
    from analysis.spectrum import mean_periodogram
    from analysis.table import Cancelled

    scene = scene_at("checker-tilted", 32)
    compute_side(scene, "jittered", 4, "shuffled", 0, 2)          # the kernels and reference
    real, newer, renders = raytrace.render, [False], {"started": 0, "finished": 0}

    def render(target, *args, **kwargs):
        full = target.camera.resolution == scene.camera.resolution
        if full:
            renders["started"] += 1
            newer[0] = True                      # the newer request comes in now
        image = real(target, *args, **kwargs)
        renders["finished"] += full
        return image

    monkeypatch.setattr(raytrace, "render", render)
    with pytest.raises(Cancelled):
        compute_side(scene, "jittered", 100000, "shuffled", 0, 8, cancelled=lambda: newer[0])
    assert renders == {"started": 1, "finished": 0}
    # the periodogram asks too (64 patterns of 100000 points took 21 s), and keeps to
    # 2**16 points past 1024 spp
    calls = []

    def checkpoint():
        calls.append(1)
        if len(calls) > 2:
            raise Cancelled("newer")
    with pytest.raises(Cancelled):
        mean_periodogram("jittered", 100000, 4, 16, rng=0, checkpoint=checkpoint)
    assert len(calls) == 3
    assert [periodogram_patterns(s) for s in (16, 1024, 4096, 100000)] == [64, 64, 16, 1]


@pytest.mark.slow
@pytest.mark.parametrize("width", [32, 64, 128, 256])
def test_the_render_is_drawn_with_a_screen_pixel_per_image_pixel_or_more(width):
    """At 256 px wide the render and error panels had stayed 190 screen pixels wide,
    downsampling the image the page is for (issue 36)."""
    pytest.importorskip("bokeh")
    from analysis.explore import compute_side, scene_at
    from analysis.explore._page import SIZE, Column

    scene = scene_at("checker-tilted", width)
    side = compute_side(scene, "jittered", 1, "shuffled", 0, 2)
    column = Column("A")
    column.show(side)
    rows, columns = side.render.shape
    for fig in (column.render, column.error):
        assert fig.frame_width >= max(columns, SIZE)
        assert fig.frame_height >= rows
        assert abs(fig.frame_height / fig.frame_width - rows / columns) < 0.01
