rule pack_disks:
    """One disk packing (lem.geometry.packing), shared by every point that uses it."""
    output:
        "results/packings/{digest}.nc",
    log:
        "logs/pack_disks/{digest}.log",
    benchmark:
        "results/benchmarks/pack_disks/{digest}.tsv"
    params:
        spec=lambda w: PACKINGS[w.digest],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/pack_disks.py"


rule run_point:
    """One sweep point (nx, alpha, beta, varied keys, seed): its lem run, written atomically."""
    input:
        packing=point_packing,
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
