"""Run the points of one chunk (lem.studies.batch.run_points) in this one process.

Inputs: the chunk's packing files. Output: the chunk's manifest (its points' cache files, one
per line), written once every point is in the cache. Params: ``tasks`` (each point's resolved
scene, cache file and packing file), ``code`` (the sources' hash). Log: a line per point.
"""

from lem.joblog import job_log
from lem.studies.batch import run_points, write_manifest


def main(smk):
    tasks = list(smk.params.tasks)
    ran = run_points(tasks)
    write_manifest(smk.output[0], tasks)
    print(f"{ran} of {len(tasks)} points ran, the others were cached")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
