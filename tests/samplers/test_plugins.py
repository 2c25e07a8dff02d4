"""Samplers from outside the registry: an installed package's entry point
(`samplab.samplers`), module:function and path/to/file.py:function, taken by every
command that takes a sampler name."""

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

PLUGIN = '''"""A plugin sampler package, as a user would install it."""
import numpy as np
import pytest


def shifted_grid(n, dim=2, *, rng=None, batch=None):
    """a regular grid under one random shift per pattern"""
    gen = np.random.default_rng(rng)
    count = batch or 1
    base = (np.arange(n)[:, None] * np.array([1.0, 0.618034][:dim] + [0.5] * max(0, dim - 2))) % 1.0
    points = (base[None] + gen.random((count, 1, dim))) % 1.0
    return points if batch else points[0]
'''


def _install(tmp_path):
    """A distribution on the path: its module and a dist-info with the entry point."""
    (tmp_path / "samplab_plugin_demo.py").write_text(PLUGIN)
    info = tmp_path / "samplab_plugin_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: samplab-plugin-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[samplab.samplers]\nplugin-grid = samplab_plugin_demo:shifted_grid\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    return env


def _samplab(env, *args, cwd=None):
    return subprocess.run([sys.executable, "-m", "analysis.cli", *args], capture_output=True,
                          text=True, env=env, cwd=cwd)


@pytest.mark.slow
def test_an_installed_entry_point_is_listed_audited_and_rendered(tmp_path):
    env = _install(tmp_path)
    listed = _samplab(env, "samplers")
    assert listed.returncode == 0, listed.stderr
    assert any(line.split()[0] == "plugin-grid" and "random shift" in line
               for line in listed.stdout.splitlines())
    audit = _samplab(env, "audit", "plugin-grid", "--n", "16", "--format", "json")
    assert audit.returncode == 0, audit.stderr
    report = json.loads(audit.stdout)
    assert report["randomization"] == "rotation" and report["replicates_independent"] is True
    out = tmp_path / "image.npy"
    render = _samplab(env, "render", "--scene", "checker-pinhole", "--samplers", "plugin-grid",
                      "--spp", "4", "--resolution", "16x12", "-o", str(out))
    assert render.returncode == 0, render.stderr
    assert np.load(out).shape == (12, 16)


@pytest.mark.slow
def test_module_and_file_functions_work_where_names_do(tmp_path):
    env = _install(tmp_path)
    path = tmp_path / "samplab_plugin_demo.py"
    for name in (f"{path}:shifted_grid", "samplab_plugin_demo:shifted_grid"):
        out = tmp_path / "t.json"
        table = _samplab(env, "table", "--scene", "rect-focus", "--samplers", f"uniform,{name}",
                         "--spp", "4", "--trials", "2", "--format", "json", "-o", str(out))
        assert table.returncode == 0, table.stderr
        rows = json.loads(out.read_text())["rows"]
        assert {row["sampler"] for row in rows} == {"uniform", name}


def test_a_missing_module_file_or_function_is_one_line_and_exit_2(tmp_path):
    env = _install(tmp_path)
    for name, words in [("nosuch_module_xyz:f", "cannot import module"),
                        (f"{tmp_path}/none.py:f", "no such file"),
                        ("samplab_plugin_demo:nothing", "no function 'nothing'")]:
        out = _samplab(env, "audit", name)
        assert out.returncode == 2 and words in out.stderr, out.stderr
        assert len(out.stderr.strip().splitlines()) == 1


# -- what a plugin returns is checked at the boundary (issue 36, item 2) --------------

