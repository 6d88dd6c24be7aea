"""Plot results/speed_accuracy.nc: wall time against error (lem.plotting.plot_speed_accuracy)."""

import xarray as xr

from lem.plotting import plot_speed_accuracy


def main(smk):
    plot_speed_accuracy(xr.open_dataset(smk.input[0]), smk.output.png, smk.output.pdf)
    open(smk.log[0], "w").write("ok\n")


main(snakemake)  # noqa: F821
