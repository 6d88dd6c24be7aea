"""Collect a sweep.

Inputs: the run files of every point, in ``lem.studies.sweep.points`` order. Output:
``results/{sweep}.nc``. Params: ``sweep`` (that sweep's config), ``defaults`` (the scene).
"""

from lem.joblog import job_log
from lem.atomic import write_atomic
from lem.studies.runs import load_runs
from lem.studies.sweep import collect, points


def main(smk):
    sweep = dict(smk.params.sweep)
    runs = load_runs(points(sweep), smk.input)
    name = smk.wildcards.sweep
    out = collect(name, sweep, dict(smk.params.defaults), runs)
    write_atomic(out, smk.output[0])
    print(f"{name}: {len(runs)} points, {int((out.converged == 0).sum())} unconverged")


with job_log(snakemake.log[0]):  # noqa: F821
    main(snakemake)  # noqa: F821