BROKEN = '''"""Broken samplers, one way each."""
import numpy as np
import pytest


def _uniform(n, dim, rng, batch):
    return np.random.default_rng(rng).random((batch or 1, n, dim))


def _one(points, batch):
    return points if batch is not None else points[0]


def nan_points(n, dim=2, *, rng=None, batch=None):
    points = _uniform(n, dim, rng, batch)
    points[0, min(3, n - 1), dim - 1] = np.nan
    return _one(points, batch)


def doubled(n, dim=2, *, rng=None, batch=None):
    return _one(2 * _uniform(n, dim, rng, batch), batch)


def integers(n, dim=2, *, rng=None, batch=None):
    return _one(np.zeros((batch or 1, n, dim), dtype=np.int64), batch)


def one_more(n, dim=2, *, rng=None, batch=None):
    return _one(_uniform(n + 1, dim, rng, batch), batch)


def wrong_dim(n, dim=2, *, rng=None, batch=None):
    return _one(_uniform(n, dim + 1, rng, batch), batch)


def raising(n, dim=2, *, rng=None, batch=None):
    return {}["missing"]


def reshaped(n, dim=2, *, rng=None, batch=None):
    return _uniform(n, dim, rng, batch).reshape(n, 7)


def old_signature(n, dim=2, rng=None):
    return np.zeros((n, dim))
'''
# the refusal each broken sampler gets, wherever it is called from
REFUSALS = {"nan_points": r"returned nan at (pattern \d+, )?point \d+, coordinate 1; a sampler "
                          r"must return finite floats in \[0, 1\) of shape",
            "doubled": r"returned 1\.\d+ at (pattern \d+, )?point \d+, coordinate \d",
            "integers": r"returned int64 values; a sampler must return finite floats",
            "one_more": r"returned an array of shape \((\d+, )?17, 2\); .* of shape \((\d+, )?16, 2\)",
            "wrong_dim": r"returned an array of shape \((\d+, )?16, 3\); .* of shape \((\d+, )?16, 2\)",
            "raising": r"failed at .*broken\.py, line %d: KeyError: 'missing'"
                       % (BROKEN.splitlines().index('    return {}["missing"]') + 1),
            # a plugin's own ValueError (its bug or a count it refuses) names it and its line
            "reshaped": r"raised ValueError at .*broken\.py, line %d: cannot reshape array"
                        % (BROKEN.splitlines().index("    return _uniform(n, dim, rng, batch).reshape(n, 7)") + 1),
            # every consumer but `samples` passes batch=
            "old_signature": r"does not take the sampler call f\(n, dim=2, \*, rng=None, "
                             r"batch=None\): .*unexpected keyword argument 'batch'"}


def _broken(tmp_path):
    path = tmp_path / "broken.py"
    path.write_text(BROKEN)
    return path


def _one_line_refusal(capsys, argv, words):
    """``samplab argv`` exits 2 with one line on stderr matching ``words``."""
    from analysis.cli import main

    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert re.search(words, err), err
    return err


def test_a_plugin_returning_bad_points_is_refused_in_one_line_by_every_command(tmp_path, capsys):
    path = _broken(tmp_path)
    small = ["--resolution", "8x6", "--spp", "16", "--trials", "2"]
    for function, words in REFUSALS.items():
        name = f"{path}:{function}"
        words = re.escape(f"sampler '{name}' ") + f"({words})"
        commands = {
            "table": ["table", "--scene", "rect-focus", "--samplers", name, *small,
                      "--format", "json", "-o", str(tmp_path / "t.json")],
            "render": ["render", "--scene", "rect-defocus", "--samplers", name, "--spp", "16",
                       "--resolution", "8x6", "-o", str(tmp_path / "r.npy")],
            "convergence (scene)": ["convergence", "--scene", "rect-focus", "--samplers", name,
                                    *small, "-o", str(tmp_path / "c.png")],
            "convergence (integrand)": ["convergence", "--integrand", "disk", "--samplers", name,
                                        "-n", "16", "--trials", "2", "-o", str(tmp_path / "c.png")],
            "samples": ["samples", name, "-n", "16"],
        }
        if function == "old_signature":
            del commands["samples"]          # it takes samples' call, without batch=
        for command, argv in commands.items():
            _one_line_refusal(capsys, argv, words)
        assert not (tmp_path / "r.npy").exists() and not (tmp_path / "t.json").exists()


def test_a_plugin_that_does_not_load_is_one_line_naming_file_and_line(tmp_path, capsys):
    (tmp_path / "syntax.py").write_text("import numpy as np\n\n\ndef f(n, dim=2, *, rng=None, batch=None):\n"
                                        "    return np.zeros((n, dim)\n")
    (tmp_path / "boom.py").write_text("import numpy as np\nraise RuntimeError('no config file')\n")
    cases = {"syntax.py": r"syntax\.py, line 5 \(SyntaxError: ", "boom.py": r"boom\.py, line 2 "
             r"\(RuntimeError: no config file\)"}
    for file, words in cases.items():
        name = f"{tmp_path / file}:f"
        words = re.escape(f"sampler '{name}': ") + r".* does not load at .*" + words
        for argv in (["samples", name, "-n", "4"],
                     ["render", "--scene", "rect-focus", "--samplers", name, "--spp", "4",
                      "--resolution", "8x6", "-o", str(tmp_path / "r.npy")],
                     ["table", "--scene", "rect-focus", "--samplers", name, "--spp", "4",
                      "--trials", "2", "--resolution", "8x6"]):
            _one_line_refusal(capsys, argv, words)


