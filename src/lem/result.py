"""The netCDF result of one run: the contract notebooks and the workflow rely on.

Scalars ``young_modulus``, ``poisson_ratio``, ``failure_stress``, ``failure_strain``; along
``step``: ``strain``, ``stress``, ``n_broken``, ``iterations``, ``residual``, ``converged``; along
``node``: ``x``, ``y``, ``ux``, ``uy``; along ``element``: ``node_i``, ``node_j``,
``broken_step``, ``threshold``; attributes with the scene, the method, the status, notes and
the mesh counts. Units are those of the scene: lengths in units of the spacing's unit, forces
in those of stiffness x length; 2D stresses are forces per unit length (unit thickness).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .loading import Run
from .measure import measure

FORCE_PER_LENGTH = "force / length (2D stress, unit thickness)"


@functools.lru_cache(maxsize=None)
def source_hash() -> str:
    """SHA-256 (first 16 hex digits) of the package's Python sources: the workflow passes it as
    a rule parameter, so editing the code reruns what the code produces."""
    root = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _var(dims, data, units, long_name, **extra):
    attrs = {"units": units, "long_name": long_name}
    attrs.update(extra)
    return (dims, data, attrs)


def to_dataset(run: Run) -> xr.Dataset:
    m = measure(run)
    h = run.history
    lat = run.lattice
    slots = lat.element_slots()
    node_i, node_j = lat.element_nodes(slots)
    d_axis = slots // lat.n_nodes
    nsteps = len(h.strain)
    lx, ly = lat.size
    data = {
        "young_modulus": _var((), m.young_modulus, FORCE_PER_LENGTH,
                              "Young modulus (initial slope of stress vs strain)"),
        "poisson_ratio": _var((), m.poisson_ratio, "1",
                              "Poisson ratio (homogeneous strain fitted to the displacements)"),
        "failure_stress": _var((), m.failure_stress, FORCE_PER_LENGTH,
                               "failure stress sigma_Y (peak stress; negative in compression)"),
        "failure_strain": _var((), m.failure_strain, "1", "strain at the peak stress"),
        "strain": _var(("step",), np.asarray(h.strain), "1",
                       "imposed strain (grip displacement / L, eq. 2)"),
        "stress": _var(("step",), np.asarray(h.stress), FORCE_PER_LENGTH,
                       "stress (grip reaction / width, eq. 2) after the step's failures"),
        "elastic_stress": _var(("step",), np.asarray(h.elastic_stress), FORCE_PER_LENGTH,
                               "stress at the step's first equilibrium, before its failures"),
        "n_broken": _var(("step",), np.asarray(h.n_broken, dtype=np.int64), "1",
                         "elements broken so far"),
        "iterations": _var(("step",), np.asarray(h.iterations, dtype=np.int64), "1",
                           "solver iterations in the step (all relaxation cycles)"),
        "cycles": _var(("step",), np.asarray(h.cycles, dtype=np.int64), "1",
                       "relaxation cycles (break, re-equilibrate) in the step"),
        "residual": _var(("step",), np.asarray(h.residual), "1",
                         "final residual: max free-dof force / (k a |strain|)"),
        "converged": _var(("step",), np.asarray(h.converged, dtype=np.int8), "1",
                          "1 if every equilibrium of the step met the tolerance"),
        "step_wall_time": _var(("step",), np.asarray(h.wall_time), "s", "wall time of the step"),
        "x": _var(("node",), lat.positions[:, 0], "length", "reference x position"),
        "y": _var(("node",), lat.positions[:, 1], "length", "reference y position"),
        "ux": _var(("node",), run.u_final[:, 0], "length", "x displacement at the last step"),
        "uy": _var(("node",), run.u_final[:, 1], "length", "y displacement at the last step"),
        "node_i": _var(("element",), node_i, "1", "first node of the element"),
        "node_j": _var(("element",), node_j, "1", "second node (node_i + offset of its axis)"),
        "axis": _var(("element",), d_axis.astype(np.int8), "1",
                     "lattice axis: 0, 1, 2 for 0, 60, 120 degrees"),
        "broken_step": _var(("element",), run.broken_step.reshape(-1)[slots], "1",
                            "step at which the element broke, -1 if intact"),
        "threshold": _var(("element",), run.model.threshold.reshape(-1)[slots], "force",
                          "rupture force f_c of the element (eq. 4; drawn where disordered)"),
    }
    ds = xr.Dataset(data, coords={"step": np.arange(nsteps)})
    ds["step"].attrs = {"units": "1", "long_name": "load step (0 = unloaded)"}
    ds.attrs = {
        "title": "lem: lattice element method run",
        "lem_version": __version__,
        "lem_source_hash": source_hash(),
        "scene": json.dumps(run.scene.to_dict()),
        "solver_method": run.method,
        "solver_method_reason": run.method_reason,
        "status": run.status,
        "converged": int(all(h.converged)),
        "factorisations": run.factorisations,
        "wall_time_s": run.wall_time,
        "notes": " | ".join(run.notes),
        "strain_step_overshoot": run.step_overshoot,
        "L_x": lx,
        "L_y": ly,
        "n_nodes": lat.n_nodes,
        "n_elements": int(slots.size),
        "triangles": run.mesh.triangles,
        "inverted_triangles": run.mesh.inverted,
        "shortest_element": run.mesh.shortest,
        "short_elements": run.mesh.short,
    }
    return ds


def load_runs(keys, paths) -> dict:
    """``key -> Dataset`` of run files, read whole and closed (the collect steps)."""
    runs = {}
    for key, path in zip(keys, paths):
        with xr.open_dataset(path) as ds:
            runs[key] = ds.load()
    return runs


def write_atomic(ds: xr.Dataset, path: str | Path) -> None:
    """Write to a temporary file beside ``path`` and rename: a killed run leaves no partial file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
