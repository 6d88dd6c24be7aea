# Figs. 10-11 at the paper's scale: about 5000 disks on about 1 million elements (sec. 6).
#   snakemake --cores 2 results/figures/force_network_paper.png --configfile workflow/presets/granular_paper.yaml
# (the target before --configfile). One packing per seed (about 25 s each), one compression
# equilibrium per point; scenes/granular_paper.yaml is the same sample for `lem run`.
sweeps:
  force_network_paper:
    nx: [640]          # ny = nx: 640 x 640 nodes, about 0.96 M elements after the pores
    seeds: [1, 2]
    figure: force_network
    packing: {particles: 5000, size_ratio: 1.5, small_fraction: 0.5}
    matrix: {fraction: 0.1}
    element: {threshold: .inf}
    phases: {particle: {stiffness: 10.0}}
    loading: {mode: compression, max_strain: 1.0e-3, steps: 1}
    solver: {method: cg}   # the exact model, as scenes/granular_paper.yaml
