# The splitting test at a larger size: disks of D ~ 100 a cut from 120^2 lattices (their
# rectangles for the direct strength), alpha 0 and 0.3, 6 seeds, load along y and x, with
# and without 60 particles (event method; about 20 s a disk).
#   snakemake --cores 2 results/figures/brazilian_paper.png --configfile workflow/presets/brazilian_paper.yaml
sweeps:
  brazilian_paper:
    nx: [120]
    alpha: [0.0, 0.3]
    seeds: [1, 2, 3, 4, 5, 6]
    vary: {loading.mode: [tension, brazilian], loading.axis: [y, x], packing.particles: [0, 60]}
    figure: brazilian
    matrix: {fraction: 0.3}
    loading: {contact: 12.0, strip: 8.0, max_strain: 0.05}
    failure: {rule: most-critical}
    solver: {method: event}
