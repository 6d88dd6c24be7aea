# The strength envelope at a larger size: 64^2 samples, alpha 0 and 0.3, 6 seeds, seven
# pressures (the exact model, about a minute a run).
#   snakemake --cores 2 results/figures/confinement_paper.png --configfile workflow/presets/confinement_paper.yaml
sweeps:
  confinement_paper:
    nx: [64]
    alpha: [0.0, 0.3]
    seeds: [1, 2, 3, 4, 5, 6]
    vary: {loading.confinement: [0.0, 0.0005, 0.001, 0.002, 0.003, 0.004, 0.006]}
    figure: confinement
    loading: {mode: compression, max_strain: 0.04, steps: 200}
    failure: {stop_stress_ratio: 0.3}   # past the peak, stop at 30 % of it (config.yaml)
    solver: {method: cg}
