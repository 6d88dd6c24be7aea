# Helpers shared by the rules: sweep names, point paths, each point's scene (resolved once).

import lem.geometry.packing
import lem.provenance
import lem.studies.speed
import lem.studies.sweep

SWEEPS = list(config["sweeps"])
DEFAULTS = config.get("defaults") or {}
# The hash of the package's sources is a parameter of each job that runs lem, so editing the
# package reruns what it produced; `--forcerun RULE` forces a rerun without an edit.
SOURCE_HASH = lem.provenance.source_hash()


for _name, _sweep in config["sweeps"].items():
    lem.studies.sweep.check_sweep(_name, _sweep)

# sweep -> path of each point -> the point (lem.studies.sweep.points order), and each point's
# resolved scene, made once here (its dict is the job's parameter: a change in it reruns it)
POINTS = {}
SCENES = {}
for _name, _sweep in config["sweeps"].items():
    POINTS[_name] = {}
    for _point in lem.studies.sweep.points(_sweep):
        _path = lem.studies.sweep.point_path(_name, _sweep, _point)
        POINTS[_name][_path] = _point
        SCENES[_path] = lem.studies.sweep.point_scene(DEFAULTS, _sweep, _point)
SCENE_DICTS = {path: scene.to_dict() for path, scene in SCENES.items()}


def packing_file(scene):
    """The packing file of a scene with particles: one per packing spec, shared by every point
    on it (rule pack_disks)."""
    spec = lem.geometry.packing.packing_spec(scene)
    return f"results/packings/{lem.geometry.packing.packing_digest(spec)}.nc"


# packing digest -> spec, over every point of every sweep (rule pack_disks)
PACKINGS = {lem.geometry.packing.packing_digest(lem.geometry.packing.packing_spec(s)):
            lem.geometry.packing.packing_spec(s) for s in SCENES.values() if s.packing.particles}


wildcard_constraints:
    sweep="|".join(SWEEPS),
    point=r"nx~\d+/alpha~[^/]+/beta~[^/]+/([a-z]+\.[a-z_]+~[^/]+/)*seed~\d+",
    nx=r"\d+",
    seed=r"\d+",
    digest=r"[0-9a-f]{16}",


def sweep_runs(wildcards):
    """Run files of every point of a sweep, in lem.studies.sweep.points order."""
    return list(POINTS[wildcards.sweep])


def _path(wildcards):
    return f"results/runs/{wildcards.sweep}/{wildcards.point}.nc"


def point_scene(wildcards):
    """Resolved scene of one point (a plain dict)."""
    return SCENE_DICTS[_path(wildcards)]


def point_packing(wildcards):
    """The packing file a point needs (none without particles)."""
    scene = SCENES[_path(wildcards)]
    return [packing_file(scene)] if scene.packing.particles else []


def point_mem_mb(wildcards):
    """Measured peak RSS: ~210 MB for Python + numba + MKL, then 3-6 kB per node (1.30 GB at
    N_x = 580, 0.57 GB at 250, 0.37 GB at 160); 8 kB per node leaves a margin."""
    nx = int(wildcards.nx) if hasattr(wildcards, "nx") else SCENES[_path(wildcards)].lattice.nx
    return 300 + int(8e-3 * nx * nx)


def point_runtime(wildcards):
    """Minutes. Measured: 18.8 s for N_x = 250 with 1000 steps to failure, 5.3 s for 160 with
    200: ~3e-7 s per step and node; 5 min plus 20 times that."""
    scene = SCENES[_path(wildcards)]
    return 5 + int(1e-7 * scene.loading.steps * scene.lattice.nx ** 2)


# The speed_accuracy chart (speed.smk): cases, their run files and resolved scenes.

SPEED = config.get("speed_accuracy")
SPEED_CASES = lem.studies.speed.cases(SPEED) if SPEED else {}
SPEED_SCENES = {(label, nx, seed): lem.studies.speed.case_scene(
    DEFAULTS, SPEED, SPEED_CASES[label], nx, seed).to_dict()
    for label, nx, seed in (lem.studies.speed.run_keys(SPEED) if SPEED else [])}


wildcard_constraints:
    case="[A-Za-z0-9_.-]+",


def speed_path(case, nx, seed):
    return f"results/runs/speed_accuracy/{case}/nx~{nx}/seed~{seed}.nc"


def speed_runs(wildcards):
    return [speed_path(*key) for key in lem.studies.speed.run_keys(SPEED)]


def speed_scene(wildcards):
    return SPEED_SCENES[(wildcards.case, int(wildcards.nx), int(wildcards.seed))]
