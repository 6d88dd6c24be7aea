"""Many tasks in one process: the workflow's chunks, the speed chart, the stability map.

A process start costs more than a small sweep point (interpreter, numpy, numba and its first
cached call: 0.66 s on this machine, against 0.038 s per point in one process;
docs/throughput.md), so one job runs many tasks.
Each task's result goes to a content-addressed cache, ``results/cache/<digest>.nc``, written
atomically the moment it is done; the digest is that of the task (its resolved scene, or its
case or mode) and of the package's sources. A job that is run again, after a kill, a config
edit that adds points to its chunk, or an interruption, finds the finished tasks there and runs
only the others; a code change changes every digest, so everything runs again. The per-point
files the collect steps read are hard links to the cache (the workflow's link rules).

Points on one mesh share work: the tasks of a chunk come sorted so that points of one network
follow each other, and :class:`lem.drive.sample.SampleCache` keeps the network, its pattern and
the factor's analysis for the next point that can use them.
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

from ..provenance import source_hash


def digest(task: dict, code: str | None = None) -> str:
    """The cache name of a task (a JSON-able mapping) run by the sources ``code``."""
    text = json.dumps(task, sort_keys=True) + "\0" + (code or source_hash())
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def cache_path(root: str | Path, task: dict, code: str | None = None) -> str:
    return str(Path(root) / f"{digest(task, code)}.nc")


def point_task(scene: dict) -> dict:
    """What a point's result depends on beyond the code: its scene, and the content of an
    image it reads (edited in place, the image reruns its points; a packing file's content
    reaches them through its packing's name, rule pack_disks)."""
    image = (scene.get("packing") or {}).get("image")
    if image is None:
        return scene
    from ..geometry.images import image_digest

    return {**scene, "image_digest": image_digest(image)}


def run_missing(tasks: list[dict], run_one, log=print) -> int:
    """Run ``run_one(task)`` for each task whose cache file is missing (it writes the file and
    returns its log line); returns how many ran."""
    ran = 0
    for task in tasks:
        if Path(task["cache"]).exists():
            log(f"{task['cache']}: cached")
            continue
        log(run_one(task))
        ran += 1
    return ran


def run_points(tasks: list[dict], log=print) -> int:
    """Run sweep points: each task ``{"scene": dict, "cache": path, "packing": path|None}``
    whose cache file is missing; returns how many ran."""
    from ..drive.run import simulate
    from ..drive.sample import SampleCache
    from ..geometry.packing import load_packing, packing_spec
    from ..result import write_result
    from ..scene import scene_from_dict

    samples = SampleCache()
    packings = {}  # file -> packing: the points of one packing read it once

    def run_one(task):
        start = time.perf_counter()
        scene = scene_from_dict(task["scene"])
        packing = None
        if task.get("packing"):
            if task["packing"] not in packings:
                packings[task["packing"]] = load_packing(task["packing"], packing_spec(scene))
            packing = packings[task["packing"]]
        run = simulate(scene, packing=packing, samples=samples)
        _, attrs = write_result(run, task["cache"], keep_existing=True)
        return (f"{task['cache']}: {attrs['status']}; converged={attrs['converged']}; "
                f"simulate {attrs['wall_time_s']:.3f} s, whole point "
                f"{time.perf_counter() - start:.3f} s; notes: {attrs['notes'] or 'none'}")

    return run_missing(tasks, run_one, log)


def run_speed_cases(tasks: list[dict], log=print) -> int:
    """Run the speed chart's cases, each timed after its warm-up (lem.studies.speed.timed_run):
    tasks ``{"scene": dict, "repeats": int, "cache": path}``."""
    from ..atomic import write_atomic
    from ..scene import scene_from_dict
    from .speed import timed_run

    def run_one(task):
        ds, median, times = timed_run(scene_from_dict(task["scene"]),
                                      repeats=task["repeats"])
        ds.attrs["wall_time_median_s"] = median
        ds.attrs["wall_time_repeats_s"] = times
        write_atomic(ds, task["cache"], keep_existing=True)
        return f"{task['cache']}: {ds.attrs['status']}; median {median:.4g} s of {times}"

    return run_missing(tasks, run_one, log)


def run_stability_modes(tasks: list[dict], log=print) -> int:
    """Run failure modes of the stability map: tasks ``{"mode": name, "cache": path}``."""
    from ..atomic import write_atomic
    from .stability import run_mode

    def run_one(task):
        ds = run_mode(task["mode"])
        write_atomic(ds, task["cache"], keep_existing=True)
        return f"{task['mode']}:\n{ds.outcome.to_pandas().to_string()}"

    return run_missing(tasks, run_one, log)


def write_manifest(path: str | Path, tasks: list[dict]) -> None:
    """The job's output: the cache files it stands for, one per line (atomic)."""
    from ..atomic import atomic_path

    with atomic_path(path) as tmp:
        Path(tmp).write_text("".join(f"{t['cache']}\n" for t in tasks))
