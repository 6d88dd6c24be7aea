"""ParaView export: a netCDF result as VTK unstructured-grid files (meshio).

The elements are line cells with their phase, broken step and forces; the nodes carry the
displacement (and beam rotation, fuse potential), stresses, damage, phase and particle. A
result holds the state of its last step only (the nodes' dofs are not recorded per step), so one
file is written: ``<result stem>.vtu``.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

NODE_FIELDS = ("rotation", "potential", "stress_xx", "stress_yy", "stress_xy", "damage",
               "phase", "particle", "cell_area")
ELEMENT_FIELDS = ("broken_step", "element_phase", "threshold", "force", "axial_force",
                  "shear_force", "moment_i", "moment_j", "element_current", "axis")


def export_vtu(result: str | Path, directory: str | Path) -> list[Path]:
    """Write the result's VTK file(s) into ``directory``; returns their paths."""
    import meshio
    import xarray as xr

    result = Path(result)
    if not result.is_file():
        raise ValueError(f"result file '{result}' does not exist")
    with xr.open_dataset(result) as ds:
        ds.load()
    if "node_i" not in ds or "x" not in ds:
        raise ValueError(f"'{result}' is not a lem run result (no nodes and elements)")
    points = np.column_stack([ds.x.values, ds.y.values, np.zeros(ds.sizes["node"])])
    lines = np.column_stack([ds.node_i.values, ds.node_j.values]).astype(np.int64)
    point_data = {}
    if "ux" in ds:
        point_data["displacement"] = np.column_stack([ds.ux.values, ds.uy.values,
                                                      np.zeros(ds.sizes["node"])])
    for name in NODE_FIELDS:
        if name in ds:
            point_data[name] = ds[name].values
    cell_data = {name: [ds[name].values] for name in ELEMENT_FIELDS if name in ds}
    mesh = meshio.Mesh(points, [("line", lines)], point_data=point_data, cell_data=cell_data)
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{result.stem}.vtu"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".vtu", dir=directory)
    os.close(fd)
    try:
        meshio.write(tmp, mesh, file_format="vtu")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return [path]
