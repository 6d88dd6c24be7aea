# Speed against accuracy: every case of config["speed_accuracy"] on every (nx, seed),
# timed, then compared with the reference run of the same sample.

rule run_speed_case:
    """One case on one sample, timed. threads: 2 keeps any other job off the machine while it
    runs, so that the wall times are not a neighbour's."""
    output:
        "results/runs/speed_accuracy/{case}/nx~{nx}/seed~{seed}.nc",
    log:
        "logs/run_speed_case/{case}/nx~{nx}/seed~{seed}.log",
    benchmark:
        "results/benchmarks/run_speed_case/{case}/nx~{nx}/seed~{seed}.tsv"
    params:
        scene=speed_scene,
        code=SOURCE_HASH,
        repeats=lambda w: 1 if lem.studies.speed.is_reference(w.case) else 3,
    threads: 2
    resources:
        mem_mb=point_mem_mb,
        runtime=lambda w: 10 + int(2e-5 * speed_scene(w)["loading"]["steps"] * int(w.nx) ** 2),
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/run_speed_case.py"


rule collect_speed:
    """Every case and the reference -> results/speed_accuracy.nc, and the Pareto fronts."""
    input:
        speed_runs,
    output:
        dataset="results/speed_accuracy.nc",
        table="results/speed_accuracy.md",
    log:
        "logs/collect_speed.log",
    benchmark:
        "results/benchmarks/collect_speed.tsv"
    params:
        section=SPEED,
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/collect_speed.py"


rule plot_speed:
    """Log-log wall time against error, one curve per method and size."""
    input:
        "results/speed_accuracy.nc",
    output:
        png="results/figures/speed_accuracy.png",
        pdf="results/figures/speed_accuracy.pdf",
    log:
        "logs/plot_speed.log",
    benchmark:
        "results/benchmarks/plot_speed.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/plot_speed.py"
