rule plot_sweep:
    """Figure of a sweep: its ``figure`` of lem.studies.figures (curves, cracks, ...)."""
    input:
        dataset="results/{sweep}.nc",
        runs=sweep_runs,
        predictions=calibration_predictions,
    output:
        png="results/figures/{sweep}.png",
        pdf="results/figures/{sweep}.pdf",
    log:
        "logs/plot_sweep/{sweep}.log",
    benchmark:
        "results/benchmarks/plot_sweep/{sweep}.tsv"
    params:
        figure=lambda w: config["sweeps"][w.sweep].get("figure", "curves"),
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/plot_sweep.py"
