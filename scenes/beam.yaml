# Beam lattice (sec. 3.2): a 40x40 irregular Timoshenko beam lattice, C_r = 0.3, thresholds
# spread +-50 %, pulled along y to failure with the combined axial-bending criterion.
lattice: {nx: 40, ny: 40, alpha: 0.3, seed: 1}
element: {type: beam, modulus: 1.0, ratio: 0.3, theory: timoshenko, poisson: 0.2,
          threshold: 0.001, threshold_spread: 0.5, criterion: combined, bending_factor: 1.0}
loading: {mode: tension, axis: y, grips: frictionless, max_strain: 0.05}
failure: {rule: most-critical}
solver: {method: event}   # exact break loads of the small-displacement model (auto: cg, docs/solvers.md)
