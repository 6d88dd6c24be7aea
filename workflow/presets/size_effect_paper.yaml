# The size effect at the scale of the issue: geometrically similar notched beams of depth 16 to
# 128 rows (D = 13.9 ... 111 a, span 4 D, notch 0.2 D), alpha = 0.3, 10 seeds; event method.
#   snakemake --cores 2 results/figures/size_effect_paper.png --configfile workflow/presets/size_effect_paper.yaml
# (the target before --configfile). The 554 x 128 beams take about 9 s each.
sweeps:
  size_effect_paper:
    nx: [70, 139, 277, 554]
    aspect: 0.231
    alpha: [0.3]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
    figure: size_effect
    lattice: {notch: [[0.5, 0.0, 0.5, 0.2]]}
    loading: {mode: bending, max_strain: 0.1}
    failure: {rule: most-critical}
    solver: {method: event}
