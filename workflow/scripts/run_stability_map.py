"""Run every failure mode of the stability map in this one process
(lem.studies.batch.run_stability_modes).

Output: the map's manifest (its modes' cache files). Params: ``tasks`` (each mode's name and
cache file), ``code``. Log: the outcomes of each mode.
"""

from lem.joblog import job_log
from lem.studies.batch import run_stability_modes, write_manifest


def main(smk):
    tasks = list(smk.params.tasks)
    ran = run_stability_modes(tasks)
    write_manifest(smk.output[0], tasks)
    print(f"{ran} of {len(tasks)} modes ran, the others were cached")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
