"""A netCDF file from named arrays, written atomically with netCDF4 alone.

A run that writes its result needs a writer, not xarray and pandas (0.3-0.9 s of every
process's start-up). The file is the one ``xarray.Dataset.to_netcdf`` writes for the same
variables (NETCDF4, floats with a NaN ``_FillValue``, strings variable-length): ``xarray.
open_dataset`` reads back the same Dataset (tests/test_cli.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomic import atomic_path


def write_netcdf(path: str | Path, variables: dict, attrs: dict,
                 keep_existing: bool = False) -> None:
    """``variables``: name -> (dims, values, attrs), coordinates among them (a variable named
    like its one dim); ``attrs``: the file's attributes; ``keep_existing``: see
    lem.atomic.atomic_path."""
    import netCDF4

    with atomic_path(path, keep_existing) as tmp:
        with netCDF4.Dataset(tmp, "w", format="NETCDF4") as nc:
            for name, (dims, values, _) in variables.items():
                shape = np.shape(values)
                for dim, size in zip(dims, shape):
                    if dim not in nc.dimensions:
                        nc.createDimension(dim, size)
            for name, (dims, values, var_attrs) in variables.items():
                data = np.asarray(values)
                if data.dtype.kind in "UO":
                    var = nc.createVariable(name, str, dims)
                    for index, item in np.ndenumerate(data):
                        var[index] = str(item)
                else:
                    fill = np.nan if data.dtype.kind == "f" else None
                    kind = np.int8 if data.dtype == bool else data.dtype
                    var = nc.createVariable(name, kind, dims, fill_value=fill)
                    if data.ndim:
                        var[:] = data
                    else:
                        var.assignValue(data)
                var.setncatts(dict(var_attrs))
            nc.setncatts({k: _attribute(v) for k, v in attrs.items()})


def _attribute(value):
    """netCDF attributes hold numbers, strings and arrays; a bool is written as an integer
    (as xarray refuses to)."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    return value
