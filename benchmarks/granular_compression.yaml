# A cemented granular sample in compression (issue 21's newcomer scene): 25 disks in a 50x58
# regular lattice, matrix filling half the pore space, particles 5x stiffer, weak interfaces;
# 50 strain steps to -0.01. Cracks leave loose fragments and pores whose near-mechanisms stall
# nonlinear CG (not converged at step 19 after 20000 iterations); auto picks Newton on the exact
# energy, which converges every step (docs/solvers.md, "Newton on the exact energy").
lattice: {nx: 50, ny: 58}
packing: {particles: 25}
matrix: {fraction: 0.5}
phases:
  particle: {stiffness: 5.0}
  particle_matrix: {threshold: 0.001}
  particle_particle: {threshold: 0.001}
loading: {mode: compression, max_strain: 0.01, steps: 50}
