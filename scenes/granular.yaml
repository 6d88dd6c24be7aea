# A cemented granular sample (sec. 5.3, 6): 150 bidisperse disks meshed by an irregular spring
# lattice, matrix bridges filling 20 % of the pore space, stiff particles (k_p = 10 k_m),
# weaker interfaces; uniaxial compression to failure. Node stresses, phases and the contact
# forces (first step and last) are in the result; `lem export` writes it for ParaView.
lattice: {nx: 120, ny: 138, alpha: 0.2, seed: 1}
element: {type: spring, stiffness: 1.0, threshold: 0.002, threshold_spread: 0.3}
packing: {particles: 150, size_ratio: 1.5, small_fraction: 0.5, seed: 1}
matrix: {fraction: 0.2}
phases:
  particle: {stiffness: 10.0, threshold: 0.02}
  particle_matrix: {threshold: 0.001}
  particle_particle: {threshold: 0.001}
loading: {mode: compression, axis: y, max_strain: 0.02, steps: 100}
failure: {rule: all-above}
solver: {method: linear}
