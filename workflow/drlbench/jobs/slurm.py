"""The Snakemake side of a SLURM run (`--executor slurm`, snakemake-executor-plugin-slurm): the
time limit checked against the cluster's before the first submission, and the jobs the plugin
would wait on for ever ended as failures that Snakemake retries. Called from the workflow's
`onstart`, which runs in the Snakemake process only, never in a dry run or inside a job; nothing
here runs without the SLURM executor.

What the plugin (2.8.0) waits on for ever, and what ends it here (`check_active_jobs` below):

- a job cancelled with `scancel`: sacct says `CANCELLED by <uid>`, which the plugin matches
  against `CANCELLED` exactly, so it reads as still running;
- a preempted job that SLURM does not requeue (`PreemptMode=CANCEL`): `PREEMPTED`, which the
  plugin only warns about once (one that SLURM requeues runs again and resumes: left alone);
- a job pending for a reason that no wait can meet (PENDING_FOREVER: a request over a
  partition's, QOS's or association's per-job limit, an account or QOS it may not use, a
  dependency that can no longer be satisfied): it is cancelled;
- a job requeued and then cancelled before it ran again: its last accounting record stays
  `REQUEUED`.

Every other state is the plugin's to judge, through its own `check_active_jobs`.
"""

from __future__ import annotations

import json
import re
import subprocess
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drlbench.jobs import checkpoint_paths

#: Pending reasons that waiting cannot change (SLURM's job reason codes, slurm.schedmd.com/job_reason_codes.html).
PENDING_FOREVER = frozenset(
    {
        "PartitionTimeLimit",
        "PartitionNodeLimit",
        "PartitionConfig",
        "BadConstraints",
        "InvalidAccount",
        "InvalidQOS",
        "AccountNotAllowed",
        "QOSNotAllowed",
        "DependencyNeverSatisfied",
    }
)
#: ... and every per-job limit of a QOS or association (QOSMaxWallDurationPerJobLimit, AssocMaxCpuPerJobLimit, ...).
PER_JOB_LIMIT = re.compile(r"(QOS|Assoc)Max\w*PerJob\w*")

Run = Callable[..., str]


def command_output(*command: str, timeout: float = 60) -> str:
    """A SLURM command's standard output; CalledProcessError (with its stderr) where it fails."""
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, check=True).stdout


def slurm_minutes(text: str) -> float | None:
    """Minutes of a SLURM duration ('2-00:00:00', '12:00:00', '30:00', '45'); None for no limit
    ('UNLIMITED', 'INFINITE', 'N/A', '')."""
    text = text.strip()
    if text.upper() in ("UNLIMITED", "INFINITE", "N/A", "NONE", ""):
        return None
    days, _, clock = text.rpartition("-")
    parts = [float(part) for part in clock.split(":")]
    if len(parts) == 1:  # minutes alone
        parts = [0.0, parts[0], 0.0]
    elif len(parts) == 2:  # minutes:seconds
        parts = [0.0, *parts]
    hours, minutes, seconds = parts
    return (float(days or 0) * 24 + hours) * 60 + minutes + seconds / 60


@dataclass(frozen=True)
class Limit:
    """The longest job a partition lets run: `minutes` (None: none), and what sets it."""

    minutes: float | None
    source: str


def partition_limits(partition: str | None, qos: str | None = None, run: Run = command_output) -> list[Limit]:
    """The partition's MaxTime, its QOS's MaxWall and the requested QOS's MaxWall (`partition`
    None: the cluster's default partition)."""
    if partition is None:
        lines = run("scontrol", "show", "partition", "--oneliner").splitlines()
        line = next((line for line in lines if " Default=YES " in f" {line} "), None)
        if line is None:
            return []
    else:
        try:
            line = run("scontrol", "show", "partition", partition, "--oneliner")
        except subprocess.CalledProcessError as error:
            raise ValueError(f"SLURM partition '{partition}' cannot be read ({(error.stderr or '').strip() or error}): check slurm_partition") from error
    fields = dict(item.split("=", 1) for item in line.split() if "=" in item)
    name = fields.get("PartitionName", partition)
    limits = [Limit(slurm_minutes(fields.get("MaxTime", "")), f"partition '{name}' (MaxTime)")]
    for source, name_of_qos in (("the partition's QOS", fields.get("QoS", "N/A")), ("the requested QOS", qos)):
        if name_of_qos and name_of_qos != "N/A":
            try:
                wall = run("sacctmgr", "-n", "-P", "show", "qos", name_of_qos, "format=MaxWall").strip()
            except (OSError, subprocess.SubprocessError):  # no accounting to ask: the partition's limit stands
                continue
            limits.append(Limit(slurm_minutes(wall), f"{source} '{name_of_qos}' (MaxWall)"))
    return limits


def check_time_limit(max_runtime: int, partition: str | None, qos: str | None = None, run: Run = command_output) -> None:
    """Raise ValueError naming the partition (or QOS) and both values where cluster.max_runtime
    exceeds what it allows: such a job would pend for ever (or be refused)."""
    for limit in partition_limits(partition, qos, run):
        if limit.minutes is not None and max_runtime > limit.minutes:
            raise ValueError(
                f"config key 'cluster.max_runtime' is {max_runtime} minutes, but {limit.source} allows at most "
                f"{limit.minutes:g} min: set cluster.max_runtime to {int(limit.minutes)} or less "
                f"(in an overlay: cluster: {{max_runtime: {int(limit.minutes)}}}), or choose another partition"
            )


