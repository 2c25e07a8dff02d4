"""samplab periodogram and samplab discrepancy, run as a user runs them."""

import json

import numpy as np
from samplab_runner import samplab as run


def test_periodogram_writes_png_and_data(tmp_path):
    png, npz = tmp_path / "p.png", tmp_path / "p.npz"
    out = run("periodogram", "jittered", "--n", "64", "--trials", "8", "--k-max", "12",
              "-o", str(png), "--data", str(npz))
    assert out.returncode == 0, out.stderr
    with np.load(npz) as data:                   # an NpzFile holds its file open
        assert data["periodogram"].shape == (25, 25) and data["periodogram"][12, 12] == 64
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.npz", "p.png"]


def test_periodogram_of_pixel_against_lens_dimension(tmp_path):
    out = run("periodogram", "grid4d", "--n", "16", "--trials", "4", "--dims", "0,2",
              "-o", str(tmp_path / "p.png"))
    assert out.returncode == 0, out.stderr


def test_periodogram_bad_input_writes_nothing(tmp_path):
    for args, message in [(["bogus", "--n", "16"], "unknown sampler"),
                          (["uniform", "--n", "0"], "-n must be an integer >= 1"),
                          (["nqueens", "--n", "16", "--dims", "0,2"], "dim must be one of 2"),
                          (["uniform", "--n", "16", "--dims", "0"], "--dims 0: a projection takes two different")]:
        out = run("periodogram", *args, "-o", str(tmp_path / "p.png"))
        assert out.returncode == 2 and message in out.stderr, out.stderr
    assert list(tmp_path.iterdir()) == []


def test_discrepancy_json():
    out = run("discrepancy", "sobol", "--n", "64", "--trials", "4", "--format", "json")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["trials"] == 4 and result["discrepancy"]["star"]["mean"] > 0
