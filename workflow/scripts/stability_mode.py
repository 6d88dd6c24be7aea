"""Run every cell of one stability mode (lem.stability.run_mode) and write it atomically.
Output: results/runs/stability/{mode}.nc. Log: the outcomes."""

from lem.result import write_atomic
from lem.stability import run_mode


def main(smk):
    ds = run_mode(smk.wildcards.mode)
    write_atomic(ds, smk.output[0])
    with open(smk.log[0], "w") as log:
        log.write(ds.outcome.to_pandas().to_string() + "\n")


main(snakemake)  # noqa: F821
