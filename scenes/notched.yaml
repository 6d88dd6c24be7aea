# Fig. 5: a sample with two edge notches, regular mesh (set lattice.alpha=0.3 for irregular).
lattice: {nx: 60, ny: 60, alpha: 0.0, seed: 1, notch: [[0.0, 0.5, 0.2, 0.5], [0.8, 0.5, 1.0, 0.5]]}
loading: {max_strain: 0.01, steps: 400}
