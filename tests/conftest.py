import os

from hypothesis import settings

# Deterministic property tests: CI and developers see the same examples.
settings.register_profile("samplab", deadline=None, derandomize=True, max_examples=25)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "samplab"))


import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def _registry_as_it_was():
    """Each test leaves the sampler registry as it found it: a plugin a test loads by
    ``file.py:function`` registers itself under that name, and a later test that walks
    every registered sampler (the stability report's n = 1 check) must not meet it."""
    from samplers import _registry

    before = dict(_registry._REGISTRY)
    yield
    if _registry._REGISTRY != before:
        _registry._REGISTRY.clear()
        _registry._REGISTRY.update(before)
