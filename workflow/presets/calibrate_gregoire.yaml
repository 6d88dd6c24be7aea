# Calibration at the scale of the issue (docs/experiments.md): the facets' f_t and G_F fitted
# by least squares to Gregoire et al.'s (2013) 50 mm concrete beams notched to half their depth
# (the measured load-CMOD band, lem.reference.experiments) over a 3 x 3 design grid of lattice
# runs at 2.5 mm spacing (the experiment sweep's), two seeds, then the 100 mm beam predicted
# with the fitted values (predict_scales: 2; 4, the 200 mm beam, costs about 7 min a run here).
#   snakemake --cores 2 results/figures/calibrate_gregoire_paper.png --configfile workflow/presets/calibrate_gregoire.yaml
# (the target before --configfile).
sweeps:
  calibrate_gregoire_paper:
    nx: [2]      # one value, unused: the size and the spacing set the nodes
    seeds: [1, 2]
    figure: calibrate
    calibrate: {predict_scales: [2.0]}
    vary: {element.threshold: [2.0, 2.75, 3.5], element.fracture_energy: [0.035, 0.065, 0.115]}
    units: {length: mm, force: N}
    lattice: {kind: random, width: 175.0, height: 50.0, spacing: 2.5,
              notch: [[0.5, 0.0, 0.5, 0.5]]}
    element: {type: facet, youngs_modulus: 37000.0, poissons_ratio: 0.21, thickness: 50.0,
              softening: bilinear, teeth: 40, fracture_area: projected, teeth_fit: stretch}
    loading: {mode: bending, span: 0.7142857142857143, contact: 1.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
