# Phases from a labelled image (packing.image): seven non-disk grains (ellipses, a square, a
# rotated rectangle, a triangle, two disks) in a cement with pores, made by
# scenes/make_grains.py (0 pore, 1 matrix, 2 particle; 160 x 120 pixels).
# The lattice is fitted to the image, a pixel 0.55 spacings wide (about 17 spacings per mean
# grain diameter: the resolution E needs, docs/granular.md);
# stiff, strong grains and weak interfaces, pulled to failure by the event method.
lattice: {spacing: 1.0, alpha: 0.2, seed: 1}
element: {type: spring, stiffness: 1.0, threshold: 0.002, threshold_spread: 0.3}
packing: {image: scenes/grains.png, pixel_size: 0.55, lattice: fit}
phases:
  particle: {stiffness: 10.0, threshold: 0.02}
  particle_matrix: {threshold: 0.001}
loading: {mode: tension, axis: y, max_strain: 0.05}
failure: {rule: most-critical}
solver: {method: event}
