# A mixed-mode test predicted at the scale of the issue (docs/experiments.md): concrete beams
# notched to a quarter of their depth 50 mm off mid-span, as Garcia-Alvarez, Gettu & Carol
# (2012) analyse them, their material as published (lem.reference.experiments), Petersson's
# bilinear softening, at 2.5 mm spacing (32 facets over the depth; the default sweep's 5 mm,
# 16), three seeds, a 2.5 mm platen, beside the measured band. About 2 min.
#   snakemake --cores 2 results/figures/experiment_garcia_paper.png --configfile workflow/presets/experiment_garcia.yaml
# (the target before --configfile).
sweeps:
  experiment_garcia_paper:
    nx: [2]      # one value, unused: the size and the spacing set the nodes
    seeds: [1, 2, 3]
    figure: experiment
    units: {length: mm, force: N}
    lattice: {kind: random, width: 250.0, height: 80.0, spacing: 2.5,
              notch: [[0.3, 0.0, 0.3, 0.25]]}
    element: {type: facet, youngs_modulus: 33800.0, poissons_ratio: 0.2, thickness: 50.0,
              threshold: 3.5, fracture_energy: 0.1252, softening: bilinear, teeth: 40,
              fracture_area: projected, teeth_fit: stretch}
    loading: {mode: bending, span: 0.8, contact: 1.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
