"""Every code block of the README runs here, as a user would run it (each block is tagged
``<!-- test: NAME -->`` and NAME is one of the runners below)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import drawn

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
RUNNERS = ("quickstart-main", "quickstart-tests", "one-run-cli", "one-run-python",
           "own-sweep-config", "own-sweep-run", "own-sweep-read")


def blocks() -> dict[str, tuple[str, str]]:
    """NAME -> (language, code) of the README's tagged fenced blocks."""
    text = (ROOT / "README.md").read_text()
    found = re.findall(r"<!-- test: ([\w-]+) -->\n```(\w+)\n(.*?)```", text, re.S)
    return {name: (lang, code) for name, lang, code in found}


def test_every_block_is_tagged_and_run():
    text = (ROOT / "README.md").read_text()
    fences = re.findall(r"^```\w+$", text, re.M)
    assert len(fences) == len(blocks()) == len(RUNNERS)
    assert sorted(blocks()) == sorted(RUNNERS)


def workdir(tmp_path: Path) -> Path:
    """A directory laid out like the clone the README speaks of: scenes/ and .venv/bin/."""
    (tmp_path / "scenes").symlink_to(ROOT / "scenes")
    (tmp_path / ".venv").mkdir()
    (tmp_path / ".venv" / "bin").symlink_to(BIN)
    return tmp_path


def test_quickstart_commands():
    """The test command is .ci/run's, verbatim; the main job's extra exists and its
    snakemake plans every default sweep (the run itself: tests/test_workflow.py's tiny config,
    the full one timed in docs/throughput.md)."""
    main_lang, main = blocks()["quickstart-main"]
    tests_lang, tests = blocks()["quickstart-tests"]
    assert tests.strip() in (ROOT / ".ci" / "run").read_text()
    assert "'.[workflow]'" in main and main.strip().endswith(".venv/bin/snakemake --cores 2")
    assert "workflow = [" in (ROOT / "pyproject.toml").read_text()
    # --forceall: the plan of an empty results/, whatever this checkout has run
    out = subprocess.run([BIN / "snakemake", "--cores", "2", "-n", "--forceall", "--quiet",
                          "rules"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "run_chunk" in out.stdout and "ship_figures" not in out.stdout


@pytest.mark.slow  # five runs and a plot through the console (17 s); in CI
def test_one_run_blocks(tmp_path):
    work = workdir(tmp_path)
    _, cli = blocks()["one-run-cli"]
    out = subprocess.run(["bash", "-e", "-c", cli], cwd=work, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    for name in ("demo.nc", "demo80.nc", "beam.nc"):
        assert (work / name).is_file(), name
    assert drawn(work / "demo.png")
    assert "usage: lem" in out.stdout and out.stdout.count("lem: ") == 5
    assert "peak_bending_load = -3719.05" in out.stdout  # the material's beam, as README says
    _, code = blocks()["one-run-python"]
    env = {**os.environ, "MPLBACKEND": "Agg"}
    out = subprocess.run([sys.executable, "-c", code], cwd=work, capture_output=True,
                         text=True, env=env)
    assert out.returncode == 0, out.stderr
    young, sigma, status = out.stdout.split(maxsplit=2)
    assert 0.9 < float(young) < 1.1 and 0.005 < float(sigma) < 0.012, out.stdout


@pytest.mark.slow
def test_own_sweep_blocks(tmp_path):
    """The README's own sweep, run as written (in a directory of its own: -s and -d point
    snakemake at this repository's Snakefile): only that sweep's outputs appear."""
    work = workdir(tmp_path)
    _, config = blocks()["own-sweep-config"]
    name = config.splitlines()[0].lstrip("# ").strip()
    (work / name).write_text(config)
    _, run = blocks()["own-sweep-run"]
    args = run.split()
    assert args[0] == ".venv/bin/snakemake"
    out = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"),
                          "-d", str(work), *args[1:]], cwd=work, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    assert sorted(p.name for p in (work / "results").glob("*.nc")) == ["thresholds.nc"]
    assert (work / "results" / "figures" / "thresholds.png").is_file()
    _, code = blocks()["own-sweep-read"]
    out = subprocess.run([sys.executable, "-c", code], cwd=work, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("[") >= 2  # nx by threshold_spread
