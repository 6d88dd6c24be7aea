import numpy as np
import pytest

from lem import load_scene


@pytest.fixture
def scene():
    """Scene from defaults with ``section.key=value`` overrides."""
    def make(*overrides):
        return load_scene(None, list(overrides))
    return make


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def pytest_collection_modifyitems(items):
    """The workflow end to end is slow: every test on the tiny workflow's results
    (tests/test_workflow.py ``tiny_run``) is marked so (``pytest -m "not slow"`` is the quick
    loop)."""
    for item in items:
        if "tiny_run" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.slow)
