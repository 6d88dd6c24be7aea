"""Plot a sweep.

Inputs: ``dataset`` (results/{sweep}.nc), ``runs`` (the point files, for crack figures).
Outputs: ``png``, ``pdf``. Params: ``figure``: cracks (Fig. 5) or a key of lem.studies.plotting.PLOTS.
"""

import xarray as xr

from lem.joblog import job_log
from lem.studies.granular_plots import DATASET_PLOTS, DATASET_RUN_PLOTS, RUN_PLOTS
from lem.studies.plotting import PLOTS, plot_cracks


def main(smk):
    figure = smk.params.figure
    title = f"sweep '{smk.wildcards.sweep}'"
    if figure in ("cracks", *RUN_PLOTS, *DATASET_RUN_PLOTS):
        runs = [xr.open_dataset(path).load() for path in smk.input.runs]
    if figure == "cracks":
        plot_cracks(runs, smk.output.png, smk.output.pdf, f"{title}: broken elements in red")
    elif figure in RUN_PLOTS:
        RUN_PLOTS[figure](runs, smk.output.png, smk.output.pdf, title)
    elif figure in DATASET_RUN_PLOTS:
        DATASET_RUN_PLOTS[figure](xr.open_dataset(smk.input.dataset), runs, smk.output.png,
                                  smk.output.pdf, f"{title}: broken elements in red")
    else:
        {**PLOTS, **DATASET_PLOTS}[figure](xr.open_dataset(smk.input.dataset),
                                           smk.output.png, smk.output.pdf)
    print("ok")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
