# Helpers shared by the rules: sweep names, point paths, resolved scenes.

import lem.sweep

SWEEPS = list(config["sweeps"])


wildcard_constraints:
    sweep="[A-Za-z0-9_-]+",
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
    """Measured ~3 kB per node at N_x = 580 (1M elements), with a 400 MB floor."""
    return 400 + int(int(wildcards.nx) ** 2 * 0.003)


def point_runtime(wildcards):
    """Minutes: generous for a 200-step failure run (~1 s at N_x = 40, ~1 min at 200)."""
    return 10 + int(int(wildcards.nx) ** 2 / 500)