def test_an_entry_point_that_does_not_load_names_its_file_and_line(tmp_path):
    env = _install(tmp_path)
    (tmp_path / "samplab_plugin_demo.py").write_text(PLUGIN + "\n1 / 0\n")
    out = _samplab(env, "samples", "plugin-grid", "-n", "4")
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert ("sampler 'plugin-grid': its entry point 'samplab_plugin_demo:shifted_grid' does not "
            "load at ") in out.stderr
    assert "samplab_plugin_demo.py, line 14 (ZeroDivisionError: division by zero)" in out.stderr


def test_the_library_refuses_a_plugins_bad_points_too(tmp_path):
    import samplers
    from raytrace import render

    path = _broken(tmp_path)
    for function, words in REFUSALS.items():
        name = f"{path}:{function}"
        entry = samplers.info(name)
        calls = [lambda: entry(16, 2, rng=0), lambda: entry(16, 2, rng=0, batch=3),
                 lambda: samplers.stratified_groups(16, (2, 2), sampler=name, rng=0),
                 lambda: render(_tiny("rect-defocus"), name, 16, rng=0, engine="numpy")]
        # a function without batch= takes the one call without it; the others are a TypeError
        kind = TypeError if function == "old_signature" else ValueError
        for call in calls[function == "old_signature":]:
            with pytest.raises(kind, match=re.escape(f"sampler '{name}' ") + words):
                call()
    # its own ValueError (a count it refuses) keeps its words behind its name and line, and
    # check_spp quotes it
    def picky(n, dim=2, *, rng=None, batch=None):
        if n != 4:
            raise ValueError(f"n must be 4 for sampler 'picky', got {n}")
        return np.full((batch or 1, n, dim), 0.5) if batch else np.full((n, dim), 0.5)

    entry = samplers.register("test-picky", picky, sizes=lambda n: n == 4)
    try:
        with pytest.raises(ValueError, match=r"^sampler 'test-picky' \(test_plugins:.*picky\) "
                                             r"raised ValueError at .*test_plugins\.py, line \d+: "
                                             r"n must be 4 for sampler 'picky', got 5$"):
            entry(5, 2)
        with pytest.raises(ValueError, match="spp=5 is not a sample count sampler 'test-picky' "
                                             "takes: n must be 4"):
            render(_tiny("rect-focus"), "test-picky", 5)
    finally:
        samplers.unregister("test-picky")

    def flat(n, dim=2, *, rng=None, batch=None):
        return np.full((n, 2), 0.5)

    # a bare callable is named with where it comes from
    with pytest.raises(ValueError, match=r"^sampler 'flat' \(test_plugins:.*flat\) returned an "
                                         r"array of shape \(4, 2\); .* of shape \(4, 3\)$"):
        samplers.resolve(flat)(4, 3)


def test_the_built_in_samplers_pass_the_check_unchanged():
    import samplers

    for name in ("uniform", "jittered", "sobol-owen", "grid4d"):
        entry = samplers.info(name)
        got = entry(16, 5, rng=3, batch=4)
        assert got.dtype == np.float64 and np.array_equal(got, entry.function(16, 5, rng=3, batch=4))
    with pytest.raises(TypeError, match="n must be an integer"):      # its validation, as it was
        samplers.info("jittered")(2.5)


def test_check_points_names_the_first_bad_value():
    from samplers import check_points

    points = np.full((2, 4, 3), 0.5)
    points[1, 2, 0], points[1, 3, 2] = np.inf, -0.25
    with pytest.raises(ValueError, match=r"^f gave inf at pattern 1, point 2, coordinate 0; a "
                                         r"sampler must return finite floats in \[0, 1\) of shape "
                                         r"\(2, 4, 3\)$"):
        check_points(points, (2, 4, 3), "f gave")
    assert check_points(np.float32([[0.5, -0.0]]), (1, None), "f").dtype == np.float64
    with pytest.raises(ValueError, match=r"f a str that is no array|f <U1 values"):
        check_points("x", (1, 2), "f")


