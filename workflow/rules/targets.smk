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
        # any name but a known one followed by its file's suffix: the pattern goes on after
        # the wildcard (".png"), so the lookahead tests the suffix, not the end of the string
        name=rf"(?!(?:{KNOWN})(?:\.|$))[^/]+",
    conda:
        "../envs/lem.yaml"
    shell:
        "false"
