"""Dense disk packings for cemented granular samples (sec. 1, 5.3, 6).

The particles of a sample are disks packed in a box with walls on all four sides, one lattice
spacing outside the lattice's outer nodes (a wall exactly on the outer node rows would leave
them tangent to the disks, in the pores: the grips would hold nothing), by the Lubachevsky-Stillinger algorithm of ``spheropack``:
the disks start as points, move ballistically and grow at a fixed rate until the packing jams
(``packing.fraction: 0``) or reaches a given area fraction. Radii are bidisperse (``size_ratio``
between large and small, ``small_fraction`` of the disks small) or uniform in
``[r, size_ratio r]``; only their ratios are chosen here, the packer scales them to the box.
Everything is drawn from the packing's own seed, so one packing serves every lattice of the
same box. A packing is a small netCDF file (``save_packing``): a sweep packs each once.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import SceneError
from ..streams import stream
from .lattice import SQRT3_2

JAMMED_FRACTION = 0.84  # bidisperse disks jam near 0.84 (O'Hern et al. 2003): size pre-check
MIN_DIAMETER = 2.0  # smallest disk diameter, in lattice spacings (fewer nodes mesh no disk)


class PackingError(SceneError):
    """A packing the scene asks for cannot be made or does not match its file."""


@dataclass(frozen=True)
class Packing:
    centres: np.ndarray  # (P, 2) disk centres, in the lattice's frame
    radii: np.ndarray  # (P,)
    spec: dict  # the packing keys and the box it was made for (packing_spec)
    fraction: float  # area fraction of the disks in the box
    status: str  # why the packer stopped (spheropack: jammed, target, ...)
    wall_time: float  # s spent packing

    @property
    def n_particles(self) -> int:
        return self.radii.size


def packing_spec(scene) -> dict:
    """The keys a packing depends on: the scene's packing section and its box, the lattice's
    node box (``(nx - 1) a`` by ``(ny - 1) sqrt(3)/2 a``) with a margin of one spacing a on each
    side (origin at ``(-a, -a)``); alpha, beta and the lattice seed play no part."""
    p, lat = scene.packing, scene.lattice
    if p.file is not None:  # one's own packing: the file's content, its scaling and box
        from .packing_files import file_digest, file_packing

        box = file_packing(p.file, p.diameter_nodes, lat.spacing)[2]
        return {"file": p.file, "digest": file_digest(p.file),
                "diameter_nodes": p.diameter_nodes, "spacing": lat.spacing,
                "box_x": float(box[0]), "box_y": float(box[1])}
    return {"particles": p.particles, "size_ratio": p.size_ratio,
            "small_fraction": p.small_fraction, "distribution": p.distribution,
            "fraction": p.fraction, "seed": p.seed,
            "box_x": (lat.nx + 1) * lat.spacing,
            "box_y": ((lat.ny - 1) * SQRT3_2 + 2.0) * lat.spacing, "spacing": lat.spacing}


def packing_digest(spec: dict) -> str:
    """A short stable name of a packing spec: the workflow's packing file name."""
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]


def relative_radii(spec: dict, rng: np.random.Generator) -> np.ndarray:
    """Radii up to a common factor: exactly ``round(x n)`` small disks (radius 1) and the rest
    ``size_ratio`` (bidisperse), or uniform in [1, size_ratio]; in random order."""
    n, ratio = spec["particles"], spec["size_ratio"]
    if spec["distribution"] == "uniform":
        return rng.uniform(1.0, ratio, size=n)
    radii = np.full(n, ratio)
    radii[: int(round(spec["small_fraction"] * n))] = 1.0
    return rng.permutation(radii)


def _size_check(spec: dict, radii: np.ndarray, fraction: float) -> None:
    """Refuse disks smaller than MIN_DIAMETER spacings at the fraction ``fraction``."""
    area = spec["box_x"] * spec["box_y"]
    scale = math.sqrt(fraction * area / (math.pi * float(np.sum(radii ** 2))))
    smallest = 2.0 * scale * radii.min() / spec["spacing"]
    if smallest < MIN_DIAMETER:
        most = int(spec["particles"] * (smallest / MIN_DIAMETER) ** 2)
        raise PackingError(
            f"scene key 'packing.particles': {spec['particles']} disks in this box make the "
            f"smallest diameter {smallest:.3g} lattice spacings; allowed: at least "
            f"{MIN_DIAMETER:g} spacings, i.e. packing.particles <= {most} for this lattice "
            "(or a larger lattice.nx, lattice.ny)")


