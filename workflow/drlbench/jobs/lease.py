"""One writer per run: a training process holds its run's lease before it writes, moves or
deletes any of the run's files, and checks that it still holds it before each save (fencing).

The lease is a sequence of files `results/checkpoints/<key>/writers/<generation:08d>.json`
(checkpoint_paths.writers_dir); the highest generation holds the run. Each is made by
`os.link` of a file written whole, which fails where the name exists: of two processes taking
the same generation, one wins, on a local file system as on NFS. A process takes a run over only
from a writer proven gone (`holder_gone`): its SLURM job no longer runs (squeue lists it in a
final state, or no longer knows it), or it ran on this host and its process (pid and start time)
is gone. A heartbeat left unrefreshed proves nothing: a stalled file server stops a live writer's
heartbeat too. A writer on another host without SLURM cannot be asked: the run stays its own
until its file is removed by hand.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import subprocess
import time
import uuid
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path

from drlbench.jobs import checkpoint_paths
from drlbench.jobs.slurm import command_output

#: How often a process that finds its run held looks again.
POLL_SECONDS = 30.0
#: squeue's states of a job that no longer runs and will not run again (squeue(1), JOB STATE CODES).
FINAL_STATES = frozenset({"BOOT_FAIL", "CANCELLED", "COMPLETED", "DEADLINE", "FAILED", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "REVOKED", "TIMEOUT"})


class RunHeld(RuntimeError):
    """The run is held by a writer that is alive, or that cannot be asked."""


class LeaseLost(RuntimeError):
    """Another process took the run over: this one stops without writing anything more."""


def _start_time(pid: int) -> int | None:
    """A process's start (clock ticks since boot, /proc/<pid>/stat), which tells a process from a
    later one given the same pid; None where it cannot be read (gone, or no /proc)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return int(stat.rpartition(")")[2].split()[19])


@dataclass(frozen=True)
class Writer:
    """Who writes a run: a process on a host, in a SLURM job's allocation (restart: its
    SLURM_RESTART_COUNT) or none; token: unique to this lease."""

    host: str
    pid: int
    start: int | None
    slurm_job_id: str | None
    restart: str | None
    token: str

    @classmethod
    def this_process(cls, environ: Mapping[str, str] = os.environ) -> Writer:
        pid = os.getpid()
        return cls(socket.gethostname(), pid, _start_time(pid), environ.get("SLURM_JOB_ID"), environ.get("SLURM_RESTART_COUNT"), uuid.uuid4().hex)

    def describe(self) -> str:
        where = f"SLURM job {self.slurm_job_id}, " if self.slurm_job_id else ""
        return f"{where}pid {self.pid} on {self.host}"


def _process_gone(writer: Writer) -> bool | None:
    """Whether the writer's process is gone from this host (True), alive (False), or None where
    it ran elsewhere."""
    if writer.host != socket.gethostname():
        return None
    if _start_time(writer.pid) is None:
        try:
            os.kill(writer.pid, 0)
        except ProcessLookupError:
            return True
        except PermissionError:
            return False
        return writer.start is not None  # alive without /proc/<pid>/stat: no start to compare
    return writer.start is not None and _start_time(writer.pid) != writer.start


def _job_ended(job_id: str, run: Callable[..., str]) -> bool | None:
    """Whether the SLURM job has ended (True), still runs or waits (False), or None where squeue
    cannot be asked."""
    try:
        states = run("squeue", "-h", "-j", job_id, "-o", "%T").split()
    except subprocess.CalledProcessError as error:
        # squeue's words for a job the controller no longer knows (ended past MinJobAge).
        return True if "Invalid job id" in (error.stderr or "") else None
    except (OSError, subprocess.SubprocessError):
        return None
    return not states or all(state in FINAL_STATES for state in states)


def holder_gone(holder: Writer, me: Writer, run: Callable[..., str] = command_output) -> bool | None:
    """Whether the holder of a lease is proven gone (True), alive (False), or cannot be asked from
    here (None: another host, no SLURM job, or squeue unreachable)."""
    if holder.slurm_job_id is not None and holder.slurm_job_id == me.slurm_job_id:
        # An earlier allocation of this very job (requeued), or this allocation's own process.
        return holder.restart != me.restart or _process_gone(holder) is not False
    if _process_gone(holder):
        return True
    if holder.slurm_job_id is not None:
        return _job_ended(holder.slurm_job_id, run)
    return _process_gone(holder)


