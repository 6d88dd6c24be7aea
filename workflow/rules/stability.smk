# Stability map: every failure mode of lem.studies.stability, one job each, then the map.

import lem.studies.stability

STABILITY_MODES = list(lem.studies.stability.MODES)


wildcard_constraints:
    mode="|".join(STABILITY_MODES),


rule run_stability_mode:
    """All cells (method x parameter value) of one failure mode, classified."""
    output:
        "results/runs/stability/{mode}.nc",
    log:
        "logs/run_stability_mode/{mode}.log",
    benchmark:
        "results/benchmarks/run_stability_mode/{mode}.tsv"
    params:
        code=SOURCE_HASH,
    threads: 1
    resources:
        mem_mb=600,
        runtime=30,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/run_stability_mode.py"


rule plot_stability:
    """The map: one panel per mode, methods x values coloured by outcome."""
    input:
        expand("results/runs/stability/{mode}.nc", mode=STABILITY_MODES),
    output:
        png="results/figures/stability_map.png",
        pdf="results/figures/stability_map.pdf",
    log:
        "logs/plot_stability.log",
    benchmark:
        "results/benchmarks/plot_stability.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/plot_stability.py"
