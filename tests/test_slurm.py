"""The cluster path on a real SLURM: a one-node cluster (Debian's slurm-wlm and munge, started
here and stopped by pid) runs a small sweep through the repository's SLURM profile, and the
datasets must equal those of a local `--cores 2` run of the same config.

It installs system packages as root and writes /etc/slurm, so it runs only where asked: in CI
(CI=true, set by the CI runner) or with LEM_TEST_SLURM=1; elsewhere it skips and says how."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from slurm_cluster import OneNodeCluster, ensure_installed

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
CONFIG = {
    "defaults": {"loading": {"steps": 40, "max_strain": 0.03}},
    "sweeps": {
        "size": {"nx": [6, 10], "alpha": [0.0], "beta": [0.0], "seeds": [1]},
        "disorder": {"nx": [10], "alpha": [0.0, 0.5], "beta": [0.0], "seeds": [1]},
        "removal": {"nx": [10], "alpha": [0.0], "beta": [0.0, 0.2], "seeds": [1]},
        "notch": {"nx": [12], "alpha": [0.0], "beta": [0.0], "seeds": [1],
                  "lattice": {"notch": [[0.0, 0.5, 0.3, 0.5]]}},
        # config.yaml's element-family sweeps, tiny (the config merges onto config.yaml's)
        "beam": {"nx": [8], "seeds": [1], "vary": {"element.theory": ["timoshenko"],
                                                   "element.ratio": [0.1, 0.5]}},
        "fuse": {"nx": [8], "beta": [0.0, 0.3], "seeds": [1]},
        "bursts": {"nx": [8], "seeds": [1]},
        "spring_vs_beam": {"nx": [8], "seeds": [1],
                           "vary": {"element.type": ["spring", "beam"],
                                    "element.threshold_spread": [0.5]}},
        "granular": {"nx": [24], "seeds": [1], "packing": {"particles": 8},
                     "vary": {"matrix.fraction": [0.3], "element.stiffness": [1.0]}},
        "force_network": {"nx": [24], "seeds": [1], "packing": {"particles": 8}},
        "notch_granular": {"nx": [16], "alpha": [0.0], "seeds": [1],
                           "vary": {"packing.particles": [4]}},
        "models": {"nx": [24], "seeds": [1], "packing": {"particles": 8},
                   "vary": {"matrix.fraction": [0.2], "element.modulus": [1.0],
                            "model.type": ["lattice", "beam-particle"]}},
        "models_failure": {"nx": [24], "seeds": [1], "packing": {"particles": 8}},
    },
    # the sweeps above only (config.yaml's later studies run in tests/test_workflow.py): each
    # more sweep is more cluster jobs, and their scheduling is what this test pays for
    "run_sweeps": ["size", "disorder", "removal", "notch", "beam", "fuse", "bursts",
                   "spring_vs_beam", "granular", "force_network", "notch_granular", "models",
                   "models_failure"],
    "speed_accuracy": None,  # timings belong to one machine, not a cluster
    "stability_map": False,
}
N_POINTS = 7 + 2 + 2 + 1 + 2 + 3 + 2 + 2


def opted_in() -> bool:
    return os.environ.get("CI") == "true" or os.environ.get("LEM_TEST_SLURM") == "1"


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    if not opted_in():
        reason = ("SLURM test skipped: it installs slurm-wlm and munge with apt-get as root and "
                  "writes /etc/slurm; run it with LEM_TEST_SLURM=1 (CI sets CI=true)")
        print(reason)
        pytest.skip(reason)
    why = ensure_installed()
    if why is not None:  # only where Debian packages cannot be installed
        reason = f"SLURM test skipped: {why}"
        print(reason)
        pytest.skip(reason)
    with OneNodeCluster(tmp_path_factory.mktemp("cluster")) as c:
        yield c


def run(workdir, cfg, *args, targets=(), env=None):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(workdir),
           *targets, "--configfile", str(cfg), *args]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, timeout=1200)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    return out


def test_sweep_on_slurm_equals_the_local_run(cluster, tmp_path):
    cfg = tmp_path / "small.yaml"
    cfg.write_text(yaml.safe_dump(CONFIG))
    on_slurm, local = tmp_path / "slurm", tmp_path / "local"
    # the cluster command of docs/workflow.md, with this config, for the datasets compared
    # (their figures are tested on the tiny workflow: here they were a third of the jobs)
    datasets = [f"results/{name}.nc" for name in CONFIG["sweeps"]]
    run(on_slurm, cfg, "--workflow-profile", "workflow/profiles/slurm", targets=datasets,
        env=cluster.env)
    run(local, cfg, "--cores", "2", targets=datasets)
    for name in CONFIG["sweeps"]:
        a = xr.open_dataset(on_slurm / "results" / f"{name}.nc").drop_vars("wall_time")
        b = xr.open_dataset(local / "results" / f"{name}.nc").drop_vars("wall_time")
        xr.testing.assert_identical(a, b)
    # the points really ran as SLURM jobs, grouped: fewer cluster jobs than points
    log = (cluster.root / "log" / "slurmctld.log").read_text()
    jobs = set(re.findall(r"Allocate JobId=(\d+)", log))
    assert 1 <= len(jobs) < N_POINTS
    assert all(cluster.pids.values())
    print(f"SLURM: {N_POINTS} points ran as {len(jobs)} cluster job(s)")


def test_the_cluster_test_runs_only_where_asked(monkeypatch):
    """A researcher's `pytest` must not apt-get packages or rewrite /etc: only CI (CI=true) or
    an explicit LEM_TEST_SLURM=1 opts in."""
    for ci, opt, want in (("true", None, True), (None, "1", True), (None, None, False),
                          ("1", None, False), (None, "0", False)):
        for name, value in (("CI", ci), ("LEM_TEST_SLURM", opt)):
            if value is None:
                monkeypatch.delenv(name, raising=False)
            else:
                monkeypatch.setenv(name, value)
        assert opted_in() is want
