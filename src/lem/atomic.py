"""Atomic file writes: a killed job leaves the old file or none, never a partial one."""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path: str | Path, keep_existing: bool = False):
    """A temporary path beside ``path`` to write to; renamed into place when the block ends
    (with the mode a new file gets under the umask, 0644 as a rule, not mkstemp's 0600),
    removed if it raises. ``keep_existing``: a file already at ``path`` (the same result,
    written meanwhile by another process: a cache) is kept, not replaced."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        if keep_existing:
            try:
                os.link(tmp, path)  # fails if path exists: first writer wins
            except FileExistsError:
                pass
            except OSError:  # a filesystem without hard links
                os.replace(tmp, path)
            Path(tmp).unlink(missing_ok=True)
        else:
            os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(ds, path: str | Path, keep_existing: bool = False) -> None:
    """Write an xarray Dataset to ``path`` atomically (netCDF4)."""
    with atomic_path(path, keep_existing) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")
