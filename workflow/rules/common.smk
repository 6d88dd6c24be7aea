# Helpers shared by the rules: sweep names, point paths, resolved scenes.

import lem.result
import lem.speed
import lem.sweep

SWEEPS = list(config["sweeps"])
# The hash of the package's sources is a parameter of each job that runs lem, so editing the
# package reruns what it produced; `--forcerun RULE` forces a rerun without an edit.
SOURCE_HASH = lem.result.source_hash()


wildcard_constraints:
    sweep="|".join(SWEEPS),
    nx=r"\d+",
    alpha=r"[0-9.e+-]+",
    beta=r"[0-9.e+-]+",
    seed=r"\d+",


def fmt(value):
    """Wildcard text of a float: repr round-trips exactly to the config's value."""
    return repr(float(value))


def point_path(sweep, nx, alpha, beta, seed):
    parts = ("results", "runs", sweep, f"nx~{nx}", f"alpha~{fmt(alpha)}", f"beta~{fmt(beta)}",
             f"seed~{seed}.nc")
    return "/".join(parts)


def sweep_runs(wildcards):
    """Run files of every point of a sweep, in lem.sweep.points order."""
    sweep = config["sweeps"][wildcards.sweep]
    return [point_path(wildcards.sweep, *p) for p in lem.sweep.points(sweep)]


def point_scene(wildcards):
    """Resolved scene of one point (a plain dict): a change in it reruns the point."""
    scene = lem.sweep.point_scene(config.get("defaults") or {}, config["sweeps"][wildcards.sweep],
                                  int(wildcards.nx), float(wildcards.alpha),
                                  float(wildcards.beta), int(wildcards.seed))
    return scene.to_dict()


def point_mem_mb(wildcards):
    """Measured peak RSS: ~210 MB for Python + numba + MKL, then 3-6 kB per node (1.30 GB at
    N_x = 580, 0.57 GB at 250, 0.37 GB at 160); 8 kB per node leaves a margin."""
    nx = int(wildcards.nx)
    return 300 + int(8e-3 * nx * nx)


def point_runtime(wildcards):
    """Minutes. Measured: 18.8 s for N_x = 250 with 1000 steps to failure, 5.3 s for 160 with
    200: ~3e-7 s per step and node; 5 min plus 20 times that."""
    nx = int(wildcards.nx)
    steps = point_scene(wildcards)["loading"]["steps"]
    return 5 + int(1e-7 * steps * nx * nx)


# The speed_accuracy chart (speed.smk): cases, their run files and resolved scenes.

SPEED = config.get("speed_accuracy")
SPEED_CASES = lem.speed.cases(SPEED) if SPEED else {}


wildcard_constraints:
    case="[A-Za-z0-9_.-]+",


def speed_path(case, nx, seed):
    return f"results/runs/speed_accuracy/{case}/nx~{nx}/seed~{seed}.nc"


def speed_runs(wildcards):
    return [speed_path(*key) for key in lem.speed.run_keys(SPEED)]


def speed_scene(wildcards):
    case = SPEED_CASES[wildcards.case]
    return lem.speed.case_scene(config.get("defaults") or {}, SPEED, case, int(wildcards.nx),
                                int(wildcards.seed)).to_dict()
