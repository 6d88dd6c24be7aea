"""The log of one workflow job: everything a script prints, warns or raises goes to its
Snakemake ``log:`` file, so a failed job's log says why (with the traceback)."""

from __future__ import annotations

import sys
import traceback
from contextlib import contextmanager, redirect_stderr, redirect_stdout


@contextmanager
def job_log(path: str):
    """Redirect stdout and stderr to ``path`` while the block runs; an exception is written
    there with its traceback, then re-raised (the job fails, Snakemake reports the log)."""
    with open(path, "w", buffering=1) as log, redirect_stdout(log), redirect_stderr(log):
        try:
            yield log
        except BaseException:
            traceback.print_exc(file=log)
            log.flush()
            raise
        finally:
            sys.stdout.flush()
