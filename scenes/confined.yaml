# A biaxial compression that breaks and converges to the end: 20 x 20 springs, alpha 0.3,
# thresholds spread 0.3, a confining pressure of 0.001 on the free sides (applied first), then
# compressed to 0.04 in 400 steps by Newton on the exact model (auto's choice in compression).
# Its result holds E, nu and the bulk modulus K of the hydrostatic state (docs/running.md,
# "Confinement"). At p = 0.002 on a regular lattice (alpha 0) the sample collapses instead:
# no equilibrium carries the pressure once its crack has run (reason sample_collapsed).
lattice: {nx: 20, ny: 20, alpha: 0.3, seed: 1}
element: {type: spring, stiffness: 1.0, threshold: 0.01, threshold_spread: 0.3}
loading: {mode: compression, confinement: 0.001, max_strain: 0.04, steps: 400}
