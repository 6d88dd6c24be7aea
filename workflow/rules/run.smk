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


rule run_chunk:
    """The points of one sweep on one network (every seed, every value of the keys that do
    not change the network), in one process; each point's result goes to the cache as soon
    as it is done (lem.studies.batch), and a rerun runs only the points not there."""
    input:
        packings=chunk_packings,
    output:
        "results/chunks/{sweep}/{chunk}.txt",
    log:
        "logs/run_chunk/{sweep}/{chunk}.log",
    benchmark:
        "results/benchmarks/run_chunk/{sweep}/{chunk}.tsv"
    params:
        tasks=chunk_tasks,
        code=SOURCE_HASH,
    threads: chunk_threads
    resources:
        mem_mb=chunk_mem_mb,
        runtime=chunk_runtime,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/run_chunk.py"


rule link_point:
    """One sweep point's run file (the lem.result contract): a hard link to its cached result
    (a copy where the filesystem has no links)."""
    input:
        point_chunk,
    output:
        "results/runs/{sweep}/{point}.nc",
    log:
        "logs/link_point/{sweep}/{point}.log",
    benchmark:
        "results/benchmarks/link_point/{sweep}/{point}.tsv"
    params:
        cached=point_cached,
    conda:
        "../envs/lem.yaml"
    shell:
        "ln -f {params.cached} {output} 2> {log} || cp {params.cached} {output} 2>> {log}"
