# The LEM against the beam-particle model at the paper's scale (sec. 6-7): about 5000 disks,
# about 1 million lattice beams, two matrix contents, one compression equilibrium each.
#   snakemake --cores 2 results/figures/models_paper.png --configfile workflow/presets/models_paper.yaml
# (the target before --configfile). LAMMPS's DEM is left out here: 82 s for 400 disks
# (320 000 damped steps), about an hour extrapolated to 5000; add dem to model.type to run it.
sweeps:
  models_paper:
    nx: [640]
    seeds: [1]
    vary: {matrix.fraction: [0.05, 0.5], model.type: [lattice, beam-particle]}
    figure: models
    packing: {particles: 5000}
    element: {type: beam, modulus: 1.0, ratio: 0.3, poisson: 0.0, threshold: .inf}
    phases: {particle: {modulus: 10.0}}
    loading: {mode: compression, max_strain: 1.0e-4, steps: 1}
    solver: {method: linear}   # strain 1e-4: far below buckling (the run notes it)
