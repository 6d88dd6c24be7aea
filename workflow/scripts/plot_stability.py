"""Plot the stability map from the per-mode datasets (lem.studies.plotting.plot_stability_map)."""

import xarray as xr

from lem.joblog import job_log
from lem.studies.plotting import plot_stability_map


def main(smk):
    modes = [xr.open_dataset(p).load() for p in smk.input]
    plot_stability_map(modes, smk.output.png, smk.output.pdf)
    wrong = sum(int((m.outcome == "wrong").sum()) for m in modes)
    print(f"{wrong} wrong cells")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
