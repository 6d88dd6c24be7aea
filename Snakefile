# lem mesh-influence study (paper sec. 5.1-5.2): sweeps -> netCDF datasets -> figures.
#   snakemake --cores 2                                   # the default sweeps (config.yaml)
#   snakemake --cores 2 --configfile workflow/presets/paper.yaml
# The workflow only calls lem; everything a rule does can be done from Python with `import lem`.

import os
import sys

from snakemake.utils import min_version

min_version("8.0")


# the repository's config.yaml is the base, wherever the working directory (-d) is;
# --configfile and --config merge on top of it as usual
configfile: os.path.join(workflow.basedir, "config.yaml")


import lem.studies.sweep

# One numba cache for every job, local or on a cluster (the repository is on a shared
# filesystem there): the kernels compile once, not once per job (README: Run on a cluster).
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(workflow.basedir, ".numba_cache"))

config.update(lem.studies.sweep.coerce_numbers(dict(config)))
# the schema of workflow/schemas/config.schema.yaml: one line naming the bad key, no traceback
try:
    lem.studies.sweep.validate_config(config)
except ValueError as exc:
    sys.exit(f"lem: config error: {exc}")


include: "workflow/rules/common.smk"
include: "workflow/rules/run.smk"
include: "workflow/rules/collect.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/speed.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/targets.smk"
include: "workflow/rules/ship.smk"


localrules:
    all,
    collect_sweep,
    plot_sweep,
    collect_speed,
    plot_speed,
    plot_stability,
    link_point,
    link_speed_case,
    link_stability_mode,
    ship_figures,


rule all:
    input:
        expand("results/{sweep}.nc", sweep=SWEEPS),
        expand("results/figures/{sweep}.{ext}", sweep=SWEEPS, ext=("png", "pdf")),
        ["results/speed_accuracy.nc", "results/speed_accuracy.md",
         "results/figures/speed_accuracy.png"] if SPEED else [],
        "results/figures/stability_map.png" if config.get("stability_map", True) else [],
    default_target: True
