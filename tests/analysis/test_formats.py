"""UTK and PSA files round-trip every bit; samplab analyse reads them."""

import json

import numpy as np
import pytest

import samplers
from analysis.formats import read_points, to_psa, to_utk
from samplab_runner import samplab


def test_utk_round_trip_with_several_realisations(tmp_path):
    patterns = samplers.nrooks(20, 3, rng=1, batch=3)
    path = tmp_path / "p.txt"
    path.write_text(to_utk(patterns))
    assert np.array_equal(read_points(path), patterns)
    assert path.read_text().count("\n#\n") == 2


def test_psa_round_trip_and_header_check(tmp_path):
    p = samplers.sobol_owen(64, rng=2)
    path = tmp_path / "p.psa"
    path.write_text(to_psa(p))
    assert path.read_text().splitlines()[0] == "64"
    assert np.array_equal(read_points(path)[0], p)
    path.write_text("65\n" + to_psa(p).split("\n", 1)[1])
    with pytest.raises(ValueError, match="header says 65 points"):
        read_points(path)
    with pytest.raises(ValueError, match="one 2D pattern"):
        to_psa(samplers.uniform(4, 3))


@pytest.mark.slow
def test_analyse_cli_on_each_format(tmp_path):
    for fmt, name in (("utk", "a.txt"), ("psa", "a.psa"), ("npy", "a.npy")):
        out = samplab("samples", "jittered", "--n", "64", "--seed", "3", "--format", fmt,
                      "-o", tmp_path / name)
        assert out.returncode == 0, out.stderr
        out = samplab("analyse", tmp_path / name, "--format", "json")
        assert out.returncode == 0, out.stderr
        metrics = json.loads(out.stdout)
        assert metrics["n"] == 64 and 0 < metrics["star"] < 0.2
    out = samplab("analyse", tmp_path / "missing.txt")
    assert out.returncode == 2 and "no such point file" in out.stderr


def test_analyse_reports_psa_spectral_metrics_of_a_grid(tmp_path):
    m = 16
    cells = np.stack(np.meshgrid(np.arange(m), np.arange(m)), -1).reshape(-1, 2)
    (tmp_path / "grid.psa").write_text(to_psa((cells + 0.5) / m))
    out = samplab("analyse", str(tmp_path / "grid.psa"),
                          "--format", "json")
    assert out.returncode == 0, out.stderr
    metrics = json.loads(out.stdout)
    assert metrics["effective_nyquist"] == 1.0 and metrics["oscillation"] > 10
    assert metrics["k_max"] == 96 and metrics["oscillation_window_complete"] == 1