def pack(spec: dict) -> Packing:
    """Pack the disks of ``spec`` (packing_spec) in its box, or read them from its file."""
    if "file" in spec:
        return read_packing(spec)
    import spheropack

    rng = stream(spec["seed"], "packing")
    radii = relative_radii(spec, rng)
    target = spec["fraction"]
    _size_check(spec, radii, target if target > 0 else JAMMED_FRACTION)
    box = spheropack.Box([spec["box_x"], spec["box_y"]], periodic=False)
    start = time.perf_counter()
    try:
        out = spheropack.pack(radii=radii, container=box,
                              density="max" if target == 0 else target,
                              seed=int(rng.integers(2 ** 63)), strict=True)
    except spheropack.PackingError as exc:
        got = exc.packing.density
        raise PackingError(
            f"scene key 'packing.fraction': {target:g} was not reached (the disks jammed at "
            f"{got:.4f}: {exc.packing.status}); allowed: a fraction below the jamming "
            "fraction of these disks, or 0 to pack to jamming") from None
    except ValueError as exc:
        raise PackingError(f"scene key 'packing.particles': {exc}") from None
    packing = Packing(np.asarray(out.positions, dtype=float) - spec["spacing"],
                      np.asarray(out.radii, dtype=float),
                      dict(spec), float(out.density), str(out.status),
                      time.perf_counter() - start)
    _size_check(spec, packing.radii, packing.fraction)
    return packing


def read_packing(spec: dict) -> Packing:
    """The packing of ``spec['file']`` (lem.geometry.packing_files), scaled onto the lattice."""
    from .packing_files import PackingFileError, file_packing

    start = time.perf_counter()
    try:
        centres, radii, box, scale = file_packing(spec["file"], spec["diameter_nodes"],
                                                  spec["spacing"])
    except PackingFileError as exc:
        raise PackingError(f"scene key 'packing.file': {exc}") from None
    fraction = float(np.pi * np.sum(radii ** 2) / (box[0] * box[1]))
    status = (f"read from {spec['file']}: {radii.size} disks, 1 file unit = {scale:.6g} "
              f"lattice spacings (mean diameter {spec['diameter_nodes']:g} spacings)")
    return Packing(centres, radii, dict(spec), fraction, status, time.perf_counter() - start)


def save_packing(packing: Packing, path: str | Path) -> None:
    import xarray as xr

    from ..atomic import write_atomic

    ds = xr.Dataset(
        {"centre_x": (("particle",), packing.centres[:, 0], {"units": "length"}),
         "centre_y": (("particle",), packing.centres[:, 1], {"units": "length"}),
         "radius": (("particle",), packing.radii, {"units": "length"})},
        attrs={"title": "lem disk packing", "spec": json.dumps(packing.spec, sort_keys=True),
               "packing_fraction": packing.fraction, "status": packing.status,
               "wall_time_s": packing.wall_time})
    write_atomic(ds, path)


def load_packing(path: str | Path, spec: dict | None = None) -> Packing:
    """A packing file; with ``spec``, refuse a file made for other keys (naming the key)."""
    import xarray as xr

    path = Path(path)
    if not path.is_file():
        raise PackingError(f"packing file '{path}' does not exist")
    try:
        with xr.open_dataset(path) as ds:
            ds.load()
    except (OSError, ValueError):
        raise PackingError(f"packing file '{path}' is not a netCDF file (lem pack writes "
                           "one)") from None
    if "spec" not in ds.attrs or "radius" not in ds:
        kind = "a lem run result" if "node_i" in ds else "not a packing"
        raise PackingError(f"'{path}' is {kind}, not a packing file of lem pack (a disk "
                           "packing with its spec)")
    stored = json.loads(ds.attrs["spec"])
    if spec is not None:
        for key in sorted(set(stored) | set(spec)):
            if stored.get(key) != spec.get(key):
                raise PackingError(f"packing file '{path}' was made for {key} = "
                                   f"{stored.get(key)!r}, the scene asks for {spec.get(key)!r}")
    return Packing(np.column_stack([ds.centre_x.values, ds.centre_y.values]), ds.radius.values,
                   stored, float(ds.attrs["packing_fraction"]), str(ds.attrs["status"]),
                   float(ds.attrs["wall_time_s"]))
