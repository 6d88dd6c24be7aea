# Fig. 3 split into edges and bulk at the paper's sizes and disorders: N_x = 10 ... 320,
# alpha 0 ... 0.5, 8 seeds; cells and one-step rectangles (E only, about 40 s at 320^2).
#   snakemake --cores 2 results/figures/edges_paper.png --configfile workflow/presets/edges_paper.yaml
sweeps:
  edges_paper:
    nx: [10, 20, 40, 80, 160, 320]
    alpha: [0.0, 0.1, 0.3, 0.5]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
    vary: {lattice.periodic: [none, x, xy]}
    figure: edges
    element: {threshold: .inf}
    loading: {max_strain: 1.0e-4, steps: 1}
    solver: {method: linear}
