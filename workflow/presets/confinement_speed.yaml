# Compression under a confining pressure on the speed-against-accuracy chart: every case and
# the reference in compression at p = 0.002 (dead loads on the free sides, applied first; the
# event method is refused there: the response is not proportional to one load). The exact
# reference under the pressure costs about 10 s per 16^2 sample, so it is a preset:
#   snakemake --cores 2 results/speed_accuracy.md --configfile workflow/presets/confinement_speed.yaml
# Lists replace the defaults' lists (Snakemake merges mappings): the scene is config.yaml's
# (alpha 0.3, strain 0.03, most-critical) with the loading below.
speed_accuracy:
  nx: [16]
  seeds: [1, 2]
  scene:
    loading: {mode: compression, confinement: 0.002}
  reference: {method: cg, steps: 1600, tol: 1.0e-10}
  cases:
    - {method: linear, steps: 25}
    - {method: linear, steps: 100}
    - {method: linear, steps: 400}
    - {method: cg, steps: 100, tol: 1.0e-6}
    - {method: cg, steps: 400, tol: 1.0e-6}
    - {method: newton, steps: 100, tol: 1.0e-6}
    - {method: dynamic, steps: 400, tol: 1.0e-3}
