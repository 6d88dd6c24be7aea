# Helpers shared by the rules: sweep names, point paths, each point's scene (resolved once),
# the chunks that run them and the cache they write to (lem.studies.batch).

import sys

import lem.geometry.packing
import lem.provenance
from lem.scene import MODEL_TYPES
import lem.studies.batch
import lem.studies.speed
import lem.studies.sweep

# the sweeps to run: config["run_sweeps"] (a user's own, without the default ones), else all
try:
    SWEEPS = lem.studies.sweep.selected_sweeps(config)
except ValueError as exc:
    sys.exit(f"lem: config error: {exc}")
DEFAULTS = config.get("defaults") or {}
# The hash of the package's sources is a parameter of each job that runs lem, so editing the
# package reruns what it produced; `--forcerun RULE` forces a rerun without an edit.
SOURCE_HASH = lem.provenance.source_hash()
# every task's result, by the digest of its scene (or case, or mode) and of the sources
CACHE = "results/cache"


for _name in SWEEPS:
    try:
        lem.studies.sweep.check_sweep(_name, config["sweeps"][_name])
    except ValueError as exc:
        sys.exit(f"lem: config error: {exc}")
    # a packing file named relative to the repository, wherever the workflow runs (-d)
    lem.studies.sweep.anchor_files(config["sweeps"][_name], workflow.basedir)

# sweep -> path of each point -> the point (lem.studies.sweep.points order), and each point's
# resolved scene, made once here; the chunk (a job) that runs each point, and its cache file
POINTS = {}
SCENES = {}
CHUNKS = {}
POINT_CHUNK = {}
for _name in SWEEPS:
    _sweep = config["sweeps"][_name]
    POINTS[_name] = {}
    for _point in lem.studies.sweep.points(_sweep):
        _path = lem.studies.sweep.point_path(_name, _sweep, _point)
        POINTS[_name][_path] = _point
        try:  # a scene the point cannot be: one line naming the sweep, the point and the key
            SCENES[_path] = lem.studies.sweep.point_scene(DEFAULTS, _sweep, _point)
        except ValueError as exc:
            sys.exit(f"lem: config error: sweep '{_name}', point {_path}: {exc}")
    for _chunk, _members in lem.studies.sweep.chunks(_sweep).items():
        _paths = [lem.studies.sweep.point_path(_name, _sweep, p) for p in _members]
        CHUNKS[(_name, _chunk)] = _paths
        for _path in _paths:
            POINT_CHUNK[_path] = f"results/chunks/{_name}/{_chunk}.txt"
SCENE_DICTS = {path: scene.to_dict() for path, scene in SCENES.items()}
CACHED = {path: lem.studies.batch.cache_path(CACHE, lem.studies.batch.point_task(scene),
                                             SOURCE_HASH)
          for path, scene in SCENE_DICTS.items()}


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
    chunk=r"[^/]+",
    nx=r"\d+",
    seed=r"\d+",
    digest=r"[0-9a-f]{16}",


def sweep_runs(wildcards):
    """Run files of every point of a sweep, in lem.studies.sweep.points order."""
    return list(POINTS[wildcards.sweep])


# the calibrate sweeps (lem.studies.calibrate): their figures draw a prediction job's dataset
CALIBRATIONS = [s for s in SWEEPS if config["sweeps"][s].get("figure") == "calibrate"]


def calibration_predictions(wildcards):
    """The prediction dataset a calibrate sweep's figure draws (none for other figures)."""
    return [f"results/predictions/{wildcards.sweep}.nc"] if wildcards.sweep in CALIBRATIONS \
        else []


def _path(wildcards):
    return f"results/runs/{wildcards.sweep}/{wildcards.point}.nc"


def _chunk(wildcards):
    return CHUNKS[(wildcards.sweep, wildcards.chunk)]


def chunk_tasks(wildcards):
    """The points of a chunk as tasks of lem.studies.batch.run_points: scene, cache file,
    packing file. A change in any reruns the chunk, which runs only what is not cached."""
    return [{"scene": SCENE_DICTS[p], "cache": CACHED[p],
             "packing": packing_file(SCENES[p]) if SCENES[p].packing.particles else None}
            for p in _chunk(wildcards)]


def chunk_packings(wildcards):
    return sorted({packing_file(SCENES[p]) for p in _chunk(wildcards)
                   if SCENES[p].packing.particles})


