"""lem: the lattice element method (Topin, Delenne & Radjai) for fracture of heterogeneous
quasi-brittle materials on 2D lattices of 1D elements.

A scene flows YAML -> :func:`load_scene` -> :func:`simulate` (network, elements, grips, load
path, solver) -> a frozen record -> :func:`to_dataset` (post-processing, the netCDF contract);
:func:`run_scene` does the last two."""

from ._version import __version__  # noqa: F401 (the package version)

import os as _os

# MKL's OpenMP threads spin for 200 ms after each call by default, stealing the cores from the
# numpy and numba work between sparse solves; return them at once instead.
_os.environ.setdefault("KMP_BLOCKTIME", "0")

from .atomic import write_atomic  # noqa: E402
from .drive.run import simulate  # noqa: E402
from .errors import SceneError  # noqa: E402
from .post.measure import measure  # noqa: E402
from .result import to_dataset  # noqa: E402
from .scene import Scene, load_scene, scene_from_dict  # noqa: E402


def run_scene(scene: Scene, progress=None, packing=None):
    """Simulate a scene and return its result as an xarray Dataset (the netCDF contract);
    ``packing``: the scene's packing (lem.geometry.packing), packed here if None."""
    record = simulate(scene, progress=progress, packing=packing)
    return to_dataset(record)


__all__ = ["Scene", "SceneError", "load_scene", "scene_from_dict", "simulate", "measure",
           "to_dataset", "write_atomic", "run_scene"]
