"""Disk packings from a researcher's own files (``packing.file``): CSV, netCDF, LAMMPS data
and dump files, validated row by row and scaled onto the lattice.

Every format gives centres (x, y) and radii in the file's own length unit, and a box (the
file's, or the disks' bounding box). The packing is scaled so that the mean diameter is
``packing.diameter_nodes`` lattice spacings, and its box's lower-left corner put at the
lattice's first node; one file unit is then ``scale`` spacings (said in the packing's status).
Validation names the first bad row: a non-positive radius, a disk outside the box, two disks
overlapping by more than ``OVERLAP_TOL`` of the smaller radius.
"""

from __future__ import annotations

import csv
import functools
import hashlib
from pathlib import Path

import numpy as np

OVERLAP_TOL = 0.01  # overlaps up to 1 % of the smaller radius: a packer's round-off
FORMATS = ("csv", "nc", "data", "dump")  # by suffix: .csv, .nc, .data/.lmp, .dump/.lammpstrj


class PackingFileError(ValueError):
    """A packing file that cannot be read as one, with the row that says why."""


def file_digest(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def read_disks(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, list]:
    """(centres (P, 2), radii (P,), box [x0, y0, x1, y1] or None, row labels) of a file."""
    path = Path(path)
    if not path.is_file():
        raise PackingFileError(f"packing file '{path}' does not exist")
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return _csv(path)
    if suffix == ".nc":
        return _netcdf(path)
    if suffix in (".data", ".lmp"):
        return _lammps_data(path)
    if suffix in (".dump", ".lammpstrj"):
        return _lammps_dump(path)
    raise PackingFileError(f"packing file '{path}': suffix {suffix!r}; allowed: .csv, .nc, "
                           ".data or .lmp (LAMMPS data), .dump or .lammpstrj (LAMMPS dump)")


def _csv(path: Path):
    box, rows = None, []
    with open(path, newline="") as f:
        lines = [(n, line) for n, line in enumerate(f, start=1) if line.strip()]
    data = []
    for n, line in lines:
        if line.lstrip().startswith("#"):
            text = line.lstrip("# ").strip()
            if text.lower().startswith("box:"):
                box = _numbers(text[4:].replace(",", " ").split(), f"{path}:{n}", 4)
            continue
        data.append((n, line))
    if not data:
        raise PackingFileError(f"packing file '{path}' has no rows")
    header = [h.strip().lower() for h in next(csv.reader([data[0][1]]))]
    column = {name: header.index(name) for name in header}
    radius = next((c for c in ("r", "radius") if c in column), None)
    if "x" not in column or "y" not in column or (radius is None and "diameter" not in column):
        raise PackingFileError(f"packing file '{path}', line {data[0][0]}: header {header}; "
                               "allowed: columns x, y and r (or radius, or diameter), optional "
                               "id")
    centres, radii = [], []
    for n, line in data[1:]:
        cells = next(csv.reader([line]))
        where = f"packing file '{path}', line {n}"
        try:
            x, y = float(cells[column["x"]]), float(cells[column["y"]])
            r = (float(cells[column[radius]]) if radius else 0.5 * float(cells[column["diameter"]]))
        except (ValueError, IndexError):
            raise PackingFileError(f"{where}: {line.strip()!r} is not numbers in the header's "
                                   "columns") from None
        centres.append((x, y))
        radii.append(r)
        rows.append(f"line {n}")
    return np.array(centres, dtype=float), np.array(radii, dtype=float), box, rows


def _netcdf(path: Path):
    import netCDF4

    try:
        ds = netCDF4.Dataset(path)
    except OSError:
        raise PackingFileError(f"packing file '{path}' is not a netCDF file") from None
    with ds:
        names = set(ds.variables)
        radius = next((n for n in ("radius", "r") if n in names), None)
        if not {"x", "y"} <= names or radius is None:
            raise PackingFileError(f"packing file '{path}': variables {sorted(names)}; "
                                   "allowed: x, y and radius (or r) along one dim")
        x, y, r = (np.asarray(ds.variables[n][:], dtype=float) for n in ("x", "y", radius))
        box = (np.asarray(ds.getncattr("box"), dtype=float)
               if "box" in ds.ncattrs() else None)
    return np.column_stack([x, y]), r, box, [f"index {i}" for i in range(r.size)]


def _lammps_data(path: Path):
    lines = path.read_text().splitlines()
    lo_hi = {}
    for line in lines:
        parts = line.split()
        if len(parts) >= 4 and parts[2] in ("xlo", "ylo") and parts[3] in ("xhi", "yhi"):
            lo_hi[parts[2][0]] = (float(parts[0]), float(parts[1]))
    start = next((k for k, line in enumerate(lines) if line.split()[:1] == ["Atoms"]), None)
    if start is None or "x" not in lo_hi or "y" not in lo_hi:
        raise PackingFileError(f"packing file '{path}': no 'Atoms' section or no xlo xhi / "
                               "ylo yhi lines; allowed: a LAMMPS data file of atom_style "
                               "sphere (id type diameter density x y z)")
    style = lines[start].partition("#")[2].strip() or "sphere"
    if style != "sphere":
        raise PackingFileError(f"packing file '{path}': Atoms # {style}; allowed: sphere "
                               "(id type diameter density x y z)")
    centres, radii, rows = [], [], []
    for k in range(start + 1, len(lines)):
        parts = lines[k].split()
        if not parts:
            if centres:
                break
            continue
        if not parts[0].lstrip("-").isdigit():
            break
        if len(parts) < 7:
            raise PackingFileError(f"packing file '{path}', line {k + 1}: {lines[k].strip()!r};"
                                   " allowed: id type diameter density x y z")
        radii.append(0.5 * float(parts[2]))
        centres.append((float(parts[4]), float(parts[5])))
        rows.append(f"line {k + 1} (atom {parts[0]})")
    box = np.array([lo_hi["x"][0], lo_hi["y"][0], lo_hi["x"][1], lo_hi["y"][1]])
    return np.array(centres, dtype=float), np.array(radii, dtype=float), box, rows


def _lammps_dump(path: Path):
    lines = path.read_text().splitlines()
    try:
        b = lines.index(next(line for line in lines if line.startswith("ITEM: BOX BOUNDS")))
        a = lines.index(next(line for line in lines if line.startswith("ITEM: ATOMS")))
    except StopIteration:
        raise PackingFileError(f"packing file '{path}': no 'ITEM: BOX BOUNDS' or 'ITEM: "
                               "ATOMS' (the first snapshot of a LAMMPS dump is read)") from None
    (x0, x1), (y0, y1) = (tuple(map(float, lines[b + i].split()[:2])) for i in (1, 2))
    names = lines[a].split()[2:]
    radius = next((n for n in ("radius", "diameter") if n in names), None)
    if "x" not in names or "y" not in names or radius is None:
        raise PackingFileError(f"packing file '{path}', line {a + 1}: columns {names}; "
                               "allowed: x, y and radius (or diameter)")
    col = {n: i for i, n in enumerate(names)}
    centres, radii, rows = [], [], []
    for k in range(a + 1, len(lines)):
        if lines[k].startswith("ITEM:"):
            break
        parts = lines[k].split()
        if not parts:
            continue
        r = float(parts[col[radius]])
        radii.append(r if radius == "radius" else 0.5 * r)
        centres.append((float(parts[col["x"]]), float(parts[col["y"]])))
        rows.append(f"line {k + 1}")
    return np.array(centres, dtype=float), np.array(radii, dtype=float), \
        np.array([x0, y0, x1, y1]), rows


def _numbers(cells, where: str, count: int) -> np.ndarray:
    try:
        values = np.array([float(c) for c in cells])
    except ValueError:
        values = np.array([])
    if values.size != count:
        raise PackingFileError(f"{where}: box {cells}; allowed: x0 y0 x1 y1")
    return values


def validate(path, centres: np.ndarray, radii: np.ndarray, box: np.ndarray | None,
             rows: list) -> np.ndarray:
    """The first bad row, by name, or the box (the disks' bounding box if the file has none)."""
    if radii.size == 0:
        raise PackingFileError(f"packing file '{path}' has no disks")
    bad = np.flatnonzero(~(radii > 0) | ~np.isfinite(centres).all(axis=1))
    if bad.size:
        k = int(bad[0])
        raise PackingFileError(f"packing file '{path}', {rows[k]}: radius {radii[k]:g} at "
                               f"({centres[k, 0]:g}, {centres[k, 1]:g}); allowed: a radius > 0 "
                               "and finite coordinates")
    if box is None:
        box = np.concatenate([(centres - radii[:, None]).min(axis=0),
                              (centres + radii[:, None]).max(axis=0)])
    tol = OVERLAP_TOL * radii.min()
    outside = np.flatnonzero((centres - radii[:, None] < box[:2] - tol).any(axis=1)
                             | (centres + radii[:, None] > box[2:] + tol).any(axis=1))
    if outside.size:
        k = int(outside[0])
        raise PackingFileError(f"packing file '{path}', {rows[k]}: the disk at "
                               f"({centres[k, 0]:g}, {centres[k, 1]:g}) of radius {radii[k]:g} "
                               f"reaches outside the box {list(box)}; allowed: disks inside it")
    from scipy.spatial import cKDTree

    pairs = cKDTree(centres).query_pairs(2 * radii.max(), output_type="ndarray")
    if pairs.size:
        gap = (np.linalg.norm(centres[pairs[:, 0]] - centres[pairs[:, 1]], axis=1)
               - radii[pairs].sum(axis=1))
        depth = -gap / radii[pairs].min(axis=1)
        over = np.flatnonzero(depth > OVERLAP_TOL)
        if over.size:
            first = over[np.lexsort((pairs[over, 1], pairs[over, 0]))[0]]
            i, j = sorted(pairs[first])
            raise PackingFileError(f"packing file '{path}', {rows[i]} and {rows[j]}: the disks "
                                   f"overlap by {depth[first]:.2%} of the smaller radius; "
                                   f"allowed: at most {OVERLAP_TOL:.0%}")
    return np.asarray(box, dtype=float)


def file_packing(path, diameter_nodes: float, spacing: float):
    """The file's disks scaled onto the lattice: (centres, radii, box size (W, H), scale),
    the mean diameter ``diameter_nodes`` spacings, the box's lower-left corner one spacing
    below and left of the lattice's first node (as lem's packer places its box:
    lem.geometry.packing.packing_spec). Read and validated once per file version: a sweep
    parses the scene of every point, and the run reads the packing again."""
    path = Path(path)
    if not path.is_file():
        raise PackingFileError(f"packing file '{path}' does not exist")
    stat = path.stat()
    return _file_packing(str(path.resolve()), stat.st_mtime_ns, stat.st_size,
                         str(path), float(diameter_nodes), float(spacing))


@functools.lru_cache(maxsize=32)
def _read_validated(resolved: str, mtime_ns: int, size: int, shown: str):
    """The file's disks and box, read and validated once per file version (path, mtime,
    size), whatever the spacings it is scaled to."""
    centres, radii, box, rows = read_disks(shown)
    return centres, radii, validate(shown, centres, radii, box, rows)


@functools.lru_cache(maxsize=32)
def _file_packing(resolved: str, mtime_ns: int, size: int, shown: str, diameter_nodes: float,
                  spacing: float):
    """file_packing's work, keyed by the file's version and the scaling."""
    centres, radii, box = _read_validated(resolved, mtime_ns, size, shown)
    scale = diameter_nodes * spacing / (2 * float(radii.mean()))
    out = ((centres - box[:2]) * scale - spacing, radii * scale, (box[2:] - box[:2]) * scale)
    for array in out:  # shared by every caller of this file version: read only
        array.flags.writeable = False
    return (*out, scale)