def _generations(directory: Path) -> list[int]:
    try:
        names = os.listdir(directory)
    except FileNotFoundError:
        return []
    return sorted(int(name[:-5]) for name in names if name.endswith(".json") and name[:-5].isdigit())


def _path(directory: Path, generation: int) -> Path:
    return directory / f"{generation:08d}.json"


def _read(path: Path) -> Writer | None:
    """The writer named in a lease file; None where it is gone (taken over and removed since)."""
    try:
        return Writer(**json.loads(path.read_text()))
    except FileNotFoundError:
        return None


def _create(directory: Path, generation: int, writer: Writer) -> bool:
    """Make the lease file of `generation`, whole, unless it exists: whether this process made it."""
    directory.mkdir(parents=True, exist_ok=True)
    tmp = directory / f".{generation:08d}.{writer.token}.tmp"
    tmp.write_text(json.dumps(asdict(writer)))
    try:
        os.link(tmp, _path(directory, generation))
        return True
    except FileExistsError:
        return False
    finally:
        tmp.unlink(missing_ok=True)


@dataclass
class Lease:
    """The run's lease as this process holds it."""

    directory: Path
    generation: int
    writer: Writer

    def holds(self) -> bool:
        """Whether this process still holds the run: its generation is the highest, and its own."""
        generations = _generations(self.directory)
        if not generations or generations[-1] != self.generation:
            return False
        try:
            holder = _read(_path(self.directory, self.generation))
        except (OSError, ValueError):
            return False
        return holder is not None and holder.token == self.writer.token

    def check(self) -> None:
        """Raise LeaseLost unless this process still holds the run (fencing: before each save)."""
        if not self.holds():
            taken = _generations(self.directory)
            by = _read(_path(self.directory, taken[-1])) if taken else None
            raise LeaseLost(
                f"this process ({self.writer.describe()}) no longer holds the run: "
                + (f"{by.describe()} took it over" if by else "its lease is gone")
                + "; it stops without writing"
            )

    def release(self) -> None:
        """Give the run up (at the end of a training process, whatever ended it)."""
        if self.holds():
            _path(self.directory, self.generation).unlink(missing_ok=True)
            with contextlib.suppress(OSError):  # where no other lease is left in it
                self.directory.rmdir()


def acquire(
    checkpoint_dir: Path,
    wait: bool = True,
    log: Callable[[str], None] = print,
    poll: float | None = None,
    run: Callable[..., str] = command_output,
    me: Writer | None = None,
) -> Lease:
    """Take the run's lease, waiting (every `poll` seconds, POLL_SECONDS by default; not at all where `wait` is false:
    RunHeld) while a live writer holds it. Raise RunHeld at once where its holder cannot be asked
    (another host, no SLURM), naming the holder and the file to remove once it is known to be
    gone. Touches none of the run's other files."""
    directory = checkpoint_paths.writers_dir(checkpoint_dir)
    me = me or Writer.this_process()
    said = None
    while True:
        generations = _generations(directory)
        top = generations[-1] if generations else 0
        holder = _read(_path(directory, top)) if generations else None
        if top and holder is None:
            continue  # taken over and removed since the listing
        gone = True if holder is None else holder_gone(holder, me, run)
        if gone:
            if _create(directory, top + 1, me):
                for older in generations:  # each proven gone, or superseded by one that was
                    _path(directory, older).unlink(missing_ok=True)
                return Lease(directory, top + 1, me)
            continue  # another process took this generation first: look again
        message = f"the run is held by {holder.describe()} (lease {_path(directory, top)})"
        if gone is None and holder.slurm_job_id is None:
            raise RunHeld(f"{message}, which cannot be asked from {me.host}: once it is known to be gone, remove that file")
        if not wait:
            raise RunHeld(message)
        if (message, gone) != said:
            log(f"{message}, {'alive' if gone is False else 'whose job squeue cannot tell about now'}: this process waits, touching nothing")
            said = (message, gone)
        time.sleep(POLL_SECONDS if poll is None else poll)
