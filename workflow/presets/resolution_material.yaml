# The resolution study on a material (issue 32): the shipped 40-disk packing kept at its size in
# millimetres (mean diameter 1 mm) and meshed at d/a = 4 ... 16 by facets with E, nu, f_t and
# G_F per phase, so that a finer mesh is the same sample, not a larger one (docs/granular.md).
#   snakemake --cores 2 results/figures/resolution_material.png --configfile workflow/presets/resolution_material.yaml
# (the target before --configfile). About 7 min on one core; the 16 run is 11977 nodes. The
# shipped beam's configuration: G_F over each facet's projected area, stretched teeth.
sweeps:
  resolution_material:
    nx: [2]
    seeds: [1]
    vary: {packing.diameter_nodes: [4, 6, 8, 12, 16]}
    figure: resolution
    units: {length: mm, force: N}
    packing: {file: scenes/packing_40.csv, lattice: fit}
    matrix: {fraction: 0.3}
    # a cement (E 10 GPa, f_t 3 MPa, G_F 0.01 N/mm), particles ten times stiffer that do not
    # break, particle-matrix interfaces a third as strong and a fifth as tough
    element: {type: facet, youngs_modulus: 10000.0, poissons_ratio: 0.2, thickness: 1.0,
              threshold: 3.0, fracture_energy: 0.01, softening: linear, teeth: 20,
              fracture_area: projected, teeth_fit: stretch}
    phases: {particle: {youngs_modulus: 100000.0, threshold: .inf},
             particle_matrix: {threshold: 1.0, fracture_energy: 0.002}}
    loading: {max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 10000000, stop_stress_ratio: 0.02}
    solver: {method: event}
