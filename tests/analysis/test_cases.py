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
    got = parse_sampler(name + suffix, strategy)
    assert got == (name, SUFFIXES[suffix] if suffix else strategy)
    assert got[1] in raytrace.STRATEGIES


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


def test_a_padded_integrand_spec_draws_the_stratified_groups():
    draw = sampler_for("jittered+pad", 4)
    rng = np.random.SeedSequence(3)
    expected = samplers.stratified_groups(16, (2, 2), sampler="jittered",
                                          rng=np.random.default_rng(rng), batch=2)
    assert np.array_equal(draw(16, np.random.default_rng(rng), 2), expected)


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
