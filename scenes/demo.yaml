# Demo scene: a 60x60 irregular lattice (alpha = 0.3) pulled along y to a strain of 0.03 (sigma_Y
# = 0.0086; at the end the stress is 2 % of its peak, above failure.stop_stress_ratio).
lattice: {nx: 60, ny: 60, spacing: 1.0, alpha: 0.3, beta: 0.0, seed: 1, notch: null}
element: {type: spring, stiffness: 1.0, threshold: 0.01}   # threshold: .inf = unbreakable
loading: {mode: tension, axis: y, grips: frictionless, max_strain: 0.03, steps: 400}
failure: {rule: all-above}                                  # or most-critical
solver: {method: auto, tol: 1.0e-8}                         # cg | linear | auto
