"""A benchmark script of this repository run on an older revision and on the working tree,
side by side in one run, alternating rounds so that machine noise hits both alike: what a
change to the core did to speed (and that it changed no number the benchmark prints).

    python benchmarks/bench_revisions.py --before REV [--rounds 2] -- bench_fracture.py --sizes 256

Each side runs its own copy of the script (``git archive REV src benchmarks``) against its own
sources. Every markdown table row the script prints is matched across sides by its text cells;
each numeric cell is reported as the median over rounds, before and after, with the ratio
(1.00 for numbers the change must leave alone, such as sigma_Y).
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NUMBER = re.compile(r"^\**(-?\d[\d,]*\.?\d*(?:e-?\d+)?)")


def export(rev: str, dest: Path) -> Path:
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src", "benchmarks",
                           "scenes"], check=True, capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest


def run(tree: Path, script: list[str]) -> str:
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    out = subprocess.run([sys.executable, str(tree / "benchmarks" / script[0]), *script[1:]],
                         check=True, text=True, capture_output=True, cwd=tree, env=env)
    return out.stdout


def rows(text: str) -> dict:
    """Table row key (its text cells) -> its numeric cells (floats), in order."""
    out = {}
    for line in text.splitlines():
        if not line.startswith("|") or set(line) <= set("|-: "):
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        numbers = [NUMBER.match(c) for c in cells]
        key = tuple(c for c, m in zip(cells, numbers) if not m)
        values = [float(m.group(1).replace(",", "")) for m in numbers if m]
        if values:
            out[key] = values
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="git revision to compare against")
    ap.add_argument("--rounds", type=int, default=1, help="alternating rounds")
    ap.add_argument("script", nargs=argparse.REMAINDER, help="-- SCRIPT [ARGS]")
    args = ap.parse_args()
    script = args.script[1:] if args.script[:1] == ["--"] else args.script
    results = {"before": [], "after": []}
    with tempfile.TemporaryDirectory() as tmp:
        sides = {"before": export(args.before, Path(tmp)), "after": ROOT}
        for r in range(args.rounds):
            for name, tree in sides.items():
                results[name].append(rows(run(tree, script)))
                print(f"round {r + 1}: {name} done", file=sys.stderr, flush=True)
    print(f"`python benchmarks/bench_revisions.py --before {args.before} --rounds "
          f"{args.rounds} -- {' '.join(script)}`: medians over the rounds, before = "
          f"{args.before}, after = working tree\n")
    print("| row | before | after | after / before |\n|---|---|---|---|")
    before = results["before"]
    for key in results["after"][0]:
        if not all(key in r for r in before):
            print(f"| {' / '.join(key)} | (no such row) | | |")
            continue
        n = len(results["after"][0][key])
        for c in range(n):
            a = statistics.median(r[key][c] for r in results["after"])
            b = statistics.median(r[key][c] for r in before if len(r[key]) > c)
            ratio = f"{a / b:.3f}" if b else ""
            print(f"| {' / '.join(key)} [{c + 1}] | {b:g} | {a:g} | {ratio} |")


if __name__ == "__main__":
    main()
