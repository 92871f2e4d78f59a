"""A test hook, off unless its environment variable is set, which the pipeline never sets:
DRLBENCH_INJECT_EIO=<file name>[@<marker>] makes the first open() of a file of that name raise
OSError(EIO), as a file server's passing fault would (tests/jobs/test_slurm_cluster.py). With a
marker path, only once over all processes: the first to fail creates the marker."""

from __future__ import annotations

import builtins
import errno
import io
import os
from collections.abc import Mapping
from pathlib import Path

VARIABLE = "DRLBENCH_INJECT_EIO"


def install(environ: Mapping[str, str] = os.environ) -> None:
    """Wrap open() where the variable names a file; nothing otherwise."""
    name, _, marker = environ.get(VARIABLE, "").partition("@")
    if not name or (marker and os.path.exists(marker)):
        return
    real = io.open
    pending = [True]

    def open_once_failing(file, *args, **kwargs):
        if pending[0] and isinstance(file, (str, os.PathLike)) and Path(file).name == name:
            pending[0] = False
            if marker:
                real(marker, "w").close()
            raise OSError(errno.EIO, f"Input/output error (injected by {VARIABLE})", os.fspath(file))
        return real(file, *args, **kwargs)

    builtins.open = io.open = open_once_failing
