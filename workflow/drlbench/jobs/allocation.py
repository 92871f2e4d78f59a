"""The allocation a training job runs in: when it ends, when to checkpoint inside an epoch, and
how the job continues in the next allocation.

On SLURM a job's end is `squeue -h -j $SLURM_JOB_ID -o %e` (SLURM 22.05 sets no
SLURM_JOB_END_TIME; a newer one that does is read first). Training checks the clock at every
rollout start (after an update, where the protocol's checkpoints are taken): once the time left is
less than `stop_before` plus twice the longest stretch between two rollout starts seen so far, it
checkpoints where it is, even inside an epoch, and stops with AllocationEnds. The job then
requeues itself (`scontrol requeue`): SLURM runs the same job again, under the same job id, and
Snakemake, which sees it pending and then running, waits on it as on any running job, so a long
run spends none of the retries meant for failures. Where `cluster.cpu_kind_features` is set, it
requeues itself held (`scontrol requeuehold`) instead: the workflow's status hook gives the held
job its run's CPU-kind constraint and releases it (drlbench.jobs.slurm, follow_kinds). Without SLURM there is no end, and training
only checkpoints inside long epochs, every `checkpoint_every`.
"""

from __future__ import annotations

import functools
import math
import os
import subprocess
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from datetime import datetime

from drlbench.jobs.slurm import command_output

#: How long a requeued job waits for SLURM's SIGTERM before it exits by itself.
REQUEUE_WAIT_SECONDS = 300


class AllocationEnds(Exception):
    """Training stopped before its allocation's end, at a checkpoint of `timesteps`; `progressed`:
    whether it got past the checkpoint it started from (an allocation too short to get anywhere
    must not requeue itself for ever)."""

    def __init__(self, timesteps: int, progressed: bool, seconds_left: float):
        super().__init__(f"the allocation ends in {seconds_left:.0f} s: stopped at a checkpoint of step {timesteps}")
        self.timesteps, self.progressed = timesteps, progressed


class RequeueFailed(RuntimeError):
    """The job could not requeue itself; its checkpoint stands, and a retry resumes from it."""


def slurm_end_time(job_id: str, environ: Mapping[str, str] = os.environ, run: Callable[..., str] | None = None) -> float | None:
    """The job's end as a Unix time, or None (no time limit, or squeue cannot say)."""
    if environ.get("SLURM_JOB_END_TIME", "").isdigit():
        return float(environ["SLURM_JOB_END_TIME"])
    run = run or command_output
    try:
        text = run("squeue", "-h", "-j", job_id, "-o", "%e").strip()
    except (OSError, subprocess.SubprocessError):
        return None
    try:
        return datetime.fromisoformat(text).timestamp()  # squeue prints the node's local time, as fromisoformat reads it
    except ValueError:  # "N/A", "Unknown", empty: no end
        return None


@dataclass
class Allocation:
    """Where a job's time runs out. end: Unix time of the allocation's end (None: no end);
    checkpoint_every, stop_before: seconds (the config's `cluster` minutes x 60); clock: time.time,
    or a test's."""

    end: float | None = None
    checkpoint_every: float = math.inf
    stop_before: float = 0.0
    job_id: str | None = None
    #: Requeue held, for the status hook to set the run's constraint and release (cluster.cpu_kind_features set).
    hold_on_requeue: bool = False
    clock: Callable[[], float] = field(default=time.time, repr=False)

    @classmethod
    def of_this_job(cls, cluster: Mapping[str, float], environ: Mapping[str, str] = os.environ) -> Allocation:
        """This process's allocation from SLURM's environment, with the config's `cluster` settings."""
        job_id = environ.get("SLURM_JOB_ID")
        return cls(
            end=slurm_end_time(job_id, environ) if job_id else None,
            checkpoint_every=60.0 * cluster["checkpoint_every"],
            stop_before=60.0 * cluster["stop_before"],
            job_id=job_id,
            hold_on_requeue=bool(cluster.get("cpu_kind_features")),
        )

    def seconds_left(self) -> float:
        return math.inf if self.end is None else self.end - self.clock()

    def ends_within(self, seconds: float) -> bool:
        """Whether fewer than stop_before + `seconds` are left."""
        return self.seconds_left() < self.stop_before + seconds

    def requeue(self, run: Callable[..., object] | None = None) -> None:
        """Put this SLURM job back into the queue (`scontrol requeue`): SLURM stops it and starts it
        again in a new allocation; held (`scontrol requeuehold`) where hold_on_requeue, since a
        running job cannot set its next allocation's constraint, and only a pending one can be
        updated. Needs a requeueable job (the profile submits with --requeue)."""
        if self.job_id is None:
            raise RequeueFailed("not a SLURM job: nothing to requeue; the next snakemake run resumes from the checkpoint")
        run = run or functools.partial(command_output, timeout=120)
        verb = "requeuehold" if self.hold_on_requeue else "requeue"
        try:
            run("scontrol", verb, self.job_id)
        except subprocess.CalledProcessError as error:
            raise RequeueFailed(
                f"scontrol {verb} {self.job_id} failed ({error.stderr.strip() or error.returncode}): the run resumes from its "
                "checkpoint on Snakemake's next attempt; allow requeueing (sbatch --requeue, which profiles/slurm sets) to "
                "spend no attempt on it"
            ) from error
        except (OSError, subprocess.SubprocessError) as error:
            raise RequeueFailed(f"scontrol {verb} {self.job_id} could not run ({error})") from error


def continue_in_next(allocation: Allocation, stopped: AllocationEnds, log) -> None:
    """After training stopped for the allocation's end: requeue the job, then wait for SLURM to
    stop this process. Raise RequeueFailed where it cannot, and RuntimeError where the allocation
    got nowhere (a requeue would repeat it for ever)."""
    if not stopped.progressed:
        raise RuntimeError(
            f"{stopped}, and this allocation trained nothing past the checkpoint it resumed from: raise cluster.max_runtime or lower cluster.stop_before"
        )
    allocation.requeue()
    held = " held, for the workflow to set its CPU-kind constraint and release it" if allocation.hold_on_requeue else ""
    log.info("SLURM job %s requeued%s: it continues from step %d in its next allocation", allocation.job_id, held, stopped.timesteps)
    time.sleep(REQUEUE_WAIT_SECONDS)  # SLURM's SIGTERM ends this process first
    raise RuntimeError(f"SLURM job {allocation.job_id} was requeued but not stopped within {REQUEUE_WAIT_SECONDS} s")
