"""The workflow's own cost: what one more sweep point costs, and the default pipeline from
empty, for the working tree and optionally an older revision side by side.

    python benchmarks/bench_pipeline.py [--before REV] [--rounds 3] [--default]

* **One more point**: a sweep of 24 points (8x8 springs, one load step) against a sweep of one
  point, each ``snakemake --cores 2`` from empty in a new directory (interpreter, imports,
  numba's first cached load and Snakemake's jobs included); (t24 - t1) / 23 is the wall time
  one more point adds. Medians of ``--rounds``, the two sides alternating.
* ``--default``: the default ``snakemake --cores 2`` (config.yaml) from empty results, once per
  side, alternating; the time of every job from its benchmark file, summed by rule.

Each side's numba cache is warmed first (a one-point run), so no side pays compilation.
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
POINT = {"loading": {"steps": 1, "max_strain": 1e-3}, "element": {"threshold": float("inf")}}


def export(rev: str, dest: Path) -> Path:
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True,
                          capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest


def snakemake(tree: Path, work: Path, *args) -> float:
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "snakemake", "-s", str(tree / "Snakefile"), "-d",
                    str(work), *args], check=True, capture_output=True, env=env)
    return time.perf_counter() - start


def sweep_config(path: Path, n_seeds: int) -> Path:
    cfg = {"sweeps": {"pp": {"nx": [8], "alpha": [0.0], "beta": [0.0],
                             "seeds": list(range(1, n_seeds + 1)), **POINT}},
           "speed_accuracy": None, "stability_map": False}
    path.write_text(yaml.safe_dump(cfg))
    return path


def one_more_point(tree: Path, tmp: Path, tag: str) -> tuple[float, float]:
    times = []
    for n in (1, 24):
        work = tmp / f"{tag}-{n}-{time.monotonic_ns()}"
        work.mkdir()
        cfg = sweep_config(work / "cfg.yaml", n)
        # the target first: after --configfile, Snakemake reads it as another config file
        times.append(snakemake(tree, work, "results/pp.nc", "--cores", "2", "--configfile",
                               str(cfg)))
    return times[0], times[1]


def by_rule(work: Path) -> dict:
    out = {}
    for tsv in (work / "results" / "benchmarks").rglob("*.tsv"):
        rule = tsv.relative_to(work / "results" / "benchmarks").parts[0]
        rule = rule.removesuffix(".tsv")
        with open(tsv) as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        out[rule] = out.get(rule, 0.0) + float(row["s"])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", help="git revision to compare against")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--default", action="store_true", help="also the default pipeline")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        sides = {"after": ROOT}
        if args.before:
            sides = {"before": export(args.before, tmp / "before"), "after": ROOT}
        for tag, tree in sides.items():  # warm each tree's numba cache
            one_more_point(tree, tmp, f"warm-{tag}")
        rows = {tag: [] for tag in sides}
        for r in range(args.rounds):
            for tag, tree in sides.items():
                rows[tag].append(one_more_point(tree, tmp, tag))
                print(f"round {r + 1} {tag}: {rows[tag][-1]}", file=sys.stderr, flush=True)
        print("| side | 1-point sweep | 24-point sweep | one more point |\n|---|---|---|---|")
        for tag, pts in rows.items():
            one = statistics.median(p[0] for p in pts)
            many = statistics.median(p[1] for p in pts)
            extra = statistics.median((p[1] - p[0]) / 23 for p in pts)
            print(f"| {tag} ({args.before or 'working tree'}) | {one:.2f} s | {many:.2f} s | "
                  f"{extra:.3f} s |" if tag == "before" else
                  f"| {tag} (working tree) | {one:.2f} s | {many:.2f} s | {extra:.3f} s |")
        if args.default:
            print("\n| side | default pipeline, wall | jobs' time by rule (benchmark files) |"
                  "\n|---|---|---|")
            for tag, tree in sides.items():
                work = tmp / f"default-{tag}"
                work.mkdir()
                wall = snakemake(tree, work, "--cores", "2")
                rules = ", ".join(f"{k} {v:.0f} s" for k, v in sorted(
                    by_rule(work).items(), key=lambda kv: -kv[1]))
                print(f"| {tag} | {wall:.0f} s | {rules} |", flush=True)


if __name__ == "__main__":
    main()
