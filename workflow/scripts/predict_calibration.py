"""Predict with a calibration's fitted values (lem.studies.calibrate_predict.predict).

Input: ``results/{sweep}.nc`` (the design's dataset, with the fit). Output:
``results/predictions/{sweep}.nc``. Params: ``sweep`` (its config), ``defaults`` (the scene).
"""

import xarray as xr

from lem.atomic import write_atomic
from lem.joblog import job_log
from lem.studies.calibrate_predict import predict


def main(smk):
    with xr.open_dataset(smk.input[0]) as ds:
        fit = ds.load()
    out = predict(dict(smk.params.defaults), dict(smk.params.sweep), fit)
    write_atomic(out, smk.output[0])
    print(f"{smk.wildcards.sweep}: peaks {out.predicted_peak_load.values.round(1).tolist()} N "
          f"at scales {out.scale.values.tolist()}")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
