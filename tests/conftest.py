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
