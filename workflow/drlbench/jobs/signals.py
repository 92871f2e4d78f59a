"""A training job's signals and heartbeat: SIGTERM turned into a clean stop, and a file whose
age tells the status command whether the job still runs."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

from drlbench.jobs import checkpoint_paths
from drlbench.store import outputs


class TrainingStopped(RuntimeError):
    """Training stopped by a signal (SLURM sends SIGTERM before a time limit or a preemption)."""

    def __init__(self, signal_name: str):
        super().__init__(f"stopped by {signal_name}; its last checkpoint stands")
        self.signal_name = signal_name


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Turn SIGTERM into TrainingStopped, so that the job exits non-zero at once, through the
    code that removes half-written temporary files, without writing any declared output."""

    def stop(number, frame):
        raise TrainingStopped(signal.Signals(number).name)

    if threading.current_thread() is not threading.main_thread():  # signals reach the main thread only
        yield
        return
    previous = signal.signal(signal.SIGTERM, stop)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def heartbeat(directory: Path, key: str, holds: Callable[[], bool] = lambda: True) -> Iterator[None]:
    """Refresh the run's heartbeat file every checkpoint_paths.HEARTBEAT_SECONDS while the block
    runs and this process holds the run (`holds`: its lease's check): how the status command tells
    a running run from one that died. A process that lost the run stops beating."""
    path = checkpoint_paths.heartbeat_path(directory)
    who = {"run": key, "host": socket.gethostname(), "pid": os.getpid(), "slurm_job_id": os.environ.get("SLURM_JOB_ID")}
    outputs.write_text(json.dumps(who), path)
    done = threading.Event()

    def beat():
        while not done.wait(checkpoint_paths.HEARTBEAT_SECONDS):
            with contextlib.suppress(OSError):
                if not holds():
                    return
                os.utime(path)

    thread = threading.Thread(target=beat, name="heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join()
        with contextlib.suppress(OSError):
            if holds():
                os.utime(path, (0, 0))  # stale at once: this process no longer runs the run
