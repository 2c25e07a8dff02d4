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


# The longest units of work first, then the other slow tests, then the rest (each group in
# collection order). pytest-xdist hands a worker the next unit in collection order and
# queues two ahead, so the two set-up-command tests (130 and 86 s), collected late, both
# landed on one worker, which ran on for 80 s after the other had finished.
LONGEST_FIRST = ("tests/house/test_setup_commands.py", "tests/house/test_tour.py",
                 "tests/house/test_wheel.py", "tests/house/test_browser.py",
                 "tests/house/test_notebooks.py")


def pytest_collection_modifyitems(config, items):
    def rank(item):
        path = item.nodeid.split("::", 1)[0]
        if path in LONGEST_FIRST:
            return LONGEST_FIRST.index(path)
        return len(LONGEST_FIRST) + (item.get_closest_marker("slow") is None)

    items.sort(key=rank)
