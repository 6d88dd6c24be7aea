# A notched concrete beam in three-point bending, in millimetres and newtons (stresses in
# MPa): 400 x 100 x 50 mm, notch 20 mm deep at mid-span, span 320 mm; the material as a
# concrete's: E 30 GPa, nu 0.2, f_t 3 MPa, G_F 0.1 N/mm with linear softening (the facets'
# rigid-body-spring network on a random lattice, 5 mm spacing: docs/materials.md), each facet
# dissipating G_F over its projection on the crack's plane, its teeth on the law, under a
# platen that pushes and never pulls, run to 0.1 % of the peak (the energy to separation).
# The event method follows the saw-tooth of every facet's softening: peak load, load against
# deflection and against the crack-mouth opening (cmod), dissipated energy.
units: {length: mm, force: N}
lattice: {kind: random, width: 400.0, height: 100.0, spacing: 5.0, seed: 1,
          notch: [0.5, 0.0, 0.5, 0.2]}
element: {type: facet, youngs_modulus: 30000.0, poissons_ratio: 0.2, thickness: 50.0,
          threshold: 3.0, fracture_energy: 0.1, softening: linear, teeth: 40,
          fracture_area: projected, teeth_fit: stretch}
loading: {mode: bending, span: 0.8, contact: 4.0, max_strain: 0.01, platen: unilateral}
failure: {rule: most-critical, max_cycles: 1000000, stop_stress_ratio: 0.001}
solver: {method: event}
