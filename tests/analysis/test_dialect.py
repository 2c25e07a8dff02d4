"""One dialect across every command (issue 25): an idea has one spelling, one type, one
help text and, where it is not the command's own choice, one default.

Measured before: samplers positional, ``--sampler`` or ``--samplers``; samples per pixel
``--spp`` or ``--n``; repetitions ``--trials`` or ``--replicates``; strategy a choice,
a comma list or a suffix; ``--seed`` fresh entropy in one command and 0 elsewhere;
``--resolution``, ``--workers`` and ``--progress`` on a few commands only.
"""

from __future__ import annotations

import argparse

import pytest

from analysis.cli import _build_parser
from analysis.cli._options import DEFAULT_SCENE, HELP, STRATEGY_HELP
from samplab_runner import samplab

# an idea: its one spelling; a command whose default is its own is listed in OWN_DEFAULTS
IDEAS = {"samplers": "--samplers", "spp": "--spp", "n": "--n", "trials": "--trials",
         "seed": "--seed", "strategy": "--strategy", "scene": "--scene",
         "resolution": "--resolution", "workers": "--workers", "progress": "--progress",
         "format": "--format"}
OWN_DEFAULTS = {"samplers", "spp", "n", "trials", "format"}
SCENE_COMMANDS = {"render", "reference", "table", "pareto", "variance", "error-spectrum",
                  "convergence"}
RENDERING = SCENE_COMMANDS - {"reference"}
DRAWING = {"samples", "periodogram", "discrepancy", "audit", "explain", "render", "table",
           "pareto", "variance", "error-spectrum", "convergence", "demo"}
LONG = {"explain", "demo", "stability", "convergence", "audit", "error-spectrum", "reference", "analyse",
        "table", "pareto", "variance", "figures", "sweep"}


def commands():
    parser = _build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def visible(parser):
    return [a for a in parser._actions if a.help != argparse.SUPPRESS and "-h" not in a.option_strings]


def test_each_idea_has_one_spelling_type_help_and_default():
    seen = {}
    for name, parser in commands().items():
        for action in visible(parser):
            if action.dest not in IDEAS:
                continue
            spelling = (max((s for s in action.option_strings if not s.startswith("--no-")), key=len)
                        if action.option_strings else None)
            if action.dest == "samplers":
                assert spelling == "--samplers", (name, action.option_strings)
            else:
                assert spelling == IDEAS[action.dest], (name, action.dest, action.option_strings)
            key = (action.type, action.help if action.dest != "format" else None)
            if action.dest not in OWN_DEFAULTS:
                key += (action.default,)
            seen.setdefault(action.dest, {}).setdefault(key, []).append(name)
    for idea, variants in seen.items():
        assert len(variants) == 1, f"{idea} is declared {len(variants)} ways: {variants}"


def test_every_help_text_comes_from_the_vocabulary():
    for name, parser in commands().items():
        for action in visible(parser):
            # convergence's --scene has no default; samples lists its formats' properties
            if action.dest in HELP and action.dest not in ("scene", "format"):
                assert action.help == HELP[action.dest], (name, action.dest)


def test_the_vocabulary_names_what_the_library_owns():
    import raytrace
    from analysis.table import DEFAULT_SCENE as library_scene

    assert DEFAULT_SCENE == library_scene
    from analysis.cli._options import FIGURE_SUFFIXES
    from analysis.figures.style import FIGURE_FORMATS

    assert FIGURE_SUFFIXES == tuple(f".{f}" for f in FIGURE_FORMATS)
    for strategy in raytrace.STRATEGIES:
        assert f"{strategy}:" in STRATEGY_HELP
    import re

    named = [w for w in re.findall(r"(\w+):", STRATEGY_HELP) if w != "default"]
    assert named == list(raytrace.STRATEGIES)


@pytest.mark.parametrize("group, option", [(SCENE_COMMANDS, "--spp"), (DRAWING, "--seed"),
                                           (RENDERING, "--resolution"), (RENDERING, "--workers"),
                                           (LONG, "--progress"), (SCENE_COMMANDS, "--scene")])
def test_every_command_of_a_kind_has_the_option(group, option):
    table = commands()
    missing = [name for name in sorted(group)
               if option not in {s for a in visible(table[name]) for s in a.option_strings}
               and not (name == "reference" and option == "--spp")]
    assert missing == []


