"""Bad input (issue 24): one line naming what the user typed, exit 2, before any work.

Each case failed before: ``analyse`` could not read the csv that ``samples`` writes,
a binary file gave a bare ``'utf-8' codec can't decode``, a pickled ``.npy`` gave
numpy's advice to unpickle it, ``audit binary.bin`` said "unknown sampler", points
outside [0, 1) were audited silently, huge sizes ended in a MemoryError or a
BrokenProcessPool traceback after minutes, duplicate sizes made duplicate rows, and
``error-spectrum --format json`` wrote NaN, which strict JSON parsers reject.
"""

from __future__ import annotations

import json
import pickle
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, strategies as st

import samplers
from analysis.formats import read_points, to_psa, to_utk
from samplab_runner import samplab


def refused(out, *words):
    assert out.returncode == 2, out.stdout[-500:] + out.stderr[-500:]
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    for word in words:
        assert word in lines[0], lines[0]
    assert "np.float64" not in lines[0] and "np.int64" not in lines[0]


def strict_json(text):
    """json.loads that rejects NaN and infinities, as RFC 8259 parsers do."""
    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")
    return json.loads(text, parse_constant=refuse)


@pytest.mark.slow
def test_analyse_and_audit_read_the_csv_that_samples_writes(tmp_path):
    path = tmp_path / "p.csv"
    assert samplab("samples", "jittered", "--n", "16", "--seed", "1", "-o", str(path)).returncode == 0
    out = samplab("analyse", str(path), "--format", "json")
    assert out.returncode == 0, out.stderr
    assert strict_json(out.stdout)["n"] == 16
    assert np.array_equal(read_points(path)[0], samplers.jittered(16, rng=1))
    out = samplab("audit", str(path), str(path), "--format", "json")
    assert out.returncode == 0, out.stderr
    strict_json(out.stdout)


@given(st.integers(1, 40), st.integers(1, 4), st.sampled_from(["csv", "csv-header", "utk", "psa", "npy"]),
       st.integers(0, 2**32 - 1))
def test_every_format_reads_back_every_bit(tmp_path_factory, n, dim, form, seed):
    if form == "psa":
        dim = 2
    points = samplers.uniform(n, dim, rng=seed)
    path = tmp_path_factory.mktemp("f") / f"p.{form.split('-')[0]}"
    if form == "npy":
        np.save(path, points)
    else:
        text = {"csv": "".join(",".join(map(repr, r)) + "\n" for r in points.tolist()),
                "utk": to_utk(points), "psa": to_psa(points) if dim == 2 else ""}[form.split("-")[0]]
        if form == "csv-header":
            text = ",".join(f"x{i}" for i in range(dim)) + "\n" + text
        path.write_text(text)
    assert np.array_equal(read_points(path)[0], points)


def test_a_misleading_suffix_is_read_by_content(tmp_path):
    points = samplers.sobol_owen(8, rng=3)
    for name, text in (("p.txt", "".join(f"{x!r},{y!r}\n" for x, y in points.tolist())),
                       ("p.dat", to_psa(points)), ("p.csv", to_utk(points))):
        (tmp_path / name).write_text(text)
        assert np.array_equal(read_points(tmp_path / name)[0], points), name
    np.save(tmp_path / "q.npy", points)
    (tmp_path / "q.npy").rename(tmp_path / "q.bin")
    assert np.array_equal(read_points(tmp_path / "q.bin")[0], points)


