"""Random streams of a sample: one seed, independent generators by name."""

from __future__ import annotations

import numpy as np

# The independent random streams of a sample, by index of SeedSequence(seed).spawn: geometric
# disorder, removal, element thresholds. Adding a stream never changes the earlier ones.
STREAMS = ("disorder", "removal", "threshold", "stiffness", "packing")


def stream(seed: int, name: str) -> np.random.Generator:
    """The generator of one named stream of a sample's seed."""
    index = STREAMS.index(name)
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(index + 1)[index])