def mem_mb_of(nx):
    """Measured peak RSS: ~210 MB for Python + numba + MKL, then 3-6 kB per node (1.30 GB at
    N_x = 580, 0.57 GB at 250, 0.37 GB at 160); 8 kB per node leaves a margin."""
    return 300 + int(8e-3 * nx * nx)


def chunk_mem_mb(wildcards):
    """The largest point of the chunk (one runs at a time)."""
    return max(mem_mb_of(SCENES[p].lattice.nx) for p in _chunk(wildcards))


def chunk_threads(wildcards):
    """One, or the MPI processes a LAMMPS point of the chunk runs on (solver.processes)."""
    return max(SCENES[p].solver.processes if MODEL_TYPES[SCENES[p].model.type].method ==
               "lammps" else 1 for p in _chunk(wildcards))


def point_seconds(scene):
    """A bound on a point's run time. The lattice: ~3e-7 s per step and node measured (18.8 s
    for N_x = 250 with 1000 steps to failure, 5.3 s for 160 with 200), taken 20 times over.
    LAMMPS (dem, cohesive-dem): at most 2e6 damped steps at 6e-7 s per particle and step on one
    process (measured 4e-7 on 400 disks; 3e-7 on each of 2 processes on 5000)."""
    if MODEL_TYPES[scene.model.type].method == "lammps":
        return 2e6 * 6e-7 * scene.packing.particles / scene.solver.processes
    return 20 * 3e-7 * scene.loading.steps * scene.lattice.nx ** 2


def chunk_runtime(wildcards):
    """Minutes: 5 plus the bound of each of the chunk's points (point_seconds)."""
    return 5 + int(sum(point_seconds(SCENES[p]) for p in _chunk(wildcards)) / 60)


def point_chunk(wildcards):
    return POINT_CHUNK[_path(wildcards)]


def point_cached(wildcards):
    return CACHED[_path(wildcards)]


# The speed_accuracy chart (speed.smk): cases, their run files, resolved scenes and tasks.

SPEED = config.get("speed_accuracy")
SPEED_CASES = lem.studies.speed.cases(SPEED) if SPEED else {}
SPEED_TASKS = {}
for _label, _nx, _seed in (lem.studies.speed.run_keys(SPEED) if SPEED else []):
    _task = {"scene": lem.studies.speed.case_scene(DEFAULTS, SPEED, SPEED_CASES[_label], _nx,
                                                   _seed).to_dict(),
             "repeats": 1 if lem.studies.speed.is_reference(_label) else 3}
    _task["cache"] = lem.studies.batch.cache_path(CACHE, {"speed_case": _task}, SOURCE_HASH)
    SPEED_TASKS[(_label, _nx, _seed)] = _task


wildcard_constraints:
    case="[A-Za-z0-9_.-]+",


def speed_path(case, nx, seed):
    return f"results/runs/speed_accuracy/{case}/nx~{nx}/seed~{seed}.nc"


def speed_runs(wildcards):
    return [speed_path(*key) for key in lem.studies.speed.run_keys(SPEED)]


def speed_cached(wildcards):
    return SPEED_TASKS[(wildcards.case, int(wildcards.nx), int(wildcards.seed))]["cache"]


def speed_tasks(references: bool) -> list:
    """The chart's tasks: its references (the errors' yardsticks, run beside other jobs) or its
    methods (timed alone on the machine)."""
    return [task for (label, _, _), task in SPEED_TASKS.items()
            if lem.studies.speed.is_reference(label) == references]


def speed_manifest(wildcards):
    """The job that runs a case: run_speed_references for a reference, else the chart."""
    if lem.studies.speed.is_reference(wildcards.case):
        return "results/chunks/speed_references.txt"
    return "results/chunks/speed_accuracy.txt"


def speed_minutes(tasks) -> int:
    """A job's runtime bound for these chart tasks (minutes)."""
    return 10 + int(sum(2e-5 * t["scene"]["loading"]["steps"] * t["scene"]["lattice"]["nx"] ** 2
                        for t in tasks))


def speed_mem_mb(wildcards):
    """The chart's largest sample (either job runs one case at a time)."""
    return max(mem_mb_of(t["scene"]["lattice"]["nx"]) for t in SPEED_TASKS.values())


def no_such_sweep(wildcards):
    """Input of unknown_target (targets.smk): refuse a target naming no sweep, list the sweeps."""
    raise ValueError(lem.studies.sweep.no_such_sweep(wildcards.name, SWEEPS))
