"""Checkpoints of a long run (``lem run --checkpoint-every``, ``--resume``).

Between two steps or events the driver hands its state to a :class:`Checkpoint`, which writes
it atomically (a kill leaves the last whole checkpoint) once its interval has passed. A resumed
run builds the same sample from the scene (every random draw is seeded), replays the breaks
onto the model in their order, and remakes the solver's factor by redoing its last
factorisation and the low-rank updates since (lem.solve.updates, lem.solve.factor): the same
operations on the same values, so it goes on bit for bit as the uninterrupted run would. The
file is one ``.npz``: the arrays, and a JSON text of the plain values with the run's identity
(the resolved scene, the packing's digest, the method, the source hash), which must match.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import numpy as np

from ..atomic import atomic_path
from ..errors import SceneError
from ..provenance import source_hash

# lem run writes a checkpoint every this many seconds unless told otherwise: a run shorter
# than that never writes one; a 1024^2 event run (30 min) writes six.
DEFAULT_EVERY = 300.0
META = "meta.json"


def checkpoint_path(output: str | Path) -> Path:
    """Where the checkpoint of a result goes: beside it, ``OUT.nc.checkpoint.npz``."""
    output = Path(output)
    return output.with_name(output.name + ".checkpoint.npz")


def run_identity(scene, method: str, packing=None) -> dict:
    """What a checkpoint must share with the run that resumes it."""
    identity = {"scene": scene.to_dict(), "method": method, "source_hash": source_hash(),
                "packing": None}
    if packing is not None:
        digest = hashlib.sha256(np.ascontiguousarray(packing.centres).tobytes())
        digest.update(np.ascontiguousarray(packing.radii).tobytes())
        identity["packing"] = digest.hexdigest()[:16]
    return identity


class Checkpoint:
    """One run's checkpoint file: written every ``every`` seconds (0: never), read back by
    :meth:`load` for a resume."""

    def __init__(self, path: str | Path, every: float, identity: dict):
        if not every >= 0:
            raise SceneError(f"--checkpoint-every: {every!r}; allowed: seconds >= 0 (0: none)")
        self.path = Path(path)
        self.every = float(every)
        self.identity = json.loads(json.dumps(identity))  # as it reads back (lists, not tuples)
        self._last = time.perf_counter()
        self.written = 0

    def due(self) -> bool:
        return self.every > 0 and time.perf_counter() - self._last >= self.every

    def save(self, state: dict) -> None:
        arrays = {k: v for k, v in state.items() if isinstance(v, np.ndarray)}
        plain = {k: _plain(v) for k, v in state.items() if not isinstance(v, np.ndarray)}
        meta = json.dumps({"identity": self.identity, "state": plain})
        with atomic_path(self.path) as tmp:
            with open(tmp, "wb") as f:
                np.savez(f, **{META: np.array(meta)}, **arrays)
                f.flush()
                os.fsync(f.fileno())
        self._last = time.perf_counter()
        self.written += 1

    def load(self) -> dict:
        """The state of the checkpoint; refused by name if there is none or it is another
        run's (another scene, packing, method or lem source: not the same arithmetic)."""
        if not self.path.is_file():
            raise SceneError(f"--resume: no checkpoint '{self.path}' (a run writes one every "
                             "--checkpoint-every seconds; run without --resume to start)")
        try:
            with np.load(self.path, allow_pickle=False) as data:
                state = {k: data[k] for k in data.files if k != META}
                meta = json.loads(str(data[META]))
        except (OSError, ValueError, KeyError) as exc:
            raise SceneError(f"--resume: '{self.path}' is not a lem checkpoint ({exc})") from None
        theirs = meta["identity"]
        for key, what in (("source_hash", "lem source"), ("method", "solver.method"),
                          ("packing", "packing")):
            if theirs[key] != self.identity[key]:
                raise SceneError(f"--resume: checkpoint '{self.path}' was written with {what} "
                                 f"{theirs[key]!r}, this run has {self.identity[key]!r}: it "
                                 "would not go on as that run did; run without --resume")
        differs = _first_difference(theirs["scene"], self.identity["scene"])
        if differs:
            raise SceneError(f"--resume: checkpoint '{self.path}' is of another scene: key "
                             f"'{differs[0]}' is {differs[1]!r} there, {differs[2]!r} here; "
                             "run without --resume to start afresh")
        state.update(meta["state"])
        return state

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)


def _plain(value):
    """A JSON value (numpy scalars as Python ones; floats keep every bit through repr)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _first_difference(a, b, where: str = ""):
    """(dotted key, a's value, b's value) of the first difference of two nested dicts."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            found = _first_difference(a.get(key), b.get(key), f"{where}.{key}" if where else key)
            if found:
                return found
        return None
    return None if a == b else (where, a, b)
