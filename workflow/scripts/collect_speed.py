"""Collect the speed_accuracy runs.

Inputs: every case's run and the reference's, in lem.studies.speed order (speed.smk). Outputs:
``dataset`` (results/speed_accuracy.nc), ``table`` (the Pareto fronts, markdown).
Params: ``section`` (config["speed_accuracy"]).
"""

from lem.joblog import job_log
from lem.atomic import write_atomic
from lem.studies.runs import load_runs
from lem.studies.speed import collect_speed, front_table, run_keys


def main(smk):
    section = dict(smk.params.section)
    runs = load_runs(run_keys(section), smk.input)
    out = collect_speed(section, runs)
    write_atomic(out, smk.output.dataset)
    table = front_table(out)
    with open(smk.output.table, "w") as f:
        f.write(table)
    print(table)


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
