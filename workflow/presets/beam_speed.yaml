# Beams on the speed-against-accuracy chart, beside springs. The beam reference
# (geometrically exact co-rotational cg at fine steps) costs minutes per sample, more than
# the default pipeline's 15-minute budget allows, so it is a preset:
#   snakemake --cores 2 results/speed_accuracy.md --configfile workflow/presets/beam_speed.yaml
# Lists replace the defaults' lists (Snakemake merges mappings); the scene is config.yaml's
# (alpha 0.3, strain 0.03, most-critical; beams with E_b C_r^2 = k, so both break alike).
speed_accuracy:
  nx: [16]
  seeds: [1, 2]
  reference: {method: cg, steps: 3200, tol: 1.0e-10}
  cases:
    - {method: event, tol: 1.0e-8}
    - {method: linear, steps: 100}
    - {method: linear, steps: 400}
    - {method: cg, steps: 400, tol: 1.0e-6}
    - {method: dynamic, steps: 400, tol: 1.0e-3}
    - {method: event, tol: 1.0e-8, type: beam}
    - {method: linear, steps: 100, type: beam}
    - {method: linear, steps: 400, type: beam}
    - {method: cg, steps: 400, tol: 1.0e-6, type: beam}
    - {method: dynamic, steps: 400, tol: 1.0e-3, type: beam}