def test_one_default_scene_and_seed_zero_everywhere():
    for name, parser in commands().items():
        for action in visible(parser):
            if action.dest == "scene":
                assert action.default == DEFAULT_SCENE, name
            if action.dest == "seed":
                assert action.default == 0, name


def test_samples_with_the_default_seed_are_the_same_bytes_twice():
    first, second = samplab("samples", "jittered", "-n", "8"), samplab("samples", "jittered", "--n", "8")
    assert first.returncode == 0 and first.stdout == second.stdout != ""


@pytest.mark.slow
@pytest.mark.parametrize("old, new", [
    (["render", "--scene", "checker-front", "--resolution", "8x6", "--sampler", "uniform", "-o", "{tmp}/a.npy"],
     ["render", "--scene", "checker-front", "--resolution", "8x6", "--samplers", "uniform", "-o", "{tmp}/b.npy"]),
    (["audit", "jittered", "-n", "16", "--replicates", "4", "--no-slopes", "--format", "json"],
     ["audit", "jittered", "-n", "16", "--trials", "4", "--no-slopes", "--format", "json"]),
    (["convergence", "--scene", "checker-front", "--resolution", "8x6", "--samplers", "uniform",
      "--n", "1,2,4", "--trials", "2", "-o", "{tmp}/a.png", "--data", "{tmp}/a.json"],
     ["convergence", "--scene", "checker-front", "--resolution", "8x6", "--samplers", "uniform",
      "--spp", "1,2,4", "--trials", "2", "-o", "{tmp}/b.png", "--data", "{tmp}/b.json"]),
])
def test_old_spellings_still_work_with_one_deprecation_line(tmp_path, old, new):
    was = samplab(*[a.format(tmp=tmp_path) for a in old])
    now = samplab(*[a.format(tmp=tmp_path) for a in new])
    assert was.returncode == 0 == now.returncode, was.stderr + now.stderr
    assert was.stdout == now.stdout
    said = [line for line in now.stderr.splitlines() if not line.startswith("samplab: wrote ")]
    lines = [line for line in was.stderr.splitlines() if not line.startswith("samplab: wrote ")]
    assert len(lines) == 1 and "deprecated" in lines[0] and said == []
    outputs = sorted(tmp_path.iterdir())
    if outputs and outputs[0].suffix == ".npy":
        assert (tmp_path / "a.npy").read_bytes() == (tmp_path / "b.npy").read_bytes()


@pytest.mark.slow
def test_the_suffix_form_of_a_strategy_is_still_read(tmp_path):
    base = ["convergence", "--scene", "checker-front", "--resolution", "8x6", "--spp", "1,2,4",
            "--trials", "2", "-o", str(tmp_path / "c.png")]
    suffix = samplab(*base, "--samplers", "jittered+identity")
    option = samplab(*base, "--samplers", "jittered", "--strategy", "identity")
    assert suffix.returncode == 0 == option.returncode, suffix.stderr + option.stderr
    assert suffix.stdout.split()[1:] == option.stdout.split()[1:]      # the same curve


def test_samplab_alone_prints_usage_and_the_commands_with_exit_2():
    out = samplab()
    assert out.returncode == 2 and "usage: samplab" in out.stderr
    for name in commands():
        assert name in out.stderr


@pytest.mark.slow
def test_a_small_render_is_scaled_for_a_slide(tmp_path):
    """A 48 x 32 `render -o id.png` was a thumbnail."""
    from skimage import io

    base = ["render", "--scene", "checker-front", "--resolution", "48x32", "--spp", "1"]
    assert samplab(*base, "-o", str(tmp_path / "big.png")).returncode == 0
    assert samplab(*base, "--scale", "1", "-o", str(tmp_path / "one.png")).returncode == 0
    assert samplab(*base, "-o", str(tmp_path / "raw.npy")).returncode == 0
    big, one = io.imread(tmp_path / "big.png"), io.imread(tmp_path / "one.png")
    assert one.shape[:2] == (32, 48) and big.shape[1] >= 384 and big.shape[1] % 48 == 0
    scale = big.shape[1] // 48
    assert (big[::scale, ::scale] == one).all()              # nearest neighbour, nothing else
