"""The Examples sections of the docstrings run and print what they say."""

import doctest
import importlib
import pkgutil

import pytest

import analysis
import samplers

MODULES = [m.name for pkg in (samplers, analysis)
           for m in pkgutil.iter_modules(pkg.__path__, pkg.__name__ + ".")
           if not m.name.endswith(".cli")]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
