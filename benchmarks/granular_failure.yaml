# The paper's scale to failure: the sample of granular_paper.yaml (about 5000 disks, about 1
# million springs, k_p = 10 k_m) with finite thresholds (particles 10x stronger than the matrix
# and the interfaces), compressed until the stress falls to half its peak.
# python benchmarks/bench_granular_failure.py   (timed with its peak memory: README, Performance)
lattice: {nx: 600, ny: 692, spacing: 1.0, alpha: 0.0, seed: 1}
element: {type: spring, stiffness: 1.0, threshold: 0.01}
packing: {particles: 5000, size_ratio: 1.5, small_fraction: 0.5, seed: 1}
matrix: {fraction: 0.1}
phases:
  particle: {stiffness: 10.0, threshold: 0.1}
loading: {mode: compression, axis: y, grips: frictionless, max_strain: 1.0e-2, steps: 100}
failure: {rule: all-above, stop_stress_ratio: 0.5}
solver: {method: linear, tol: 1.0e-8}
