# Fig. 3 on the triangular and random lattices at the paper's sizes: N_x = 10 ... 160, 8
# seeds, uniform and Voronoi springs (event method; about a minute at 160^2).
#   snakemake --cores 2 results/figures/lattices_paper.png --configfile workflow/presets/lattices_paper.yaml
sweeps:
  lattices_paper:
    nx: [10, 20, 40, 80, 160]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
    vary: {lattice.kind: [triangular, random], element.stiffness_scaling: [uniform, voronoi]}
    figure: lattices
    failure: {rule: most-critical}
    solver: {method: event}