@dataclass(frozen=True)
class Ending:
    """Why a job the plugin would wait on has ended; `cancel`: it still sits in the queue."""

    reason: str
    cancel: bool = False


def ending(queued: tuple[str, str] | None, accounted: str | None) -> Ending | None:
    """How a job ended that the plugin would take as still running, or None (the plugin judges).
    queued: (state, reason) from squeue, None where the controller no longer knows the job;
    accounted: its state in sacct, if any."""
    if queued is not None:
        state, reason = queued
        if state == "CANCELLED":
            return Ending("cancelled (scancel, or an administrator)")
        if state == "PREEMPTED":
            return Ending("preempted, and not requeued by SLURM", cancel=True)
        if state == "PENDING" and (reason in PENDING_FOREVER or PER_JOB_LIMIT.fullmatch(reason)):
            return Ending(f"pending for a reason no wait can change ({reason}): cancelled", cancel=True)
        return None
    accounted = accounted or ""
    if accounted.startswith("CANCELLED"):
        return Ending(f"cancelled ({accounted})")
    if accounted in ("PREEMPTED", "REQUEUED"):
        return Ending(f"gone from the queue, its last record {accounted} (cancelled before it ran again)")
    return None


def ended_jobs(name: str, job_ids: Iterable[str], run: Run = command_output) -> dict[str, Ending]:
    """{job id: Ending} for those of `job_ids` (of the jobs named `name`: one Snakemake run's) that
    have ended in a way the plugin does not see; {} where squeue cannot be asked."""
    job_ids = list(job_ids)
    if not job_ids:
        return {}
    try:
        queue = run("squeue", "-h", "--states=all", "--name", name, "-o", "%i|%T|%r")
    except (OSError, subprocess.SubprocessError):
        return {}
    queued = {}
    for line in queue.splitlines():
        job, _, rest = line.strip().partition("|")
        state, _, reason = rest.partition("|")
        queued[job] = (state, reason)
    gone = [job for job in job_ids if job not in queued]
    accounted: dict[str, str] = {}
    if gone:
        try:
            for line in run("sacct", "-X", "-P", "-n", "-j", ",".join(gone), "-o", "JobIdRaw,State").splitlines():
                job, _, state = line.strip().partition("|")
                accounted[job] = state
        except (OSError, subprocess.SubprocessError):
            pass
    endings = {job: ending(queued.get(job), accounted.get(job)) for job in job_ids}
    return {job: end for job, end in endings.items() if end is not None}


def record_ending(key: str, job_id: str, end: Ending, root: str | Path = ".") -> None:
    """Leave the ending where the status command finds it (the run's scheduler record)."""
    from drlbench.store import outputs  # here: it imports pandas, which only an ending needs

    directory = checkpoint_paths.checkpoint_dir(key, root)
    directory.mkdir(parents=True, exist_ok=True)
    record = {"slurm_job_id": job_id, "error": f"SLURM job {job_id} {end.reason}", "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    outputs.write_text(json.dumps(record), checkpoint_paths.scheduler_path(directory))


def install(executor_class: Any, run: Run = command_output) -> None:
    """Wrap the plugin's `check_active_jobs` (the executor interface's hook: it reports each
    finished job and yields the running ones) so that the endings above are reported as errors,
    which Snakemake retries like any failed job. Idempotent."""
    original = executor_class.check_active_jobs
    if getattr(original, "drlbench", False):
        return

    async def check_active_jobs(self, active_jobs):
        endings = ended_jobs(self.run_uuid, [job.external_jobid for job in active_jobs], run)
        for job in active_jobs:
            end = endings.get(job.external_jobid)
            if end is None:
                continue
            if end.cancel:
                try:
                    run("scancel", job.external_jobid)
                except (OSError, subprocess.SubprocessError) as error:
                    self.logger.warning(f"scancel {job.external_jobid} failed: {error}")
            if job.job.name == "train":
                record_ending(job.job.wildcards["run"], job.external_jobid, end)
            log = job.aux.get("slurm_logfile")
            self.report_job_error(job, msg=f"SLURM job {job.external_jobid} {end.reason}", aux_logs=[str(log)] if log else [])
        async for job in original(self, [job for job in active_jobs if job.external_jobid not in endings]):
            yield job

    check_active_jobs.drlbench = True
    executor_class.check_active_jobs = check_active_jobs


def on_start(workflow: Any, config: Mapping[str, Any], train_jobs: list[Any], run: Run = command_output) -> None:
    """The workflow's `onstart` under the SLURM executor: the limit checked against the partition
    every train job is submitted to, then the status hook installed."""
    plugin = workflow.executor_plugin
    qos = getattr(workflow.executor_settings, "qos", None)
    for partition in sorted({job.resources.get("slurm_partition") or "" for job in train_jobs}):
        check_time_limit(config["cluster"]["max_runtime"], partition or None, qos, run)
    install(plugin.executor, run)