def _tiny(name, resolution=(12, 8)):
    import dataclasses

    from raytrace import load_scene

    scene = load_scene(name)
    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=resolution))


# -- a plugin's compiled form is drawn from its own draws (issue 36, item 3) ----------

def _centres(draws, n, dim):
    """(u + cell) / grid on jittered's grid: the 'strata' rule, true of this build."""
    import samplers

    grid = samplers.balanced_factors(n, dim)
    cells = np.stack(np.unravel_index(np.arange(n), grid), axis=1)
    return np.minimum((draws + cells) / np.asarray(grid, dtype=np.float64), samplers.ONE_MINUS)


def cell_centres(n, dim=2, *, rng=None, batch=None):
    """Every point at the centre of its jittered cell: no randomness at all."""
    points = _centres(np.full((batch or 1, n, dim), 0.5), n, dim)
    return points if batch is not None else points[0]


def centres_drawing(n, dim=2, *, rng=None, batch=None):
    """Cell centres too, but it takes (and ignores) jittered's uniforms."""
    import samplers

    samplers.as_generator(rng).random((batch or 1, n, dim))
    return cell_centres(n, dim, batch=batch)


def _owen():
    import samplers

    return samplers.info("sobol-owen").compiled


def _fixed_seeds(gen, count, n, dim):
    return _owen().draw(np.random.default_rng(0), 1, n, dim)[0], np.zeros((count, dim), np.uint32)


def fixed_owen(n, dim=2, *, rng=None, batch=None):
    """Sobol scrambled by seed 0 in every pattern: no randomness at all."""
    points = _owen().build(_fixed_seeds(None, batch or 1, n, dim), n, dim)
    return points if batch is not None else points[0]


def fixed_owen_drawing(n, dim=2, *, rng=None, batch=None):
    """The same, but it takes (and ignores) sobol-owen's seeds."""
    _owen().draw(np.random.default_rng(rng), batch or 1, n, dim)
    return fixed_owen(n, dim, batch=batch)


def _forms():
    """Deterministic plugins with jittered's or sobol-owen's kind of form (uniforms;
    digits and seeds) and no pattern: ones that draw nothing, and ones that take the
    built-in's draws and ignore them."""
    import samplers

    def uniforms(gen, count, n, dim):
        return gen.random((count, n, dim))

    def ignoring(draws, n, dim):
        return _centres(np.full(draws.shape, 0.5), n, dim)

    def seeds_ignored(draws, n, dim):
        return _owen().build(_fixed_seeds(None, len(draws[1]), n, dim), n, dim)

    return {
        "test-centres": (cell_centres, samplers.CompiledForm(
            lambda gen, count, n, dim: np.full((count, n, dim), 0.5), _centres)),
        "test-centres-lying": (centres_drawing, samplers.CompiledForm(uniforms, ignoring)),
        "test-owen-fixed": (fixed_owen, samplers.CompiledForm(_fixed_seeds, _owen().build)),
        "test-owen-lying": (fixed_owen_drawing, samplers.CompiledForm(_owen().draw, seeds_ignored)),
    }


@pytest.fixture
def plugin_forms():
    import samplers

    forms = _forms()
    for name, (function, form) in forms.items():
        samplers.register(name, function, compiled=form)
    yield forms
    for name in forms:
        samplers.unregister(name)


@pytest.mark.parametrize("name, like", [("test-centres", "jittered"), ("test-centres-lying", "jittered"),
                                        ("test-owen-fixed", "sobol-owen"),
                                        ("test-owen-lying", "sobol-owen")])
def test_a_plugins_form_is_rendered_from_its_own_draws(plugin_forms, name, like):
    """Not from the renderer's Philox streams: a deterministic plugin renders one image
    for every seed, on both engines, and not the built-in sampler whose draws it takes."""
    from raytrace import render

    scene = _tiny("checker-pinhole")                 # the pixel group alone: no padding draws
    images = {(engine, seed): render(scene, name, 16, rng=seed, engine=engine)
              for engine in ("numpy", "numba") for seed in (0, 1)}
    for image in images.values():
        assert np.array_equal(image, images["numpy", 0])
    assert not np.allclose(images["numpy", 0], render(scene, like, 16, rng=0, engine="numpy"))
    # and the sampler's own points are what both engines traced
    assert np.array_equal(images["numpy", 0], render(scene, plugin_forms[name][0], 16, rng=5))


