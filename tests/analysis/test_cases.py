"""One case vocabulary (`analysis.cases`): a sampler spec's suffixes are read in one
place for every study, and a strategy is checked in one place (`raytrace.check_strategy`)."""

import ast
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, strategies as st

import raytrace
import samplers
from analysis.cases import SUFFIXES, Case, parse_sampler
from analysis.convergence import sampler_for

ROOT = Path(__file__).resolve().parents[2]
NAMES = [n for n in samplers.names() if ":" not in n]


@given(st.sampled_from(NAMES), st.sampled_from(["", "+joint", "+identity"]),
       st.sampled_from(raytrace.STRATEGIES))
def test_on_a_scene_a_suffix_names_the_strategy_and_a_bare_name_takes_the_given_one(name, suffix,
                                                                                     strategy):
    # what the suffixes mean, as docs/analysis.md says it (not the module's own table)
    expected = {"": strategy, "+joint": "joint", "+identity": "identity"}[suffix]
    assert parse_sampler(name + suffix, strategy) == (name, expected)


@given(st.sampled_from(NAMES), st.sampled_from(["", "+pad", "+joint"]))
def test_on_an_integrand_a_bare_name_is_joint_and_pad_is_shuffled(name, suffix):
    expected = {"": "joint", "+pad": "shuffled", "+joint": "joint"}[suffix]
    assert parse_sampler(name + suffix, target="integrand") == (name, expected)


@pytest.mark.parametrize("spec, target, words", [
    ("jittered+pad", "scene", "+pad is for integrands"),
    ("jittered+identity", "integrand", "+identity is for scenes"),
    ("jitterd", "scene", "jitterd"),
    ("jitterd+joint", "integrand", "jitterd"),
])
def test_what_a_target_cannot_take_is_refused_by_name(spec, target, words):
    with pytest.raises(ValueError, match=re.escape(words)):
        parse_sampler(spec, target=target)


def test_a_strategy_is_refused_with_the_option_the_value_and_the_valid_names():
    with pytest.raises(ValueError, match=r"--strategy must be one of shuffled, joint, identity, "
                                         r"got 'diagonal'; see"):
        raytrace.check_strategy("diagonal", "--strategy", hint="; see")
    with pytest.raises(ValueError, match="strategy must be one of"):
        parse_sampler("jittered", "diagonal")
    assert raytrace.check_strategy("joint") == "joint"


def _one_per_cell(points, cells):
    ix = np.floor(points * cells).astype(int)
    return len({tuple(c) for c in ix}) == len(points)


@given(st.integers(0, 2**32 - 1))
def test_a_padded_integrand_spec_stratifies_each_2d_group_alone(seed):
    """jittered+pad in 4D: each 2D pair one point per cell of the 4 x 4 grid (jittered
    alone in 2D), which jittered drawn jointly in 4D (a 2 x 2 x 2 x 2 grid) is not."""
    padded = sampler_for("jittered+pad", 4)(16, np.random.default_rng(seed), 1)[0]
    joint = sampler_for("jittered", 4)(16, np.random.default_rng(seed), 1)[0]
    assert _one_per_cell(padded[:, :2], 4) and _one_per_cell(padded[:, 2:], 4)
    assert _one_per_cell(joint, 2) and not _one_per_cell(joint[:, :2], 4)


def test_a_case_unpacks_as_the_tuple_it_replaced():
    name, count, strategy = Case("jittered", 16)
    assert (name, count, strategy) == ("jittered", 16, "shuffled")


def _code(package):
    for path in sorted((ROOT / package).rglob("*.py")):
        yield path, ast.parse(path.read_text())


def test_strategies_are_checked_and_suffixes_read_in_one_place_each():
    """No ``x in STRATEGIES`` test outside raytrace.vocabulary, and no '+pad' / '+joint'
    / '+identity' string outside analysis.cases (help and docstrings aside)."""
    compared, suffixed = [], []
    for package in ("samplers", "raytrace", "analysis"):
        for path, tree in _code(package):
            name = path.relative_to(ROOT).as_posix()
            docstrings = {id(n.body[0].value) for n in ast.walk(tree)
                          if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef)) and n.body
                          and isinstance(n.body[0], ast.Expr)}
            for node in ast.walk(tree):
                if isinstance(node, ast.Compare) and any(isinstance(op, (ast.In, ast.NotIn))
                                                         for op in node.ops):
                    text = ast.unparse(node.comparators[-1])
                    if text.endswith("STRATEGIES") and name != "raytrace/vocabulary.py":
                        compared.append(f"{name}:{node.lineno}")
                if isinstance(node, ast.Constant) and node.value in SUFFIXES and \
                        id(node) not in docstrings and name != "analysis/cases.py":
                    suffixed.append(f"{name}:{node.lineno}")
    assert not compared, compared
    assert not suffixed, suffixed
