"""samplab figures --quick writes every lecture figure and the index."""

import subprocess
import sys

import pytest

from analysis.figures import FIGURES
from samplab_runner import samplab


@pytest.mark.slow
def test_quick_figures_and_index(tmp_path):
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "figures", "-o", str(tmp_path),
                          "--quick", "--no-progress"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    for name in FIGURES:
        assert (tmp_path / f"{name}.png").read_bytes()[:4] == b"\x89PNG", name
    index = (tmp_path / "index.md").read_text()
    from analysis.figures import COMMANDS

    for name in FIGURES:
        expected = f"samplab {name} " if name in COMMANDS else f"--only {name} --quick"
        assert expected in index, name
    # the standalone commands of the index reproduce their figures, run as written
    import re
    import shlex

    commands = re.findall(r"`(samplab (?!figures)[^`]*)`", index)
    assert len(commands) == len(COMMANDS)
    again = tmp_path / "again"
    again.mkdir()
    for command in commands:
        args = shlex.split(command)[1:]
        ran = samplab(*args, cwd=again)
        assert ran.returncode == 0, (command, ran.stderr[-500:])
        output = args[args.index("-o") + 1]
        assert (tmp_path / "again" / output).read_bytes()[:4] == b"\x89PNG", command


@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["svg", "pdf"])
def test_figures_for_slides_and_papers(tmp_path, fmt):
    """PNG only before; matplotlib writes SVG and PDF by the suffix."""
    import xml.etree.ElementTree as ET

    out = subprocess.run([sys.executable, "-m", "analysis.cli", "figures", "-o", str(tmp_path),
                          "--quick", "--only", "gallery", "--format", fmt, "--samplers",
                          "jittered,oa", "-n", "16"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    data = (tmp_path / f"gallery.{fmt}").read_bytes()
    if fmt == "svg":
        assert ET.fromstring(data).tag.endswith("svg")
    else:
        assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
        assert data.count(b"/Type /Page\n") + data.count(b"/Type /Page ") + data.count(b"/Type /Page>") >= 1
    index = (tmp_path / "index.md").read_text()
    assert f"gallery.{fmt}" in index and "--samplers jittered,oa --n 16" in index
    chart = tmp_path / f"disk.{fmt}"
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "convergence", "--integrand", "disk",
                          "--samplers", "uniform", "-n", "16,64,256", "--trials", "4", "-o", str(chart)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert chart.read_bytes()[:5] in (b"<?xml", b"%PDF-")


def test_the_gallery_shows_every_per_pixel_sampler_by_default():
    """It showed 9 of 17 (no pmj02, oa, sobol-owen)."""
    import samplers
    from analysis.figures.lecture import gallery_samplers

    shown = gallery_samplers()
    assert {"pmj02", "oa", "oa-jittered", "sobol-owen", "grid4d"} <= set(shown)
    assert not any(samplers.info(n).screen for n in shown)
    assert len(shown) == len(samplers.names()) - sum(samplers.info(n).screen for n in samplers.names())


@pytest.mark.parametrize("name, n, dims, expect", [
    ("jittered", 16, (0, 1), (4, 4, False)), ("multijitter", 12, (0, 1), (4, 3, True)),
    ("grid4d", 16, (0, 2), (2, 2, False)), ("oa", 25, (0, 1), (5, 5, True)),
    ("pmj02", 32, (0, 1), (8, 4, True)), ("sobol", 32, (0, 1), (8, 4, True)),
    ("halton", 16, (0, 1), (1, 1, False)), ("uniform", 16, (0, 1), (1, 1, False)),
])
def test_the_strata_drawn_are_those_the_points_keep(name, n, dims, expect):
    """Strata come from the registered claims; each is checked on the points themselves:
    every cell of the drawn grid holds n / cells of them, every 1/n interval one."""
    import numpy as np
    import samplers
    from analysis.figures.strata import guaranteed_strata

    strata = guaranteed_strata(name, n, dims)
    assert (strata.columns, strata.rows, strata.latin) == expect
    for seed in range(5):
        p = samplers.get(name)(n, samplers.info(name).default_dim, rng=seed)[:, list(dims)]
        cells = np.floor(p[:, 0] * strata.columns) * strata.rows + np.floor(p[:, 1] * strata.rows)
        counts = np.bincount(cells.astype(int), minlength=strata.columns * strata.rows)
        assert np.all(counts == n // (strata.columns * strata.rows))
        if strata.latin:
            for d in (0, 1):
                assert sorted(np.floor(p[:, d] * n).astype(int)) == list(range(n))


def test_unknown_figure_is_a_one_line_error(tmp_path):
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "figures", "-o", str(tmp_path),
                          "--only", "nope"], capture_output=True, text=True)
    assert out.returncode == 2 and "unknown figure 'nope'" in out.stderr
