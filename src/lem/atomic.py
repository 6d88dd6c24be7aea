"""Atomic file writes: a killed job leaves the old file or none, never a partial one."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_atomic(ds, path: str | Path) -> None:
    """Write an xarray Dataset to a temporary file beside ``path`` and rename it into place."""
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
