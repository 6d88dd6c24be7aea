"""Run one speed_accuracy case on one sample, timed (lem.studies.speed.timed_run).

Output: the run's netCDF with ``wall_time_median_s`` and ``wall_time_repeats_s`` in its attrs.
Params: ``scene`` (resolved), ``repeats``. Log: status and wall times.
"""

from lem import scene_from_dict, write_atomic
from lem.joblog import job_log
from lem.studies.speed import timed_run


def main(smk):
    ds, median, times = timed_run(scene_from_dict(smk.params.scene), repeats=smk.params.repeats)
    ds.attrs["wall_time_median_s"] = median
    ds.attrs["wall_time_repeats_s"] = times
    write_atomic(ds, smk.output[0])
    print(f"{ds.attrs['status']}; median {median:.4g} s of {times}")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
