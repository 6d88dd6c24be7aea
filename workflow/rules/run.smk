rule run_point:
    """One sweep point (nx, alpha, beta, varied keys, seed): its lem run, written atomically."""
    output:
        "results/runs/{sweep}/{point}.nc",
    log:
        "logs/run_point/{sweep}/{point}.log",
    benchmark:
        "results/benchmarks/run_point/{sweep}/{point}.tsv"
    params:
        scene=point_scene,
        code=SOURCE_HASH,
    threads: 1
    resources:
        mem_mb=point_mem_mb,
        runtime=point_runtime,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/run_point.py"
