# The two DEMs against the LEM at the paper's scale (sec. 6: "about 5000 particles"): one
# packing of 5000 disks, matrix fraction 0.05, the LEM (1.23 M dofs, auto's Newton), the
# bonded-particle and the pair-wise cohesive DEM, each LAMMPS run on MPI on both cores
# (solver.processes 2: mpirun -np 2 lmp; the LEM notes the key unused). The sweep's name is the
# default pipeline's, so these keys replace its small ones. solver.tol 1e-6: at 5000 disks the
# bonded DEM's residual (a maximum over 15 000 dofs) stalled at 2e-7 after 2e6 damped steps
# (40 min) at the default 1e-8 (raised to 1e-7); at 30-400 disks its forces agree with our
# solve to 1e-4 at either (docs/beam-particle.md).
# Run once (this machine, 2 cores): 6 min 25 s from empty; LEM 23 s, bonded DEM 112 s (80 000
# steps), pair-wise DEM 235 s (160 000 steps); Pearson against the LEM 0.873 and 0.939.
#   snakemake --cores 2 results/figures/dem_variants.png --configfile workflow/presets/dem_paper.yaml
sweeps:
  dem_variants:
    nx: [640]
    seeds: [1]
    vary: {matrix.fraction: [0.05], model.type: [lattice, dem, cohesive-dem]}
    figure: dem_variants
    packing: {particles: 5000}
    element: {type: beam, ratio: 0.3, poisson: 0.0, threshold: .inf}
    phases: {particle: {modulus: 10.0}}
    loading: {mode: compression, max_strain: 1.0e-4, steps: 1}
    solver: {method: auto, processes: 2, tol: 1.0e-6}
