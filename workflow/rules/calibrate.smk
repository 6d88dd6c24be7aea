# Calibration (lem.studies.calibrate): a calibrate sweep's dataset holds the fit; this job runs
# the lattice at the fitted values, at the fitted size and at the predicted ones.

rule predict_calibration:
    """The lattice at the fitted f_t and G_F: the fitted test and the other sizes, each with
    two probes for the prediction's standard error, in one job."""
    input:
        "results/{sweep}.nc",
    output:
        "results/predictions/{sweep}.nc",
    log:
        "logs/predict_calibration/{sweep}.log",
    benchmark:
        "results/benchmarks/predict_calibration/{sweep}.tsv"
    params:
        sweep=lambda w: config["sweeps"][w.sweep],
        defaults=DEFAULTS,
        code=SOURCE_HASH,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/lem.yaml"
    script:
        "../scripts/predict_calibration.py"
