# The figures shipped in docs/figures/ (README and docs show them), regenerated from a run's
# results by one command: `snakemake --cores 2 ship_figures` (then commit docs/figures/).
# The default sweeps' figures, the chart and the map; docs/figures/speed_accuracy_beam.png
# comes from workflow/presets/beam_speed.yaml, docs/figures/confinement_granular.png from
# workflow/presets/confinement_granular.yaml (the default sweep of that name is its small version),
# docs/figures/dem_variants_paper.png from workflow/presets/dem_paper.yaml (results/figures/
# dem_variants.png of that run, copied under this name), docs/figures/brazilian_material_paper.png
# from workflow/presets/brazilian_material.yaml, docs/figures/experiment_garcia_paper.png from
# workflow/presets/experiment_garcia.yaml, docs/figures/resolution_material_paper.png from
# workflow/presets/resolution_material.yaml.

SHIPPED = [s for s in ("size", "notch", "disorder", "removal", "beam", "fuse", "bursts",
                       "spring_vs_beam", "granular", "force_network", "notch_granular",
                       "models", "dem_variants", "models_failure", "size_effect", "size_effect_material",
                       "experiment_gregoire", "experiment_garcia", "calibrate_gregoire", "confinement", "edges",
                       "lattices", "brazilian", "brazilian_material", "grains_image", "resolution") if s in SWEEPS]
SHIPPED += ["speed_accuracy"] if SPEED else []
SHIPPED += ["stability_map"] if config.get("stability_map", True) else []


rule ship_figures:
    """Copy the shipped figures from results/figures/ into docs/figures/."""
    input:
        expand("results/figures/{name}.png", name=SHIPPED),
    output:
        expand("docs/figures/{name}.png", name=SHIPPED),
    log:
        "logs/ship_figures.log",
    benchmark:
        "results/benchmarks/ship_figures.tsv"
    conda:
        "../envs/lem.yaml"
    shell:
        "for f in {input}; do cp $f docs/figures/; done 2> {log}"
