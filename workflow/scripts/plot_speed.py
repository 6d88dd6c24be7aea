"""Plot results/speed_accuracy.nc: wall time against error (lem.studies.plotting.plot_speed_accuracy)."""

import xarray as xr

from lem.joblog import job_log
from lem.studies.plotting import plot_speed_accuracy


def main(smk):
    plot_speed_accuracy(xr.open_dataset(smk.input[0]), smk.output.png, smk.output.pdf)
    print("ok")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