@pytest.mark.parametrize("write, command, words", [
    (lambda p: p.write_bytes(bytes(range(0xd0, 0x100)) * 3), "analyse", ["not a point file", "binary"]),
    (lambda p: p.write_bytes(bytes(range(0xd0, 0x100)) * 3), "audit", ["not a point file", "binary"]),
    (lambda p: p.write_bytes(b"0.1 0.2\x00\x00"), "analyse", ["binary"]),
    (lambda p: np.save(p, np.array([{"x": 1}], dtype=object), allow_pickle=True), "analyse",
     ["not a point array", "never unpickles"]),
    (lambda p: p.write_bytes(pickle.dumps([[0.1, 0.2]])), "analyse", ["binary"]),
    (lambda p: p.write_text("0.1,0.2\n0.5,1.0\n0.3,0.3\n1.5,0.1\n"), "analyse",
     ["2 points outside [0, 1)", "line 2: 0.5, 1.0"]),
    (lambda p: p.write_text("0.1 0.2\n-0.0 nan\n"), "audit", ["outside [0, 1) (or not finite)", "line 2"]),
    (lambda p: p.write_text("0.1,0.2\n0.3\n"), "audit", ["line 2", "1 values, the first row has 2"]),
    (lambda p: p.write_text("x,y\n"), "analyse", ["a csv header and no points"]),
    (lambda p: p.write_text("\n\n"), "analyse", ["empty point file"]),
    (lambda p: p.write_text("0.1,0.2\n0.3,zero\n"), "audit", ["line 2", "not a row of numbers"]),
])
def test_a_bad_point_file_is_named_in_one_line(tmp_path, write, command, words):
    write(tmp_path / "binary.bin")
    (saved,) = tmp_path.iterdir()                   # np.save adds .npy to the name
    refused(samplab(command, str(saved)), repr(str(saved)), *words)


@pytest.mark.slow
def test_audit_of_an_existing_file_reads_it_rather_than_looking_for_a_sampler(tmp_path):
    path = tmp_path / "points"                       # no suffix at all
    path.write_text("".join(f"{x!r} {y!r}\n" for x, y in samplers.jittered(16, rng=0).tolist()))
    out = samplab("audit", str(path), str(path), "--format", "json")
    assert out.returncode == 0, out.stderr
    refused(samplab("audit", str(tmp_path / "missing")), "unknown sampler")


def test_points_at_one_are_refused_in_npy_naming_the_realisation(tmp_path):
    points = samplers.uniform(8, 2, rng=0, batch=3)
    points[2, 5, 1] = 1.0
    np.save(tmp_path / "p.npy", points)
    with pytest.raises(ValueError, match=r"1 point outside \[0, 1\).*realisation 2, point 5: .*, 1.0"):
        read_points(tmp_path / "p.npy")


@pytest.mark.slow
@pytest.mark.parametrize("args, words", [
    (["samples", "uniform", "--n", "10000000000"], ["--n 10000000000", "GiB"]),
    (["samples", "uniform", "--n", "3000000000", "--format", "npy", "-o", "{tmp}/p.npy"], ["--n 3000000000"]),
    (["table", "--scene", "checker-front", "--samplers", "uniform", "--spp", "100000000"], ["the table", "GiB"]),
    (["render", "--scene", "checker-front", "--spp", "1000000000", "-o", "{tmp}/r.png"], ["spp = 1000000000"]),
    (["audit", "uniform", "--n", "1000000000"], ["--n 1000000000 x 32 patterns"]),
    (["discrepancy", "uniform", "--n", "1000000000", "--trials", "8"], ["GiB"]),
    (["periodogram", "uniform", "--n", "1000000000", "-o", "{tmp}/p.png"], ["GiB"]),
    (["periodogram", "jittered", "--n", "16", "--dims", "1,1", "-o", "{tmp}/p.png"],
     ["--dims 1,1", "two different dimensions"]),
    (["periodogram", "jittered", "--n", "16", "--dims", "0,1,2", "-o", "{tmp}/p.png"], ["--dims 0,1,2"]),
    (["table", "--scene", "checker-front", "--spp", "4,4"], ["--spp", "4,4 names 4 twice"]),
    (["table", "--scene", "checker-front", "--samplers", "uniform,jittered,uniform"], ["names uniform twice"]),
    (["table", "--scene", "checker-front", "--strategy", "joint,joint"], ["names joint twice"]),
    (["convergence", "--scene", "checker-front", "--samplers", "jittered+pad", "-o", "{tmp}/c.png"],
     ["+pad is for integrands", "'jittered'"]),
    # issue 36: a resolution too big was a numpy MemoryError traceback, or named --spp only
    (["error-spectrum", "--resolution", "100000x100000"], ["--resolution 100000x100000", "GiB"]),
    (["coverage", "--resolution", "100000x100000", "-o", "{tmp}/c.png"], ["--resolution 100000x100000"]),
    (["convergence", "--resolution", "100000x100000", "-o", "{tmp}/c.png"], ["--resolution 100000x100000"]),
    (["variance", "--resolution", "100000x100000", "-o", "{tmp}/v.png"], ["--resolution 100000x100000"]),
    (["table", "--resolution", "10000x10000"], ["lower --resolution (now 10000x10000)"]),
])
def test_sizes_and_contradictions_are_refused_before_work(tmp_path, args, words):
    args = [a.format(tmp=tmp_path) for a in args]
    out = samplab(*args)
    refused(out, *words)
    assert list(tmp_path.iterdir()) == []


