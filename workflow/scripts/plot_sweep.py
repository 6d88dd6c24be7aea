"""Plot a sweep.

Inputs: ``dataset`` (results/{sweep}.nc), ``runs`` (the point files, for crack figures).
Outputs: ``png``, ``pdf``. Params: ``figure``: cracks (Fig. 5) or a key of lem.studies.plotting.PLOTS.
"""

import xarray as xr

from lem.joblog import job_log
from lem.studies.plotting import PLOTS, plot_cracks


def main(smk):
    if smk.params.figure == "cracks":
        runs = [xr.open_dataset(path).load() for path in smk.input.runs]
        plot_cracks(runs, smk.output.png, smk.output.pdf,
                    f"sweep '{smk.wildcards.sweep}': broken elements in red")
    else:
        PLOTS[smk.params.figure](xr.open_dataset(smk.input.dataset), smk.output.png,
                                 smk.output.pdf)
    print("ok")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
