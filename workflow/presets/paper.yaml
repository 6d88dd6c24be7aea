# The paper-scale study, for a cluster:
#   snakemake --workflow-profile workflow/profiles/slurm --configfile workflow/presets/paper.yaml
# Replaces the lists of the default sweeps (Snakemake merges mappings, replaces lists).
defaults:
  loading: {steps: 1000}
sweeps:
  size:
    nx: [10, 20, 30, 40, 50, 60, 80, 100, 120, 150, 200, 250]
    seeds: [1]
  disorder:
    nx: [200]
    alpha: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  removal:
    nx: [200]
    beta: [0.0, 0.025, 0.05, 0.075, 0.1, 0.125, 0.15, 0.175, 0.2, 0.225, 0.25, 0.275, 0.3]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  notch:
    nx: [200]
