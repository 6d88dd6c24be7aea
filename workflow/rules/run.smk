rule run_point:
    """One sweep point (sweep, nx, alpha, beta, seed): its lem run, written atomically."""
    output:
        "results/runs/{sweep}/nx~{nx}/alpha~{alpha}/beta~{beta}/seed~{seed}.nc",
    log:
        "logs/run_point/{sweep}/nx~{nx}/alpha~{alpha}/beta~{beta}/seed~{seed}.log",
    benchmark:
        "results/benchmarks/run_point/{sweep}/nx~{nx}/alpha~{alpha}/beta~{beta}/seed~{seed}.tsv"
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
