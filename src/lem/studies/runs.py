"""Reading run files back: the collect steps of the studies."""

from __future__ import annotations


def load_runs(keys, paths) -> dict:
    """``key -> Dataset`` of run files, read whole and closed."""
    import xarray as xr

    runs = {}
    for key, path in zip(keys, paths):
        with xr.open_dataset(path) as ds:
            runs[key] = ds.load()
    return runs
