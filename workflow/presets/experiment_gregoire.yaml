# A published test predicted at the scale of the issue (docs/experiments.md): Gregoire et al.'s
# (2013) 50 mm concrete beams notched to half their depth, their material as published
# (lem.reference.experiments), Petersson's bilinear softening, at 1.25 mm spacing (40 facets
# over the depth; the default sweep's 2.5 mm, 20), three seeds, the platen 2.5 mm wide as in the
# default, beside the measured band and the cohesive crack of the same material. About 2 min.
#   snakemake --cores 2 results/figures/experiment_gregoire_paper.png --configfile workflow/presets/experiment_gregoire.yaml
# (the target before --configfile).
sweeps:
  experiment_gregoire_paper:
    nx: [2]      # one value, unused: the size and the spacing set the nodes
    seeds: [1, 2, 3]
    figure: experiment
    units: {length: mm, force: N}
    lattice: {kind: random, width: 175.0, height: 50.0, spacing: 1.25,
              notch: [[0.5, 0.0, 0.5, 0.5]]}
    element: {type: facet, youngs_modulus: 37000.0, poissons_ratio: 0.21, thickness: 50.0,
              threshold: 3.9, fracture_energy: 0.1432, softening: bilinear, teeth: 40,
              fracture_area: projected, teeth_fit: stretch}
    loading: {mode: bending, span: 0.7142857142857143, contact: 2.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
