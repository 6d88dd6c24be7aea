"""ParaView export: a netCDF result as a VTK unstructured-grid file (meshio).

The elements are line cells carrying every variable of the result along ``element`` (phase,
broken step, threshold, forces); the nodes carry every variable along ``node`` (the
displacement as a vector, rotation or potential, stresses, damage, phase, particle). A result
holds the state of its last step only (the nodes' dofs are not recorded per step), so one file
is written: ``<result stem>.vtu``, atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomic import atomic_path

GEOMETRY = ("x", "y", "ux", "uy", "node_i", "node_j")  # the mesh itself and the displacement


def export_vtu(result: str | Path, directory: str | Path) -> list[Path]:
    """Write the result's VTK file into ``directory``; returns its path."""
    import meshio
    import xarray as xr

    result = Path(result)
    if not result.is_file():
        raise ValueError(f"result file '{result}' does not exist")
    try:
        with xr.open_dataset(result) as ds:
            ds.load()
    except (OSError, ValueError):
        raise ValueError(f"'{result}' is not a netCDF file (lem export reads the result "
                         "file of lem run)") from None
    if "node_i" not in ds or "x" not in ds:
        raise ValueError(f"'{result}' is not a lem run result (no nodes and elements)")
    n = ds.sizes["node"]
    points = np.column_stack([ds.x.values, ds.y.values, np.zeros(n)])
    lines = np.column_stack([ds.node_i.values, ds.node_j.values]).astype(np.int64)
    point_data = {}
    if "ux" in ds:
        point_data["displacement"] = np.column_stack([ds.ux.values, ds.uy.values, np.zeros(n)])
    point_data.update({name: v.values for name, v in ds.data_vars.items()
                       if v.dims == ("node",) and name not in GEOMETRY})
    cell_data = {name: [v.values] for name, v in ds.data_vars.items()
                 if v.dims == ("element",) and name not in GEOMETRY}
    mesh = meshio.Mesh(points, [("line", lines)], point_data=point_data, cell_data=cell_data)
    path = Path(directory) / f"{result.stem}.vtu"
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu")
    return [path]