def test_check_form_passes_a_plugins_own_draws_and_builds(plugin_forms):
    """A form that draws what its sampler draws and builds what it returns passes,
    whether or not the build uses the draws (the sampler does the same)."""
    import samplers

    for name in plugin_forms:
        samplers.check_form(name)


@pytest.mark.parametrize("scene", ["rect-defocus", "motion"])
@pytest.mark.parametrize("source", ["jittered", "sobol-owen"])
def test_both_engines_agree_on_a_plugins_form_without_a_pattern(scene, source):
    """A plugin with jittered's (or sobol-owen's) form minus its pattern: drawn by its
    generator on both engines, padded lens and time included."""
    import dataclasses

    import samplers
    from raytrace import render

    form = dataclasses.replace(samplers.info(source).compiled, pattern=None)
    samplers.register("test-own-draws", samplers.get(source), compiled=form)
    try:
        samplers.check_form("test-own-draws", counts=(4, 16), dims=(1, 2))
        a = render(_tiny(scene), "test-own-draws", 16, rng=2, engine="numba")
        b = render(_tiny(scene), "test-own-draws", 16, rng=2, engine="numpy")
        assert np.max(np.abs(a - b)) <= 1e-12
        # other numbers than the streams', the same distribution: not the built-in's image
        assert not np.array_equal(b, render(_tiny(scene), source, 16, rng=2, engine="numpy"))
    finally:
        samplers.unregister("test-own-draws")


def test_what_a_plugins_form_builds_is_checked_where_the_kernels_trace_it():
    import samplers
    from raytrace import render

    def uniform(n, dim=2, *, rng=None, batch=None):
        points = samplers.as_generator(rng).random((batch or 1, n, dim))
        return points if batch is not None else points[0]

    form = samplers.CompiledForm(lambda gen, count, n, dim: gen.random((count, n, dim)),
                                 lambda draws, n, dim: 2 * draws)
    samplers.register("test-form-doubled", uniform, compiled=form)
    try:
        render(_tiny("rect-focus"), "test-form-doubled", 4, rng=0, engine="numpy")   # its function
        for strategy in ("shuffled", "joint"):
            with pytest.raises(ValueError, match=r"^the compiled form of sampler 'test-form-doubled' "
                                                 r"\(test_plugins:.*uniform\) built 1\.\d+ at "
                                                 r"pattern \d+, point \d+, coordinate \d"):
                render(_tiny("rect-focus"), "test-form-doubled", 4, rng=0, strategy=strategy,
                       engine="numba")
    finally:
        samplers.unregister("test-form-doubled")


def test_the_tutorials_refusal_is_what_samplab_prints(tmp_path, capsys, monkeypatch):
    """docs/tutorial.md shows a plugin's bad points refused: its file, run as shown."""
    import shlex
    from pathlib import Path

    from analysis.cli import main

    text = (Path(__file__).resolve().parents[2] / "docs" / "tutorial.md").read_text()
    plugin = next(code for code in re.findall(r"```python\n(.*?)```", text, re.S)
                  if "def diagonal" in code)
    (tmp_path / "my_sampler.py").write_text(plugin)
    monkeypatch.chdir(tmp_path)
    shown = re.findall(r"^\$ samplab (.*)\n(samplab: error: .*)$", text, re.M)
    assert len(shown) == 2
    for command, refusal in shown:
        capsys.readouterr()
        assert main(shlex.split(command)) == 2
        assert capsys.readouterr().err.strip() == refusal


def test_the_audit_still_reports_a_plugin_outside_the_cube(tmp_path):
    """The audit calls the function itself and says what it finds; its RMSE slopes,
    which go through the checked call, are left out rather than refused."""
    from analysis.audit import audit_sampler

    report = audit_sampler(f"{_broken(tmp_path)}:doubled", 16, replicates=8)
    assert report["in_unit_cube"] is False
