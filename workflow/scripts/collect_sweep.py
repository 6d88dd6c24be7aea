"""Collect a sweep.

Inputs: the run files of every point, in ``lem.sweep.points`` order. Output:
``results/{sweep}.nc``. Params: ``sweep`` (that sweep's config), ``defaults`` (the scene).
"""

from lem.result import load_runs, write_atomic
from lem.sweep import collect, points


def main(smk):
    sweep = dict(smk.params.sweep)
    runs = load_runs(points(sweep), smk.input)
    name = smk.wildcards.sweep
    out = collect(name, sweep, dict(smk.params.defaults), runs)
    write_atomic(out, smk.output[0])
    with open(smk.log[0], "w") as log:
        log.write(f"{name}: {len(runs)} points, {int((out.converged == 0).sum())} unconverged\n")


main(snakemake)  # noqa: F821