def test_a_memory_guard_in_the_library_too():
    import raytrace

    with pytest.raises(ValueError, match="spp = 10000000000"):
        raytrace.render("checker-front", "uniform", 10**10)


def test_validation_messages_print_plain_numbers(tmp_path):
    scene = (tmp_path / "s.toml")
    builtin = (__import__("raytrace").scene.SCENE_DIR / "checker-front.toml").read_text()
    lines = [line if not line.startswith("film_window_mm") else "film_window_mm = [0.5, 0.0, 0.1, 1.0]"
             for line in builtin.splitlines()]
    assert lines != builtin.splitlines()
    scene.write_text("\n".join(lines) + "\n")
    refused(samplab("reference", "--scene", str(scene), "-o", str(tmp_path / "r.npy")),
            "[0.5, 0.0, 0.1, 1.0]")


@pytest.mark.slow
def test_every_json_output_is_strict_json(tmp_path):
    """error-spectrum wrote NaN in its first radial ring."""
    outputs = [
        ["error-spectrum", "--scene", "checker-front", "--samplers", "uniform",
         "--spp", "4", "--trials", "4", "--format", "json"],
        ["samples", "jittered", "--n", "4", "--format", "json"],
        ["discrepancy", "jittered", "--n", "16", "--trials", "2", "--format", "json"],
        ["table", "--scene", "checker-front", "--samplers", "uniform", "--spp", "1", "--trials", "2",
         "--format", "json"],
        ["audit", "jittered", "--n", "16", "--trials", "4", "--no-slopes", "--format", "json"],
        ["integrands"],
    ]
    for args in outputs:
        out = samplab(*args, cwd=tmp_path)
        assert out.returncode == 0, (args, out.stderr[-800:])
        if "--format" in args or args[0] == "samples":
            strict_json(out.stdout)
    ref = samplab("reference", "--scene", "checker-front", "-o", str(tmp_path / "r.npy"))
    strict_json(ref.stdout)


@pytest.mark.parametrize("content", [bytes(range(0xd0, 0x100)) * 3,
                                     "title = 'caf\u00e9'\n".encode("latin-1")])
def test_a_binary_or_latin1_scene_file_is_named(tmp_path, content):
    """Issue 36: a bare "'utf-8' codec can't decode byte 0xd0 in position 0" named neither."""
    path = tmp_path / "s.toml"
    path.write_bytes(content)
    refused(samplab("reference", "--scene", str(path), "-o", str(tmp_path / "r.npy")),
            repr(str(path)), "not a UTF-8 text file")
    assert [p.name for p in tmp_path.iterdir()] == ["s.toml"]


@pytest.mark.parametrize("command", [
    ["table", "--samplers", "uniform", "--trials", "2"],
    ["error-spectrum", "--samplers", "uniform", "--trials", "2", "--format", "json"],
])
def test_a_one_pixel_scene_gives_no_numpy_warning(command):
    """Issue 36: "RuntimeWarning: Mean of empty slice" (the error autocorrelation of one
    pixel, the low frequencies of a 1 x 1 spectrum)."""
    import os

    env = dict(os.environ, PYTHONWARNINGS="error::RuntimeWarning")
    out = subprocess.run([sys.executable, "-m", "analysis.cli", *command, "--scene", "checker-front",
                          "--resolution", "1x1"], capture_output=True, text=True, timeout=300, env=env)
    assert out.returncode == 0 and "Warning" not in out.stderr, out.stderr[-800:]
    if "--format" in command:
        assert strict_json(out.stdout)["samplers"]["uniform"]["low_frequency_power"] is None
