# The strength envelope of a cemented granular sample at paper scale (the default pipeline's
# sweep of the same name is 16^2, 4 particles, 2 seeds, three pressures): 24^2, 6 particles 10x
# stiffer than the cement, weak interfaces, matrix fraction 0.6, four pressures, 3 seeds, the
# exact model (cg with its Newton hand-over) at 2000 steps (1200 left a 1.7 % step overshoot).
# Run once: 17.5 min (one network: its 12 points in one process), 11 of 12 converged, slope
# 0.85 +- 0.36 (docs/running.md).
#   snakemake --cores 2 results/figures/confinement_granular.png --configfile workflow/presets/confinement_granular.yaml
sweeps:
  confinement_granular:
    nx: [24]
    alpha: [0.2]
    seeds: [1, 2, 3]
    vary: {loading.confinement: [0.0, 0.001, 0.002, 0.004]}
    figure: confinement
    packing: {particles: 6}
    matrix: {fraction: 0.6}
    phases: {particle: {stiffness: 10.0}, particle_matrix: {threshold: 0.005}}
    loading: {mode: compression, max_strain: 0.04, steps: 2000}
    failure: {rule: most-critical, stop_stress_ratio: 0.3}   # as config.yaml's
    solver: {method: cg, max_iter: 5000}
