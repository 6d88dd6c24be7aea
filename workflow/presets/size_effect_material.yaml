# The quasi-brittle size effect at the scale of the issue (docs/materials.md): the concrete of
# scenes/concrete_beam.yaml in notched beams at D / l_ch = 0.05 ... 20 (l_ch = E G_F / f_t^2;
# G_F from 0.6 to 0.0015 N/mm on one geometry, 5 mm spacing, 20 facets over the depth), three
# seeds, beside the cohesive crack of the same beams solved without the lattice.
#   snakemake --cores 2 results/figures/size_effect_material_paper.png --configfile workflow/presets/size_effect_material.yaml
# (the target before --configfile). About 3 min.
sweeps:
  size_effect_material_paper:
    nx: [2]      # one value, unused: the size and the spacing set the nodes
    seeds: [1, 2, 3]
    vary: {element.fracture_energy: [0.6, 0.3, 0.1, 0.03, 0.01, 0.003, 0.0015]}
    figure: size_effect_material
    units: {length: mm, force: N}
    lattice: {kind: random, width: 400.0, height: 100.0, spacing: 5.0,
              notch: [[0.5, 0.0, 0.5, 0.2]]}
    element: {type: facet, youngs_modulus: 30000.0, poissons_ratio: 0.2, thickness: 50.0,
              threshold: 3.0, softening: linear, teeth: 40, fracture_area: projected,
              teeth_fit: stretch}
    loading: {mode: bending, span: 0.8, contact: 4.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
