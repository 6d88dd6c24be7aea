"""A real one-node SLURM cluster for the tests: Debian's munge and slurm-wlm daemons with their
own key, socket, ports, state and logs under one folder, stopped by their process ids.

The config is also installed at SLURM's default path for the time of the test (any file already
there is put back afterwards): the executor plugin's job steps drop every ``SLURM_*`` variable
but a few, ``SLURM_CONF`` included, so a nested ``srun`` only finds the config where a real
site keeps it.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo")
DEFAULT_CONF = Path("/etc/slurm/slurm.conf")


def missing_binaries() -> list[str]:
    return [b for b in DAEMONS if shutil.which(b) is None and not Path(f"/usr/sbin/{b}").exists()]


def ensure_installed() -> str | None:
    """Install Debian's slurm-wlm and munge if they are missing (needs root and apt-get).
    Returns None when the binaries are there, else why they could not be had."""
    if not missing_binaries():
        return None
    if shutil.which("apt-get") is None or os.geteuid() != 0:
        return "apt-get is not available as root on this machine"
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    install = ["apt-get", "install", "-y", "-q", "slurm-wlm", "munge"]
    tried = []
    for cmd in (install, ["apt-get", "update", "-q"], install):
        out = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
        tried.append(f"{' '.join(cmd[:2])}: exit {out.returncode}")
        if cmd is install and out.returncode == 0 and not missing_binaries():
            return None
    return f"could not install slurm-wlm and munge ({'; '.join(tried)}): {out.stderr[-300:]}"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _memory_mb() -> int:
    with open("/proc/meminfo") as fh:
        kb = int(fh.readline().split()[1])
    return int(kb / 1024 * 0.8)


class OneNodeCluster:
    """``with OneNodeCluster(folder) as c: subprocess.run(..., env=c.env)``."""

    def __init__(self, root: Path, partition: str = "lemci"):
        self.root = Path(root)
        self.partition = partition
        self.host = socket.gethostname().split(".")[0]
        self.cpus = os.cpu_count() or 1
        self.pids: dict[str, int] = {}
        self._saved_default: bytes | None = None
        self._installed_default = False

    @property
    def conf(self) -> Path:
        return self.root / "slurm.conf"

    @property
    def env(self) -> dict:
        return dict(os.environ, SLURM_CONF=str(self.conf))

    def _write(self):
        r = self.root
        for sub in ("munge", "state", "spool", "log"):
            (r / sub).mkdir(parents=True, exist_ok=True)
        os.chmod(r / "munge", 0o700)
        key = r / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        os.chmod(key, 0o600)
        self.munge_socket = r / "munge" / "munge.socket.2"
        self.conf.write_text(f"""\
ClusterName=lemci
SlurmctldHost={self.host}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
AuthInfo=socket={self.munge_socket}
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={r / 'state'}
SlurmdSpoolDir={r / 'spool'}
SlurmctldPidFile={r / 'slurmctld.pid'}
SlurmdPidFile={r / 'slurmd.pid'}
SlurmctldLogFile={r / 'log' / 'slurmctld.log'}
SlurmdLogFile={r / 'log' / 'slurmd.log'}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName={self.host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={_memory_mb()} State=UNKNOWN
PartitionName={self.partition} Nodes={self.host} Default=YES MaxTime=INFINITE State=UP
""")

    def _start(self, name, args, pidfile):
        subprocess.run(args, check=True, capture_output=True, text=True, env=self.env,
                       timeout=60)
        deadline = time.time() + 30
        while time.time() < deadline:
            if pidfile.exists() and pidfile.read_text().strip():
                self.pids[name] = int(pidfile.read_text().split()[0])
                return
            time.sleep(0.1)
        raise RuntimeError(f"{name} wrote no pid file {pidfile}")

    def _install_default_conf(self):
        DEFAULT_CONF.parent.mkdir(parents=True, exist_ok=True)
        if DEFAULT_CONF.exists():
            self._saved_default = DEFAULT_CONF.read_bytes()
        shutil.copyfile(self.conf, DEFAULT_CONF)
        self._installed_default = True

    def _restore_default_conf(self):
        if not self._installed_default:
            return
        if self._saved_default is None:
            DEFAULT_CONF.unlink(missing_ok=True)
        else:
            DEFAULT_CONF.write_bytes(self._saved_default)
        self._installed_default = False

    def start(self):
        self._write()
        self._install_default_conf()
        m = self.root / "munge"
        self._start("munged", ["munged", "--force", f"--socket={self.munge_socket}",
                               f"--key-file={m / 'munge.key'}", f"--pid-file={m / 'munged.pid'}",
                               f"--log-file={m / 'munged.log'}",
                               f"--seed-file={m / 'munged.seed'}"], m / "munged.pid")
        self._start("slurmctld", ["slurmctld", "-f", str(self.conf)],
                    self.root / "slurmctld.pid")
        self._start("slurmd", ["slurmd", "-f", str(self.conf)], self.root / "slurmd.pid")
        deadline = time.time() + 90
        state = ""
        while time.time() < deadline:
            out = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True,
                                 env=self.env)
            state = out.stdout.strip()
            if state in ("idle", "mix", "alloc"):
                return self
            time.sleep(0.5)
        raise RuntimeError(f"node never became idle (sinfo: {state!r}); logs in {self.root}")

    def stop(self):
        """Stop the daemons this cluster started, by their process ids."""
        for name in ("slurmd", "slurmctld", "munged"):
            pid = self.pids.pop(name, None)
            if pid is None:
                continue
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                continue
            deadline = time.time() + 20
            while time.time() < deadline:
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
            else:
                os.kill(pid, signal.SIGKILL)
        self._restore_default_conf()

    def __enter__(self):
        try:
            return self.start()
        except BaseException:
            self.stop()
            raise

    def __exit__(self, *exc):
        self.stop()
