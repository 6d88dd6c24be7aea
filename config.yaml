# lem workflow config: `snakemake --cores 2` runs every sweep below.
# defaults: the scene every sweep starts from (keys and allowed values: `lem --help`).
# sweeps: name -> lists nx (ny = aspect nx, aspect 1 unless set), seeds, alpha and beta
# (default [0.0]); vary: {section.key:
# [values]} for any other scene key (each a dim of the dataset, e.g. vary:
# {element.threshold_spread: [0, 0.3]}; named without the section unless two sections share the
# name: matrix.fraction -> matrix_fraction); figure (lem.studies.figures): curves | cracks |
# beam | fuse | bursts | spring_vs_beam | granular | force_network | granular_cracks | models |
# dem_variants | size_effect | size_effect_material | experiment | calibrate | confinement |
# brazilian | brazilian_material | edges | lattices | resolution | models_failure; and
# any scene keys to override for that sweep, in the scene's nested form (a sweep varying
# element.type gives each family its own element keys). A point's lattice.seed is its seed
# value, and so is its packing.seed unless the sweep sets one (each seed a new packing; its
# alphas share it). Validated against
# workflow/schemas/config.schema.yaml before any job runs.
defaults:
  element: {type: spring, threshold: 0.01}
  loading: {mode: tension, axis: y, grips: frictionless, max_strain: 0.02, steps: 200}
  failure: {rule: all-above}
  solver: {method: auto, tol: 1.0e-8}

