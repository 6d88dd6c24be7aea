"""Run every cell of one stability mode (lem.studies.stability.run_mode) and write it atomically.
Output: results/runs/stability/{mode}.nc. Log: the outcomes."""

from lem.atomic import write_atomic
from lem.joblog import job_log
from lem.studies.stability import run_mode


def main(smk):
    ds = run_mode(smk.wildcards.mode)
    write_atomic(ds, smk.output[0])
    print(ds.outcome.to_pandas().to_string())


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
