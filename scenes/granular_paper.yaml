# The paper's scale (sec. 6, Figs. 10-11): about 5000 bidisperse disks on a lattice of about
# 1 million spring elements, a low matrix content, stiff particles (k_p = 10 k_m), one
# equilibrium in uniaxial compression: stresses in every phase and the contact forces.
# lem run scenes/granular_paper.yaml -o granular_paper.nc   (README: timed)
lattice: {nx: 600, ny: 692, spacing: 1.0, alpha: 0.0, seed: 1}
element: {type: spring, stiffness: 1.0, threshold: .inf}
packing: {particles: 5000, size_ratio: 1.5, small_fraction: 0.5, seed: 1}
matrix: {fraction: 0.1}
phases:
  particle: {stiffness: 10.0}
loading: {mode: compression, axis: y, grips: frictionless, max_strain: 1.0e-3, steps: 1}
solver: {method: cg, tol: 1.0e-8}   # the exact model: it would buckle, the small-displacement one cannot
