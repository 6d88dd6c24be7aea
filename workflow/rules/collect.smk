rule collect_sweep:
    """All points of a sweep -> one xarray Dataset (dims nx, alpha, beta, varied keys, seed)."""
    input:
        sweep_runs,
    output:
        "results/{sweep}.nc",
    log:
        "logs/collect_sweep/{sweep}.log",
    benchmark:
        "results/benchmarks/collect_sweep/{sweep}.tsv"
    params:
        sweep=lambda w: config["sweeps"][w.sweep],
        defaults=config.get("defaults") or {},
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/collect_sweep.py"
