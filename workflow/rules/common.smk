# Helpers shared by the rules: sweep names, point paths, resolved scenes.

import lem.geometry.packing
import lem.result
import lem.studies.speed
import lem.studies.sweep

SWEEPS = list(config["sweeps"])
# The hash of the package's sources is a parameter of each job that runs lem, so editing the
# package reruns what it produced; `--forcerun RULE` forces a rerun without an edit.
SOURCE_HASH = lem.result.source_hash()


for _name, _sweep in config["sweeps"].items():
    lem.studies.sweep.check_sweep(_name, _sweep)

# path of each point of each sweep -> the point (lem.studies.sweep.points order)
POINTS = {name: {lem.studies.sweep.point_path(name, sweep, p): p for p in lem.studies.sweep.points(sweep)}
          for name, sweep in config["sweeps"].items()}


wildcard_constraints:
    sweep="|".join(SWEEPS),
    point=r"nx~\d+/alpha~[^/]+/beta~[^/]+/([a-z]+\.[a-z_]+~[^/]+/)*seed~\d+",
    nx=r"\d+",
    seed=r"\d+",
    digest=r"[0-9a-f]{16}",


def sweep_runs(wildcards):
    """Run files of every point of a sweep, in lem.studies.sweep.points order."""
    return list(POINTS[wildcards.sweep])


def point_of(wildcards):
    path = f"results/runs/{wildcards.sweep}/{wildcards.point}.nc"
    return POINTS[wildcards.sweep][path]


def point_scene(wildcards):
    """Resolved scene of one point (a plain dict): a change in it reruns the point."""
    scene = lem.studies.sweep.point_scene(config.get("defaults") or {}, config["sweeps"][wildcards.sweep],
                                  point_of(wildcards))
    return scene.to_dict()


def point_packing(wildcards):
    """The packing file a point needs (none without particles): one per packing spec, so every
    point of a sweep on the same packing shares it (rule pack)."""
    scene = lem.studies.sweep.point_scene(config.get("defaults") or {},
                                          config["sweeps"][wildcards.sweep], point_of(wildcards))
    if scene.packing.particles == 0:
        return []
    spec = lem.geometry.packing.packing_spec(scene)
    return [f"results/packings/{lem.geometry.packing.packing_digest(spec)}.nc"]


# packing digest -> spec, over every point of every sweep (rule pack)
PACKINGS = {}
for _name, _sweep in config["sweeps"].items():
    for _point in lem.studies.sweep.points(_sweep):
        _scene = lem.studies.sweep.point_scene(config.get("defaults") or {}, _sweep, _point)
        if _scene.packing.particles:
            _spec = lem.geometry.packing.packing_spec(_scene)
            PACKINGS[lem.geometry.packing.packing_digest(_spec)] = _spec


def point_mem_mb(wildcards):
    """Measured peak RSS: ~210 MB for Python + numba + MKL, then 3-6 kB per node (1.30 GB at
    N_x = 580, 0.57 GB at 250, 0.37 GB at 160); 8 kB per node leaves a margin."""
    nx = int(wildcards.nx) if hasattr(wildcards, "nx") else point_of(wildcards)[0]
    return 300 + int(8e-3 * nx * nx)


def point_runtime(wildcards):
    """Minutes. Measured: 18.8 s for N_x = 250 with 1000 steps to failure, 5.3 s for 160 with
    200: ~3e-7 s per step and node; 5 min plus 20 times that."""
    nx = point_of(wildcards)[0]
    steps = point_scene(wildcards)["loading"]["steps"]
    return 5 + int(1e-7 * steps * nx * nx)


# The speed_accuracy chart (speed.smk): cases, their run files and resolved scenes.

SPEED = config.get("speed_accuracy")
SPEED_CASES = lem.studies.speed.cases(SPEED) if SPEED else {}


wildcard_constraints:
    case="[A-Za-z0-9_.-]+",


def speed_path(case, nx, seed):
    return f"results/runs/speed_accuracy/{case}/nx~{nx}/seed~{seed}.nc"


def speed_runs(wildcards):
    return [speed_path(*key) for key in lem.studies.speed.run_keys(SPEED)]


def speed_scene(wildcards):
    case = SPEED_CASES[wildcards.case]
    return lem.studies.speed.case_scene(config.get("defaults") or {}, SPEED, case, int(wildcards.nx),
                                int(wildcards.seed)).to_dict()
