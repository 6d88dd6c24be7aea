"""Plot a sweep (lem.studies.figures: the sweep's ``figure``).

Inputs: ``dataset`` (results/{sweep}.nc), ``runs`` (the point files, read for the figures that
draw them), ``predictions`` (a calibration's, lem.studies.calibrate). Outputs: ``png``,
``pdf``. Params: ``figure``, a key of lem.studies.figures.FIGURES.
"""

import xarray as xr

from lem.joblog import job_log
from lem.studies.figures import FIGURES, draw
from lem.studies.runs import load_runs


def main(smk):
    figure = smk.params.figure
    runs = list(load_runs(smk.input.runs, smk.input.runs).values()) if FIGURES[figure].runs \
        else []
    predictions = None
    if FIGURES[figure].predictions:
        with xr.open_dataset(smk.input.predictions[0]) as ds:
            predictions = ds.load()
    with xr.open_dataset(smk.input.dataset) as ds:
        draw(figure, ds.load(), runs, smk.output.png, smk.output.pdf,
             f"sweep '{smk.wildcards.sweep}'", predictions)
    print("ok")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