sweeps:
  size:        # Fig. 3: E and sigma_Y versus N_x, regular lattice
    nx: [10, 20, 30, 40, 60, 80, 120, 160]
    seeds: [1]   # the regular lattice has no randomness: one seed is the whole story
  disorder:    # Fig. 6: versus alpha at fixed N_x
    nx: [50]
    alpha: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  removal:     # Fig. 7: versus beta at fixed N_x
    nx: [50]
    beta: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  notch:       # Fig. 5: crack of a doubly notched sample, regular against irregular mesh
    nx: [80]
    alpha: [0.0, 0.3]
    seeds: [1]
    figure: cracks
    lattice: {notch: [[0.0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]}
  beam:        # sec. 3.2: beam lattice E and nu against C_r, eq. 10 and the corrected eq. 11
    nx: [30]
    seeds: [1]
    vary: {element.theory: [euler-bernoulli, timoshenko], element.ratio: [0.1, 0.2, 0.3, 0.4, 0.5]}
    figure: beam
    element: {type: beam, threshold: .inf}
    loading: {steps: 2, max_strain: 1.0e-4}
    solver: {method: linear}
  fuse:        # sec. 3: fuse network conductivity against beta, EMT, percolation threshold
    nx: [30]
    beta: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    seeds: [1, 2]
    figure: fuse
    element: {type: fuse, threshold: 0.01, threshold_spread: 0.5}
    loading: {max_strain: 0.1}
    failure: {rule: most-critical}
  bursts:      # fracture statistics: burst sizes of the random fuse network (Herrmann & Roux)
    nx: [40]
    seeds: [1, 2, 3, 4, 5, 6]
    figure: bursts
    element: {type: fuse, threshold: 0.01, threshold_spread: 0.9}
    loading: {max_strain: 0.2}
    failure: {rule: most-critical}
  spring_vs_beam:   # sec. 3.2 (Topin 2008): do springs and beams converge with threshold disorder?
    nx: [30]
    seeds: [1, 2]
    vary: {element.type: [spring, beam], element.threshold_spread: [0.0, 0.3, 0.6, 0.9]}
    figure: spring_vs_beam
    # the same axial stiffness k = E_b C_r^2 a and rupture force for both families
    # (event: the small-displacement model; auto's error estimate for it is 1.1 %, docs/solvers.md)
    element: {stiffness: 0.09, ratio: 0.3, threshold: 0.001}
    loading: {max_strain: 0.1}
    failure: {rule: most-critical}
    solver: {method: event}
  granular:    # sec. 5.3-6: E, sigma_Y and contact-force statistics against the matrix content
    nx: [60]
    alpha: [0.2]
    seeds: [1, 2]
    # element.stiffness is the matrix's (and the interfaces'): k_p / k_m = 1 and 10
    vary: {matrix.fraction: [0.1, 0.3, 0.6, 1.0], element.stiffness: [1.0, 0.1]}
    figure: granular
    packing: {particles: 30}
    element: {threshold: 0.005, threshold_spread: 0.3}
    phases: {particle: {stiffness: 1.0, threshold: 0.05}, particle_matrix: {threshold: 0.003},
             particle_particle: {threshold: 0.003}}
    loading: {mode: compression, max_strain: 0.03, steps: 100}
    solver: {method: linear}
  force_network:   # Figs. 10-11: normal force network and force densities in compression
    nx: [200]
    seeds: [1, 2, 3]
    figure: force_network
    packing: {particles: 400}
    matrix: {fraction: 0.1}
    element: {threshold: .inf}
    phases: {particle: {stiffness: 10.0}}
    loading: {mode: compression, max_strain: 1.0e-3, steps: 1}
    solver: {method: linear}
  notch_granular:  # Fig. 8: notched sample with stiff inclusions, regular vs irregular mesh
    nx: [80]
    alpha: [0.0, 0.3]
    seeds: [1, 2, 3, 4, 5, 6]
    vary: {packing.particles: [0, 40]}   # without particles (Fig. 5) and with them
    figure: granular_cracks
    lattice: {notch: [[0.0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]}
    matrix: {fraction: 1.0}
    element: {threshold_spread: 0.2}
    phases: {particle: {stiffness: 10.0, threshold: 0.1}}
  models:          # sec. 6-7: the LEM against the beam-particle model and LAMMPS's two DEMs
    nx: [60]
    seeds: [1, 2]
    # element.modulus is the binder's and the bonds' (particles 10): k_p / k_m = 10 and 1
    vary: {matrix.fraction: [0.05, 0.2, 0.5, 1.0], element.modulus: [1.0, 10.0],
           model.type: [lattice, beam-particle, dem, cohesive-dem]}
    figure: models
    packing: {particles: 40}
    # beams everywhere: the LEM's lattice beams (particles of modulus 10), the bonds' beams
    element: {type: beam, ratio: 0.3, poisson: 0.0, threshold: .inf}
    phases: {particle: {modulus: 10.0}}
    loading: {mode: compression, max_strain: 1.0e-4, steps: 1}
  dem_variants:    # sec. 6: which DEM the paper's Pearson 0.9 and 60 % weak forces describe
    nx: [60]
    seeds: [1, 2, 3, 4, 5, 6]
    vary: {matrix.fraction: [0.05, 0.2], model.type: [lattice, dem, cohesive-dem]}
    figure: dem_variants
    packing: {particles: 40}
    element: {type: beam, ratio: 0.3, poisson: 0.0, threshold: .inf}   # as models (k_p/k_m 10)
    phases: {particle: {modulus: 10.0}}
    loading: {mode: compression, max_strain: 1.0e-4, steps: 1}
  size_effect:     # three-point bending of geometrically similar notched beams (docs/running.md)
    nx: [35, 70, 139, 277]
    aspect: 0.231    # N_y / N_x: depth D = sqrt(3)/2 N_y = 6.9 ... 55 a, span S = 0.8 (N_x - 1) = 4 D
    alpha: [0.3]
    seeds: [1, 2, 3, 4, 5, 6]
    figure: size_effect
    lattice: {notch: [[0.5, 0.0, 0.5, 0.2]]}   # from the supports' face, 0.2 of the depth
    loading: {mode: bending, max_strain: 0.1}   # deflection / span; the run ends at failure
    failure: {rule: most-critical}
    solver: {method: event}
  size_effect_material:   # the quasi-brittle size effect (docs/materials.md): notched beams of
    nx: [2]                 # scenes/concrete_beam.yaml's concrete at D / l_ch 0.05 ... 8 (by G_F;
    seeds: [1]              # nx: one value, unused: the size and spacing set the nodes); beside
    # them the cohesive crack of the same beams, solved without the lattice. Paper scale:
    # workflow/presets/size_effect_material.yaml (5 mm, D / l_ch to 20, 3 seeds)
    vary: {element.fracture_energy: [0.6, 0.1, 0.015, 0.00375]}
    figure: size_effect_material
    units: {length: mm, force: N}
    lattice: {kind: random, width: 400.0, height: 100.0, spacing: 10.0,
              notch: [[0.5, 0.0, 0.5, 0.2]]}
    element: {type: facet, youngs_modulus: 30000.0, poissons_ratio: 0.2, thickness: 50.0,
              threshold: 3.0, softening: linear, teeth: 40, fracture_area: projected,
              teeth_fit: stretch}
    loading: {mode: bending, span: 0.8, contact: 2.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
  experiment_gregoire:   # a published test predicted (docs/experiments.md): Gregoire et al.'s
    nx: [2]                # (2013) 50 mm concrete beams notched to half their depth, their
    seeds: [1, 2]          # material as published (lem.reference.experiments), Petersson's
    # bilinear softening, loaded by a 2.5 mm rigid platen (the roller); the measured band, the
    # lattice and the cohesive crack of the same material. Paper scale:
    # workflow/presets/experiment_gregoire.yaml (1.25 mm, 3 seeds)
    figure: experiment
    units: {length: mm, force: N}
    lattice: {kind: random, width: 175.0, height: 50.0, spacing: 2.5,
              notch: [[0.5, 0.0, 0.5, 0.5]]}
    element: {type: facet, youngs_modulus: 37000.0, poissons_ratio: 0.21, thickness: 50.0,
              threshold: 3.9, fracture_energy: 0.1432, softening: bilinear, teeth: 40,
              fracture_area: projected, teeth_fit: stretch}
    loading: {mode: bending, span: 0.7142857142857143, contact: 1.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
  experiment_garcia:   # a mixed-mode test predicted (docs/experiments.md): the beams notched
    nx: [2]              # to a quarter of their depth 50 mm off mid-span that Garcia-Alvarez,
    seeds: [1]           # Gettu & Carol (2012) analyse, their material as published; no
    # cohesive crack beside them (it cracks at mid-span). Paper scale:
    # workflow/presets/experiment_garcia.yaml (2.5 mm, 3 seeds)
    figure: experiment
    units: {length: mm, force: N}
    lattice: {kind: random, width: 250.0, height: 80.0, spacing: 5.0,
              notch: [[0.3, 0.0, 0.3, 0.25]]}
    element: {type: facet, youngs_modulus: 33800.0, poissons_ratio: 0.2, thickness: 50.0,
              threshold: 3.5, fracture_energy: 0.1252, softening: bilinear, teeth: 40,
              fracture_area: projected, teeth_fit: stretch}
    loading: {mode: bending, span: 0.8, contact: 1.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
  calibrate_gregoire:   # calibration (docs/experiments.md): the facets' f_t and G_F fitted by
    nx: [2]              # least squares to Gregoire et al.'s 50 mm beams (the sweep above's
    seeds: [1]           # test) over a 3 x 3 design grid of lattice runs at 5 mm, then the
    # 100 mm beam (predict_scales: 2) predicted with the fitted values and its standard error.
    # Paper scale: workflow/presets/calibrate_gregoire.yaml (2.5 mm, 2 seeds)
    figure: calibrate
    calibrate: {predict_scales: [2.0]}
    vary: {element.threshold: [2.0, 2.75, 3.5], element.fracture_energy: [0.035, 0.065, 0.115]}
    units: {length: mm, force: N}
    lattice: {kind: random, width: 175.0, height: 50.0, spacing: 5.0,
              notch: [[0.5, 0.0, 0.5, 0.5]]}
    element: {type: facet, youngs_modulus: 37000.0, poissons_ratio: 0.21, thickness: 50.0,
              softening: bilinear, teeth: 40, fracture_area: projected, teeth_fit: stretch}
    loading: {mode: bending, span: 0.7142857142857143, contact: 0.5, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.02}
    solver: {method: event}
  confinement:     # the strength envelope: compression under a confining pressure (biaxial)
    nx: [16]
    alpha: [0.0, 0.3]
    seeds: [1, 2]
    vary: {loading.confinement: [0.0, 0.001, 0.002, 0.004]}
    figure: confinement
    loading: {mode: compression, max_strain: 0.04, steps: 100}
    # past the peak, the run stops at 30 % of it (not the default 1 %): a confined sample never
    # unloads to 1 %, and its exact model disintegrating cost 90 % of the sweep; the peaks
    # (the envelope) are the same to the last bit (docs/throughput.md)
    failure: {stop_stress_ratio: 0.3}
    solver: {method: cg}   # the exact model: right at every pressure on the stability map
  confinement_granular:   # the envelope of a cemented granular sample (paper scale: preset
    nx: [16]              # workflow/presets/confinement_granular.yaml, 24^2, 6 particles)
    alpha: [0.2]
    seeds: [1, 2]
    vary: {loading.confinement: [0.0, 0.002, 0.004]}
    figure: confinement
    packing: {particles: 4}
    matrix: {fraction: 0.6}
    phases: {particle: {stiffness: 10.0}, particle_matrix: {threshold: 0.005}}
    loading: {mode: compression, max_strain: 0.04, steps: 1000}
    failure: {rule: most-critical, stop_stress_ratio: 0.3}   # as confinement's
    solver: {method: cg, max_iter: 5000}
  brazilian:       # splitting against direct tensile strength, the same lattice (disk cut)
    nx: [40]
    alpha: [0.0, 0.3]
    seeds: [1, 2, 3]
    vary: {loading.mode: [tension, brazilian], loading.axis: [y, x], packing.particles: [0, 12]}
    figure: brazilian
    matrix: {fraction: 0.3}
    loading: {contact: 6.0, strip: 4.0, max_strain: 0.05}   # bearing strips: no platen breaks
    failure: {rule: most-critical}
    solver: {method: event}
  brazilian_material:   # the splitting test of a material (docs/materials.md): 100 mm disks
    nx: [2]               # of the concrete of scenes/concrete_beam.yaml at D / l_ch 1.2 and 3
    seeds: [1]            # (by G_F), bearing widths 0.1 and 0.2 D (contact in spacings), strips
    # of 10 mm, and the direct tension of the same lattice; beside them the cohesive split of the
    # same disks, solved without the lattice. Paper scale:
    # workflow/presets/brazilian_material.yaml (2.5 mm, three sizes)
    vary: {loading.mode: [tension, brazilian], element.fracture_energy: [0.025, 0.01],
           loading.contact: [2.0, 4.0]}
    figure: brazilian_material
    units: {length: mm, force: N}
    lattice: {kind: random, width: 100.0, height: 100.0, spacing: 5.0}
    element: {type: facet, youngs_modulus: 30000.0, poissons_ratio: 0.2, thickness: 50.0,
              threshold: 3.0, softening: linear, teeth: 12}
    loading: {strip: 2.0, max_strain: 0.01}
    failure: {rule: most-critical, max_cycles: 1000000}
    solver: {method: event}
  edges:           # Fig. 3 split: E of the rectangle, the x-wrapped strip and the periodic cell
    nx: [10, 20, 40, 80]
    alpha: [0.0, 0.3]
    seeds: [1, 2, 3]
    vary: {lattice.periodic: [none, x, xy]}
    figure: edges
    element: {threshold: .inf}                 # E only: the cells' and rectangles' elastic step
    loading: {max_strain: 1.0e-4, steps: 1}
    solver: {method: linear}
  lattices:        # Fig. 3 on the triangular and random lattices, uniform and Voronoi springs
    nx: [10, 20, 40, 80]
    seeds: [1, 2, 3]
    vary: {lattice.kind: [triangular, random], element.stiffness_scaling: [uniform, voronoi]}
    figure: lattices
    failure: {rule: most-critical}
    solver: {method: event}
  grains_image:    # phases from a labelled image: scenes/grains.png's seven non-disk grains
    nx: [2]          # unused: packing.lattice fit sizes the lattice to the image
    alpha: [0.2]
    seeds: [1]
    figure: force_network
    packing: {image: scenes/grains.png, pixel_size: 0.55, lattice: fit}
    element: {threshold: 0.002, threshold_spread: 0.3}
    phases: {particle: {stiffness: 10.0, threshold: 0.02}, particle_matrix: {threshold: 0.001}}
    loading: {max_strain: 0.05}
    failure: {rule: most-critical}
    solver: {method: event}
  resolution:      # the resolution a granular scene needs: one packing, d/a = 4 ... 24
    nx: [2]          # unused: packing.lattice fit sizes the lattice to the packing at each d/a
    seeds: [1]
    vary: {packing.diameter_nodes: [4, 6, 8, 12, 16, 24]}
    figure: resolution
    packing: {file: scenes/packing_40.csv, lattice: fit}   # 40 disks, mean diameter 1 mm
    matrix: {fraction: 0.3}
    phases: {particle: {stiffness: 10.0}, particle_matrix: {threshold: 0.005}}
    loading: {max_strain: 0.03}
    failure: {rule: most-critical}
    solver: {method: event}
  models_failure:  # sec. 7: the beam-particle model's failure (eq. 30) against the LEM's
    nx: [80]
    seeds: [1, 2, 3]
    vary: {model.type: [lattice, beam-particle]}
    figure: models_failure
    lattice: {notch: [[0.0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]}
    packing: {particles: 40}
    matrix: {fraction: 0.3}
    # one bond strength sigma_c = F_c / A = 0.0111 E_b in both models: the LEM's lattice beams
    # (A = (0.3 a)^2) take theirs from the phases, the bonds (A = (0.3 l)^2, mean l = 12.2 a
    # on these packings) from element.threshold; eq. 30 with the same psi_max for both
    element: {type: beam, modulus: 1.0, ratio: 0.3, poisson: 0.0, threshold: 0.148,
              threshold_spread: 0.2, criterion: beam-particle, rotation_threshold: 0.05}
    phases: {particle: {modulus: 10.0, threshold: .inf}, matrix: {threshold: 0.001},
             particle_matrix: {threshold: 0.001}, particle_particle: {threshold: 0.001}}
    loading: {mode: tension, max_strain: 0.5}   # event: the run ends when the sample fails
    failure: {rule: most-critical}
    solver: {method: event}

# Speed against accuracy (results/speed_accuracy.nc, figures/speed_accuracy.png): each case (a
# method and its knobs) on each (nx, seed), timed (median of repeats after a warm-up, one job at
# a time) and compared with the reference run of the same sample (lem.studies.speed).
speed_accuracy:
  nx: [16, 32]
  seeds: [1, 2]
  scene:
    lattice: {alpha: 0.3}
    # beams (cases with type: beam, workflow/presets/beam_speed.yaml): E_b C_r^2 = k = 1, so
    # they break at the springs' strains; springs take no beam keys (lem.studies.sweep)
    element: {modulus: 11.111111111111111, ratio: 0.3}
    loading: {max_strain: 0.03}
    failure: {rule: most-critical, max_cycles: 100000}
    solver: {max_iter: 200000}
  reference: {method: cg, steps: 6400, tol: 1.0e-10}   # geometrically exact, fine steps
  cases:
    - {method: event, tol: 1.0e-4}
    - {method: event, tol: 1.0e-8}
    - {method: linear, steps: 25}
    - {method: linear, steps: 100}
    - {method: linear, steps: 400}
    - {method: linear, steps: 1600}
    - {method: cg, steps: 100, tol: 1.0e-4}
    - {method: cg, steps: 400, tol: 1.0e-4}
    - {method: cg, steps: 1600, tol: 1.0e-6}
    - {method: cg, steps: 400, tol: 1.0e-8}
    - {method: dynamic, steps: 100, tol: 1.0e-3}
    - {method: dynamic, steps: 400, tol: 1.0e-3}
    - {method: dynamic, steps: 400, tol: 1.0e-5}

# Stability map (figures/stability_map.png): each failure mode of lem.studies.stability, method x
# parameter -> right / noted / failed with status / wrong. false skips it.
stability_map: true
