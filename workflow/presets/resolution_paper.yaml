# The resolution study up to the paper's ~50 spacings per particle diameter (about 2500 nodes
# per particle): the shipped 40-disk packing at d/a = 4 ... 48, the finest the reference.
#   snakemake --cores 2 results/figures/resolution_paper.png --configfile workflow/presets/resolution_paper.yaml
# (the target before --configfile). The 48 run is about 300 x 350 nodes.
sweeps:
  resolution_paper:
    nx: [2]
    seeds: [1]
    vary: {packing.diameter_nodes: [4, 6, 8, 12, 16, 24, 32, 48]}
    figure: resolution
    packing: {file: scenes/packing_40.csv, lattice: fit}
    matrix: {fraction: 0.3}
    phases: {particle: {stiffness: 10.0}, particle_matrix: {threshold: 0.005}}
    loading: {max_strain: 0.03}
    failure: {rule: most-critical}
    solver: {method: event}
