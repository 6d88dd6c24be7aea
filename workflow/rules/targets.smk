# A target that names no sweep (results/<name>.nc, results/figures/<name>.png|pdf): refused
# while the DAG is built, with the list of sweeps, instead of "no rule to produce" it.

KNOWN = "|".join([*SWEEPS, *lem.studies.sweep.OUTPUT_NAMES])


rule unknown_target:
    """Never runs: its input function raises (common.smk no_such_sweep)."""
    input:
        no_such_sweep,
    output:
        "results/{name}.nc",
        "results/figures/{name}.png",
        "results/figures/{name}.pdf",
    log:
        "logs/unknown_target/{name}.log",
    benchmark:
        "results/benchmarks/unknown_target/{name}.tsv"
    wildcard_constraints:
        # a known name followed by its file's suffix (the pattern goes on after the wildcard,
        # so "$" would never follow it: every target matched, and Snakemake printed this
        # rule's error for every real one before discarding it)
        name=rf"(?!(?:{KNOWN})(?:\.|$))[^/]+",
    conda:
        "../envs/lem.yaml"
    shell:
        "false"
