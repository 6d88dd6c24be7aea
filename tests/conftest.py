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


# The longest files, longest first (CI mode, 2026-12-25: 417, 223, 154 and 112 s of 1360 s):
# xdist (--dist loadfile --no-loadscope-reorder) hands the first two to the two workers, so
# neither starts last and runs alone (its default order, by number of tests, started the
# two-test SLURM file near the end)
LONGEST_FIRST = ("test_workflow.py", "test_slurm.py", "test_stability.py", "test_cli.py")


def pytest_collection_modifyitems(items):
    """The workflow end to end is slow: every test on the tiny workflow's results
    (tests/test_workflow.py ``tiny_run``) is marked so (``pytest -m "not slow"`` is the quick
    loop). The longest files come first (LONGEST_FIRST), the rest in their order."""
    for item in items:
        if "tiny_run" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.slow)
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: order kept


def drawn(path, least: int = 500) -> bool:
    """A figure with data on it: a PNG holding at least ``least`` pixels of colour (data are
    drawn in colour; axes, ticks and text in black and grey, so an empty or failed figure
    has none). Its PDF twin, if there, is a PDF."""
    import imageio.v3 as iio

    image = np.asarray(iio.imread(path))[..., :3].astype(int)
    coloured = int(np.count_nonzero(image.max(axis=-1) - image.min(axis=-1) > 60))
    pdf = path.with_suffix(".pdf") if hasattr(path, "with_suffix") else None
    if pdf is not None and pdf.exists() and not pdf.read_bytes().startswith(b"%PDF"):
        return False
    return coloured >= least
