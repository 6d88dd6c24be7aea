# A cemented granular sample (sec. 5.3, 6): 60 bidisperse disks meshed by an irregular spring
# lattice, matrix bridges filling 30 % of the pore space, stiff and strong particles
# (k_p = 10 k_m), weaker interfaces; pulled to failure by the exact event method. Node
# stresses, phases and the contact forces (first step and last) are in the result;
# `lem export` writes it for ParaView.
lattice: {nx: 80, ny: 92, alpha: 0.2, seed: 1}
element: {type: spring, stiffness: 1.0, threshold: 0.002, threshold_spread: 0.3}
packing: {particles: 60, size_ratio: 1.5, small_fraction: 0.5, seed: 1}
matrix: {fraction: 0.3}
phases:
  particle: {stiffness: 10.0, threshold: 0.02}
  particle_matrix: {threshold: 0.001}
  particle_particle: {threshold: 0.001}
loading: {mode: tension, axis: y, max_strain: 0.05}
failure: {rule: most-critical}
solver: {method: event}
