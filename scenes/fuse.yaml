# Random fuse network (sec. 3; Herrmann & Roux): 50x50 fuses, burn-out currents uniform in
# [0.1, 1.9] i_c, a potential drop raised until the network stops conducting. The result
# holds the burst sizes (burst_size) and the damage map (damage).
lattice: {nx: 50, ny: 50, seed: 1}
element: {type: fuse, conductance: 1.0, threshold: 0.01, threshold_spread: 0.9}
loading: {max_strain: 0.2}   # the field (potential drop / L) at the last step
failure: {rule: most-critical}
solver: {method: event}
