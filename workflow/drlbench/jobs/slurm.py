"""The Snakemake side of a SLURM run (`--executor slurm`, snakemake-executor-plugin-slurm): the
plugin's internals checked, the time limit checked against the cluster's before the first
submission, the jobs the plugin would wait on for ever ended as failures that Snakemake retries,
and the live jobs of an earlier invocation adopted instead of submitted again. Called from the
workflow's `onstart`, which runs in the Snakemake process only, never in a dry run or inside a
job; nothing here runs without the SLURM executor. docs/cluster.md ("No failure waits for ever",
"A restarted workflow adopts its live jobs") states each case with SLURM 22.05's source.

What the plugin (2.8.0) waits on for ever, and what ends it here (`check_active_jobs` below):

- a job cancelled with `scancel`: sacct says `CANCELLED by <uid>`, which the plugin matches
  against `CANCELLED` exactly, so it reads as still running;
- a preempted job that SLURM does not requeue (`PreemptMode=CANCEL`): `PREEMPTED`, which the
  plugin only warns about once (one that SLURM requeues runs again and resumes: left alone);
- a job pending for a reason that no wait can meet (PENDING_FOREVER: a request over a
  partition's, QOS's or association's per-job limit, an account or QOS it may not use, a
  dependency that can no longer be satisfied): it is cancelled;
- a job held (HOLD_REASONS, HOLD_DESCRIPTIONS, HOLD_STATES) for `cluster.held_checks` status
  checks in a row, unless the workflow holds it itself (Hooks.own_holds): it is cancelled;
- a job requeued and then cancelled before it ran again: its last accounting record stays
  `REQUEUED`.

Where `cluster.cpu_kind_features` is set, the hook also keeps each run on the CPU kind it started
on (follow_kinds): it records the kind features of the node a run's job first runs on, and gives a
job that requeued itself held the run's constraint and releases it (a hold of the workflow's own).

Every other state of a job the plugin submitted is the plugin's to judge, through its own
`check_active_jobs`; an adopted job, which the plugin cannot see (it queries its own run's job
name only), is judged here by its id. Whatever goes wrong in this module's own logic there is
logged and leaves the jobs to the plugin, so that Snakemake never stops with jobs running.
"""

from __future__ import annotations

import dataclasses
import importlib.metadata
import inspect
import json
import logging
import math
import os
import pwd
import re
import shlex
import subprocess
import time
from collections.abc import Callable, Collection, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from drlbench.jobs import checkpoint_paths

#: Snakemake's own logger, whose handlers print to the user (a logger of this module's name has none).
log = logging.getLogger("snakemake.logging")

#: The plugin whose internals the hooks rely on, and the version they were written against (envs/slurm-requirements.txt pins it).
PLUGIN = "snakemake-executor-plugin-slurm"
PINNED_PLUGIN = "2.8.0"
#: What the hooks call or replace on the plugin's Executor.
EXECUTOR_METHODS = ("check_active_jobs", "run_job", "report_job_error", "report_job_success", "report_job_submission")

#: Pending reasons that waiting cannot change (SLURM 22.05's sources: docs/cluster.md's table).
PENDING_FOREVER = frozenset(
    {
        "PartitionTimeLimit",
        "PartitionConfig",
        "InvalidAccount",
        "InvalidQOS",
        "AccountNotAllowed",
        "QOSNotAllowed",
        "DependencyNeverSatisfied",
    }
)
#: ... and every per-job limit of a QOS or association (QOSMaxWallDurationPerJobLimit, AssocMaxCpuPerJobLimit, ...).
PER_JOB_LIMIT = re.compile(r"(QOS|Assoc)Max\w*PerJob\w*")

#: Holds: squeue's %r code, or the description it prints instead (job_mgr.c, _job_requeue_op), or %T's state flag.
HOLD_REASONS = frozenset({"JobHeldAdmin", "JobHeldUser", "JobHoldMaxRequeue"})
HOLD_DESCRIPTIONS = frozenset({"launch failed requeued held", "job requeued in held state", "job requeued in special exit state"})
HOLD_STATES = frozenset({"REQUEUE_HOLD", "SPECIAL_EXIT", "RESV_DEL_HOLD"})
#: A reason SLURM 22.05 changes only when node features change or the job is updated (no node of
#: the partition has the requested features): waited on like a hold, a bounded number of checks.
BOUNDED_REASONS = frozenset({"BadConstraints"})

#: squeue's states (%T) of a job that will not run again; any other is live.
TERMINAL = frozenset({"COMPLETED", "CANCELLED", "FAILED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "BOOT_FAIL", "DEADLINE", "OUT_OF_MEMORY", "REVOKED"})
#: Live states of a job that has started (the rest wait to start).
STARTED = frozenset({"RUNNING", "SUSPENDED", "CONFIGURING", "COMPLETING", "STAGE_OUT", "SIGNALING", "RESIZING", "STOPPED"})
#: The states an adopted job fails in (CANCELLED* too), as the plugin's own list.
FAILED = frozenset({"FAILED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE"})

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


# ----------------------------------------------------------------------------------------------
# The plugin's internals
# ----------------------------------------------------------------------------------------------


def plugin_problems(executor_class: Any, job_info_class: Any) -> list[str]:
    """What the hooks rely on that the plugin lacks ([] where nothing): Executor's methods, the
    run_uuid each instance sets in __post_init__ (its job name), SubmittedJobInfo's fields."""
    problems = [f"Executor.{name}" for name in EXECUTOR_METHODS if not callable(getattr(executor_class, name, None))]
    try:
        source = inspect.getsource(executor_class.__post_init__)
    except (AttributeError, OSError, TypeError):  # no source to read (a compiled install): the wrapper's own guard stands
        source = "self.run_uuid ="
    if "self.run_uuid =" not in source:
        problems.append("Executor.run_uuid (set per instance in __post_init__)")
    fields = {item.name for item in dataclasses.fields(job_info_class)} if dataclasses.is_dataclass(job_info_class) else set()
    problems += [f"SubmittedJobInfo.{name}" for name in ("external_jobid", "aux") if name not in fields]
    return problems


def plugin_version() -> str:
    """The installed plugin's version ('not installed' where pip has no record of it)."""
    try:
        return importlib.metadata.version(PLUGIN)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def check_plugin(executor_class: Any, job_info_class: Any = None, version: str | None = None) -> None:
    """Raise RuntimeError naming what the hooks rely on and the plugin lacks, and the version found;
    warn where the version is not the pinned one but has all of it."""
    version = version or plugin_version()
    if job_info_class is None:
        job_info_class = getattr(inspect.getmodule(executor_class), "SubmittedJobInfo", None)
    problems = plugin_problems(executor_class, job_info_class)
    if problems:
        raise RuntimeError(
            f"{PLUGIN} {version} lacks what drlbench.jobs.slurm relies on: {', '.join(problems)}; "
            f"install the pinned version (pip install -r envs/slurm-requirements.txt: {PLUGIN}=={PINNED_PLUGIN})"
        )
    if version != PINNED_PLUGIN:
        log.warning(f"{PLUGIN} {version} is not the pinned {PINNED_PLUGIN} (envs/slurm-requirements.txt); its internals the SLURM hooks use are there")


# ----------------------------------------------------------------------------------------------
# The time limit
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Limit:
    """The longest job a partition lets run: `minutes` (None: none), and what sets it."""

    minutes: float | None
    source: str


@dataclass(frozen=True)
class Qos:
    """A QOS's MaxWall (`minutes`, None: none) and flags (sacctmgr's words: OverPartQOS, PartitionTimeLimit, ...)."""

    name: str
    minutes: float | None
    flags: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Association:
    """A user's association with an account (sacctmgr show assoc: its parents' limits included)."""

    user: str
    account: str
    partition: str
    minutes: float | None
    default_qos: str
    qos: tuple[str, ...]

    def source(self) -> str:
        """What its MaxWall is called in an error."""
        partition = f", partition {self.partition}" if self.partition else ""
        return f"the association (user {self.user}, account {self.account}{partition}) MaxWall"

    def job_qos(self) -> tuple[str, str]:
        """The QOS a job of this association gets when it asks for none, and what it is called
        (assoc_mgr.c, assoc_mgr_get_default_qos_info: the default QOS, else the only one, else normal)."""
        if self.default_qos:
            return self.default_qos, "the association's default QOS"
        if len(self.qos) == 1:
            return self.qos[0], "the association's only QOS"
        return "normal", "the default QOS"


def user_name() -> str:
    """The user SLURM knows this process as (its uid's name)."""
    return pwd.getpwuid(os.getuid()).pw_name


def partition_fields(partition: str | None, run: Run = command_output) -> dict[str, str] | None:
    """`scontrol show partition` as {key: value} (`partition` None: the default partition; None
    where there is none). ValueError naming slurm_partition where a named one cannot be read."""
    if partition is None:
        lines = run("scontrol", "show", "partition", "--oneliner").splitlines()
        line = next((line for line in lines if " Default=YES " in f" {line} "), None)
        if line is None:
            return None
    else:
        try:
            line = run("scontrol", "show", "partition", partition, "--oneliner")
        except subprocess.CalledProcessError as error:
            raise ValueError(f"SLURM partition '{partition}' cannot be read ({(error.stderr or '').strip() or error}): check slurm_partition") from error
    return dict(item.split("=", 1) for item in line.split() if "=" in item)


def controller_config(run: Run = command_output) -> dict[str, str]:
    """`scontrol show config` as {key: value}; {} where it cannot be read."""
    try:
        text = run("scontrol", "show", "config")
    except (OSError, subprocess.SubprocessError):
        return {}
    pairs = (line.split("=", 1) for line in text.splitlines() if "=" in line)
    return {key.strip(): value.strip() for key, value in pairs}


def limits_enforced(config: Mapping[str, str]) -> bool:
    """Whether the controller enforces QOS and association limits: AccountingStorageEnforce names
    `limits` (scontrol prints it for limits, safe and all); True where the setting is unknown."""
    value = config.get("AccountingStorageEnforce")
    return value is None or "limits" in value.split(",")


def read_qos(name: str, run: Run = command_output) -> Qos | None:
    """The QOS's MaxWall and flags; None where sacctmgr cannot be asked (no accounting)."""
    try:
        text = run("sacctmgr", "-n", "-P", "show", "qos", name, "format=MaxWall,Flags")
    except (OSError, subprocess.SubprocessError):
        return None
    line = next((line.strip() for line in text.splitlines() if line.strip()), "")
    wall, _, flags = line.partition("|")
    return Qos(name, slurm_minutes(wall), frozenset(flag for flag in flags.split(",") if flag))


def default_account(user: str, run: Run = command_output) -> str | None:
    """The user's default account (sacctmgr show user); None where there is none or no accounting."""
    try:
        text = run("sacctmgr", "-n", "-P", "show", "user", user, "format=DefaultAccount")
    except (OSError, subprocess.SubprocessError):
        return None
    return next((line.strip() for line in text.splitlines() if line.strip()), None)


def association(user: str, account: str, partition: str, run: Run = command_output, cluster: str | None = None) -> Association | None:
    """The association a job of `user` under `account` in `partition` runs under (on `cluster`,
    where named): the one of that partition, else the account's general one, with its parents'
    limits (sacctmgr includes them unless asked WOPLimits); None where there is none or no accounting."""
    where = ["where", f"user={user}", f"account={account}", *([f"cluster={cluster}"] if cluster else [])]
    try:
        text = run("sacctmgr", "-n", "-P", "show", "assoc", *where, "format=Account,User,Partition,MaxWall,DefaultQOS,QOS")
    except (OSError, subprocess.SubprocessError):
        return None
    rows = [line.strip().split("|") for line in text.splitlines() if line.count("|") >= 5]
    for wanted in (partition, ""):
        for row in rows:
            if row[2] == wanted:
                return Association(row[1] or user, row[0] or account, row[2], slurm_minutes(row[3]), row[4], tuple(q for q in row[5].split(",") if q))
    return None


def qos_in(arguments: str) -> str | None:
    """The QOS that sbatch arguments ask for (`--qos=X`, `--qos X`, `-q X`, `-qX`; the last one
    wins, as in sbatch), or None. ValueError naming slurm_extra where they cannot be split."""
    try:
        words = shlex.split(arguments)
    except ValueError as error:
        raise ValueError(f"a train job's slurm_extra cannot be read as sbatch arguments ({error}): check its quotes") from error
    found = None
    for i, word in enumerate(words):
        if word.startswith("--qos="):
            found = word.split("=", 1)[1]
        elif word in ("--qos", "-q") and i + 1 < len(words):
            found = words[i + 1]
        elif word.startswith("-q") and len(word) > 2:
            found = word[2:]
    return found


def requested_qos(resources: Mapping[str, Any], setting: str | None = None) -> str | None:
    """The QOS a job asks for, as sbatch reads the plugin's command line (the last --qos wins): its
    slurm_extra's, else the executor's qos setting, else its qos resource; None for none."""
    return qos_in(str(resources.get("slurm_extra") or "")) or setting or resources.get("qos") or None


def requested_account(resources: Mapping[str, Any]) -> str | None:
    """The account a job is submitted under: the first of its slurm_account resource (the plugin
    submits with that one), None where it names none (the user's default account, then)."""
    accounts = [account for account in re.split(r"[,\s]+", str(resources.get("slurm_account") or "")) if account]
    return accounts[0] if accounts else None


def partition_limits(
    partition: str | None, qos: str | None = None, run: Run = command_output, account: str | None = None, user: str | None = None
) -> list[Limit]:
    """The limits a job's time limit must meet in one partition (`partition` None: the default
    one), as SLURM 22.05 applies them: the partition's MaxTime (unless the job's QOS has the flag
    PartitionTimeLimit); and, where the controller enforces limits, the first MaxWall of the
    partition's QOS and the job's QOS (the requested one, else its association's default; the job's
    first if it has the flag OverPartQOS), else the association's MaxWall. Where sacctmgr cannot be
    asked, the partition's MaxTime alone."""
    fields = partition_fields(partition, run)
    if fields is None:
        return []
    name = fields.get("PartitionName", partition or "")
    max_time = Limit(slurm_minutes(fields.get("MaxTime", "")), f"partition '{name}' (MaxTime)")
    config = controller_config(run)
    if not limits_enforced(config):
        return [max_time]
    user = user or user_name()
    account = account or default_account(user, run)
    assoc = association(user, account, name, run, config.get("ClusterName")) if account else None
    candidates = []
    part_qos = fields.get("QoS", "N/A")
    if part_qos and part_qos != "N/A":
        candidates.append((part_qos, "the partition's QOS"))
    job_qos = (qos, "the requested QOS") if qos else assoc.job_qos() if assoc else None
    found: dict[str, Qos] = {}
    for qos_name, _ in [*candidates, *([job_qos] if job_qos else [])]:
        read = read_qos(qos_name, run)
        if read is None:  # no accounting to ask: the partition's limit stands
            return [max_time]
        found[qos_name] = read
    if job_qos and "OverPartQOS" in found[job_qos[0]].flags:
        candidates.insert(0, job_qos)
    elif job_qos:
        candidates.append(job_qos)
    limits = [] if job_qos and "PartitionTimeLimit" in found[job_qos[0]].flags else [max_time]
    wall = next(((found[qos_name], what) for qos_name, what in candidates if found[qos_name].minutes is not None), None)
    if wall is not None:
        limits.append(Limit(wall[0].minutes, f"{wall[1]} '{wall[0].name}' (MaxWall)"))
    elif assoc is not None:
        limits.append(Limit(assoc.minutes, assoc.source()))
    return limits


def check_time_limit(
    max_runtime: int, partition: str | None, qos: str | None = None, run: Run = command_output, account: str | None = None, user: str | None = None
) -> None:
    """Raise ValueError naming each limit's source and value where cluster.max_runtime exceeds what
    the partition allows: such a job would pend for ever (or be refused). For several partitions
    ('a,b'), only where none allows it: SLURM runs the job in one that does."""
    names = [name.strip() for name in partition.split(",") if name.strip()] if partition else [None]
    refusals = []
    for name in names:
        over = [limit for limit in partition_limits(name, qos, run, account, user) if limit.minutes is not None and max_runtime > limit.minutes]
        if not over:
            return
        tightest = min(over, key=lambda limit: limit.minutes)
        named = len(names) == 1 or f"partition {name}" in tightest.source.replace("'", "")  # MaxTime's, a partition's own association
        refusals.append((tightest.minutes, f"{tightest.source}{'' if named else f' in partition {name!r}'} allows at most {tightest.minutes:g} min"))
    best = int(max(minutes for minutes, _ in refusals))
    what = refusals[0][1] if len(refusals) == 1 else f"no partition of '{partition}' allows it: " + "; ".join(text for _, text in refusals)
    raise ValueError(
        f"config key 'cluster.max_runtime' is {max_runtime} minutes, but {what}: set cluster.max_runtime to {best} or less "
        f"(in an overlay: cluster: {{max_runtime: {best}}}), or choose another partition"
    )


# ----------------------------------------------------------------------------------------------
# The status hook
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Ending:
    """Why a job the plugin would wait on has ended (`success`: an adopted job that completed; any
    other is an error); `cancel`: it still sits in the queue; `record`: the run's scheduler record
    says so (an adopted job's failure is the plugin's kind: training leaves its own record)."""

    reason: str
    cancel: bool = False
    success: bool = False
    record: bool = True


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


def hold_of(state: str, reason: str) -> str | None:
    """What holds a job, from squeue's state (%T) and reason (%r: a code, or a description in its
    place), or None where it is not held."""
    if state in HOLD_STATES:
        return reason if reason in HOLD_REASONS | HOLD_DESCRIPTIONS else state
    if state == "PENDING" and (reason in HOLD_REASONS or reason in HOLD_DESCRIPTIONS or reason in BOUNDED_REASONS):
        return reason
    return None


def held_counts(counts: Mapping[str, int], queued: Mapping[str, tuple[str, str]], own: Collection[str] = ()) -> dict[str, int]:
    """The consecutive status checks each job of `queued` ({job id: (state, reason)}: this check's
    squeue) has been held, this check included (`counts`: before it). A job that is not held, or
    that the workflow holds itself (`own`), is left out: its count starts again."""
    return {job: counts.get(job, 0) + 1 for job, (state, reason) in queued.items() if job not in own and hold_of(state, reason)}


def hold_ending(job_id: str, hold: str, checks: int) -> Ending:
    """A held job's ending: cancelled, naming what held it and how to release it next time."""
    held = f"for {checks} status checks in a row (cluster.held_checks): cancelled. Next time"
    release = f"scontrol release {job_id}"
    if hold == "JobHeldAdmin":
        return Ending(f"held by an administrator (JobHeldAdmin) {held} ask the administrator to release it sooner ({release}; a user cannot)", cancel=True)
    if hold in ("JobHoldMaxRequeue", "REQUEUE_HOLD"):
        why = "the controller requeued it after failed launches more often than MAX_BATCH_REQUEUE, 5, allows"
        return Ending(f"held after too many automatic requeues ({hold}: {why}) {held} find why it fails to start (sinfo -R), then {release}", cancel=True)
    if hold == "launch failed requeued held":
        why = "a prolog or the node's job setup failed, and SLURM drained the node"
        return Ending(f"held after its launch failed ({hold}: {why}) {held} repair and resume the node (sinfo -R), then {release}", cancel=True)
    if hold == "BadConstraints":
        why = "no node of its partition has the features, CPUs or memory it asks for (--constraint, slurm_extra)"
        return Ending(f"pending with BadConstraints ({why}) {held} check its constraint against sinfo -o '%N %f'", cancel=True)
    if hold == "RESV_DEL_HOLD":
        return Ending(f"held because its reservation was deleted (RESV_DEL_HOLD) {held} release it sooner: {release}", cancel=True)
    return Ending(f"held ({hold}: scontrol hold, uhold or requeuehold) {held} release it sooner: {release} (its user may)", cancel=True)


def adopted_ending(queued: tuple[str, str] | None, accounted: str | None) -> Ending | None:
    """How an adopted job ended where `ending` found nothing: completed (a success), failed (an
    error), or None while it is queued or running. Gone from the queue with no accounting record
    it counts as completed, as the plugin counts an unknown state: Snakemake then checks its
    outputs."""
    state = queued[0] if queued is not None else (accounted or "COMPLETED")
    if state == "COMPLETED":
        return Ending("completed", success=True, record=False)
    if state in FAILED:
        return Ending(f"ended {state}", record=False)
    return None


def queue_states(run: Run = command_output, name: str | None = None, job_ids: Iterable[str] = ()) -> dict[str, tuple[str, str]] | None:
    """{job id: (state, reason)} from squeue, of the jobs named `name` or of `job_ids`; None where
    squeue cannot be asked."""
    selection = ("--name", name) if name is not None else ("-j", ",".join(job_ids))
    try:
        text = run("squeue", "-h", "--states=all", *selection, "-o", "%i|%T|%r")
    except subprocess.CalledProcessError as error:
        if "Invalid job id" in (error.stderr or ""):  # squeue -j of ids the controller no longer knows, each of them
            return {}
        return None
    except (OSError, subprocess.SubprocessError):
        return None
    queued = {}
    for line in text.splitlines():
        job, _, rest = line.strip().partition("|")
        state, _, reason = rest.partition("|")
        if job:
            queued[job] = (state, reason)
    return queued


def accounting_states(job_ids: Iterable[str], run: Run = command_output) -> dict[str, str]:
    """{job id: its state in sacct} ({} where sacct cannot be asked)."""
    job_ids = list(job_ids)
    if not job_ids:
        return {}
    try:
        text = run("sacct", "-X", "-P", "-n", "-j", ",".join(job_ids), "-o", "JobIdRaw,State")
    except (OSError, subprocess.SubprocessError):
        return {}
    states = {}
    for line in text.splitlines():
        job, _, state = line.strip().partition("|")
        states[job] = state
    return states


@dataclass
class Hooks:
    """What the hooks keep between calls, one per Snakemake process."""

    #: cluster.held_checks: status checks a held job waits before it is cancelled (on_start passes the config's).
    held_checks: float = math.inf
    #: Job ids the workflow holds itself (it will requeue-hold jobs to change them): never counted.
    own_holds: set[str] = field(default_factory=set)
    #: {job id: consecutive status checks held}.
    held: dict[str, int] = field(default_factory=dict)
    #: {run key: the live job of an earlier invocation its train job adopts}, consumed by run_job.
    adoptable: dict[str, QueuedJob] = field(default_factory=dict)
    #: cluster.cpu_kind_features: node features that describe a CPU kind (empty: runs go to any node).
    kind_features: tuple[str, ...] = ()


def ended_jobs(name: str, job_ids: Iterable[str], run: Run = command_output, hooks: Hooks | None = None, adopted: Collection[str] = ()) -> dict[str, Ending]:
    """{job id: Ending} for those of `job_ids` that have ended in a way the plugin does not see:
    the plugin's own (the jobs named `name`: one Snakemake run's) and the `adopted` ones (asked
    by id; their completions and failures too). A job held `hooks.held_checks` checks in a row
    ends (hooks: the counts, advanced by this check); {} for jobs squeue cannot be asked about."""
    job_ids = list(job_ids)
    if not job_ids:
        return {}
    queued: dict[str, tuple[str, str]] = {}
    asked: set[str] = set()

    def ask(group: list[str], **selection: Any) -> None:
        answer = queue_states(run, **selection) if group else None
        if answer is not None:
            queued.update({job: answer[job] for job in group if job in answer})
            asked.update(group)

    theirs = [job for job in job_ids if job in adopted]
    ask([job for job in job_ids if job not in adopted], name=name)
    ask(theirs, job_ids=theirs)
    if hooks is not None:  # counts of jobs squeue was not asked about this time stand
        kept = {job: count for job, count in hooks.held.items() if job in job_ids and job not in asked}
        hooks.held = kept | held_counts(hooks.held, queued, hooks.own_holds)
    accounted = accounting_states([job for job in job_ids if job in asked and job not in queued], run)
    endings = {}
    for job in (job for job in job_ids if job in asked):
        if hooks is not None and hooks.held.get(job, 0) >= hooks.held_checks:
            end = hold_ending(job, hold_of(*queued[job]) or "", hooks.held[job])
        else:
            end = ending(queued.get(job), accounted.get(job))
        if end is None and job in adopted:
            end = adopted_ending(queued.get(job), accounted.get(job))
        if end is not None:
            endings[job] = end
    return endings


def record_ending(key: str, job_id: str, end: Ending, root: str | Path = ".") -> None:
    """Leave the ending where the status command finds it (the run's scheduler record)."""
    from drlbench.store import outputs  # here: it imports pandas, which only an ending needs

    directory = checkpoint_paths.checkpoint_dir(key, root)
    directory.mkdir(parents=True, exist_ok=True)
    record = {"slurm_job_id": job_id, "error": f"SLURM job {job_id} {end.reason}", "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    outputs.write_text(json.dumps(record), checkpoint_paths.scheduler_path(directory))


# ----------------------------------------------------------------------------------------------
# Adoption
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class QueuedJob:
    """One of this user's jobs in squeue: id, state, reason, name (the plugin's run_uuid), comment
    (the plugin's rule and wildcards) and work directory."""

    job_id: str
    state: str
    reason: str
    name: str
    comment: str
    workdir: str


def queued_jobs(run: Run = command_output) -> list[QueuedJob] | None:
    """This user's jobs that the controller knows; None where squeue cannot be asked."""
    try:
        text = run("squeue", "-h", "--me", "--states=all", "-o", "%i|%T|%r|%j|%k|%Z")
    except (OSError, subprocess.SubprocessError):
        return None
    return [QueuedJob(*line.strip().split("|", 5)) for line in text.splitlines() if line.count("|") >= 5]


def wildcards_text(key: str) -> str:
    """A train job's wildcards as the plugin writes them into its comment and log path (utils.get_job_wildcards)."""
    return key.replace("/", "_")


def comment_of(key: str) -> str:
    """The comment the plugin gives a run's train job (its run_job: rule_<rule>_wildcards_<wildcards>)."""
    return f"rule_train_wildcards_{wildcards_text(key)}"


def same_directory(a: str, b: str) -> bool:
    """Whether two paths name one directory (squeue's %Z and the workflow's work directory)."""
    return os.path.realpath(a) == os.path.realpath(b)


def live_runs(queue: Iterable[QueuedJob], keys: Iterable[str], workdir: str, own_name: str | None = None) -> dict[str, list[QueuedJob]]:
    """{run key: its live jobs} among `queue`: not ended, submitted from `workdir` (not another
    clone's), not named `own_name` (this invocation's), with the comment of a run of `keys`, one
    run only (a comment two keys share is skipped)."""
    by_comment: dict[str, list[str]] = {}
    for key in set(keys):
        by_comment.setdefault(comment_of(key), []).append(key)
    runs: dict[str, list[QueuedJob]] = {}
    for job in queue:
        matched = by_comment.get(job.comment, [])
        if job.state in TERMINAL or job.name == own_name or len(matched) != 1 or not same_directory(job.workdir, workdir):
            continue
        runs.setdefault(matched[0], []).append(job)
    return runs


def adoption(jobs: Iterable[QueuedJob]) -> tuple[QueuedJob, list[QueuedJob]]:
    """Of one run's live jobs, the one to adopt and the duplicates to cancel: the earliest started
    one, else the earliest waiting one; every other waiting one is cancelled (it has not started:
    nothing is lost), other started ones are left (the run's lease keeps them from writing)."""
    order = sorted(jobs, key=lambda job: (job.state not in STARTED, int(job.job_id) if job.job_id.isdigit() else float("inf"), job.job_id))
    adopted = order[0]
    return adopted, [job for job in order[1:] if job.state not in STARTED]


def prepare_adoption(hooks: Hooks, keys: Iterable[str], workdir: str, run: Run = command_output) -> None:
    """Find the live train jobs of earlier invocations (hooks.adoptable) and cancel their pending duplicates."""
    queue = queued_jobs(run)
    if not queue:
        return
    for key, jobs in live_runs(queue, keys, workdir).items():
        adopted, duplicates = adoption(jobs)
        hooks.adoptable[key] = adopted
        for job in duplicates:
            try:
                run("scancel", job.job_id)
                log.info(f"cancelled SLURM job {job.job_id} ({job.state}): a duplicate of job {adopted.job_id} for run {key}, of an earlier invocation")
            except (OSError, subprocess.SubprocessError) as error:
                log.warning(f"scancel {job.job_id} (a duplicate of job {adopted.job_id} for run {key}) failed: {error}")
    if hooks.adoptable:
        log.info(f"{len(hooks.adoptable)} train jobs of an earlier invocation are still queued or running: adopted as their runs come up")


def take_adoptable(hooks: Hooks, job: Any, own_name: str | None) -> QueuedJob | None:
    """The live job of an earlier invocation that a train job adopts, consumed (a retry submits
    anew); None for any other job."""
    if job.is_group() or job.name != "train":
        return None
    adopted = hooks.adoptable.pop(job.wildcards["run"], None)
    return None if adopted is None or adopted.name == own_name else adopted


def adopted_job_info(job_info_class: Any, job: Any, adopted: QueuedJob, logdir: str | Path | None) -> Any:
    """What the executor is told of an adopted job: its id, the log the plugin gave it (where that
    file is there) and a mark that this module judges it."""
    log_file = Path(logdir or ".snakemake/slurm_logs") / f"rule_{job.name}" / wildcards_text(job.wildcards["run"]) / f"{adopted.job_id}.log"
    aux = {"slurm_logfile": log_file} if log_file.exists() else {}
    return job_info_class(job, external_jobid=adopted.job_id, aux={**aux, "drlbench_adopted": True})


def train_keys(active_jobs: Iterable[Any]) -> dict[str, str]:
    """{job id: run key} of the train jobs among the executor's active ones."""
    return {job.external_jobid: job.job.wildcards["run"] for job in active_jobs if job.job.name == "train" and not job.job.is_group()}


def adopted_ids(active_jobs: Iterable[Any]) -> set[str]:
    """The ids of the adopted jobs among the executor's active ones (their aux says so)."""
    return {job.external_jobid for job in active_jobs if isinstance(getattr(job, "aux", None), dict) and job.aux.get("drlbench_adopted")}


# ----------------------------------------------------------------------------------------------
# CPU kinds: a run's later allocations and retries on the kind of node it started on
# ----------------------------------------------------------------------------------------------

#: The description squeue prints as the reason of a job requeued with `scontrol requeuehold` (job_mgr.c, _job_requeue_op).
REQUEUE_HELD = "job requeued in held state"


def constraint_path(key: str, root: str | Path = ".") -> Path:
    """Where a run's CPU-kind features are kept: results/checkpoints/<key>/constraint.json,
    written by the Snakemake process alone (as scheduler.json)."""
    return checkpoint_paths.checkpoint_dir(key, root) / "constraint.json"


def node_features(node: str, run: Run = command_output) -> list[str] | None:
    """A node's AvailableFeatures (`scontrol show node <node> -o`); [] where it has none, None
    where scontrol cannot say (asked again at the next check, not recorded as none)."""
    try:
        text = run("scontrol", "show", "node", node, "-o")
    except (OSError, subprocess.SubprocessError):
        return None
    fields = dict(item.split("=", 1) for item in text.split() if "=" in item)
    value = fields.get("AvailableFeatures", "")
    return [] if value in ("", "(null)") else [feature for feature in value.split(",") if feature]


def kind_features(available: Iterable[str], wanted: Iterable[str]) -> list[str]:
    """Of a node's features, those the site names as describing a CPU kind (cluster.cpu_kind_features), in the site's order."""
    available = set(available)
    return [feature for feature in wanted if feature in available]


def read_constraint(key: str, root: str | Path = ".") -> dict[str, Any] | None:
    """A run's record {"features", "node", "slurm_job_id"}, or None where there is none (or it cannot be read)."""
    try:
        record = json.loads(constraint_path(key, root).read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and isinstance(record.get("features"), list) else None


def constraint_of(key: str, wanted: Iterable[str], root: str | Path = ".") -> str | None:
    """The `--constraint` a run's jobs ask for: its first node's CPU-kind features still named in
    `wanted`, joined with '&'; None (no constraint: Snakemake then drops the resource, and the
    plugin sends no `-C`) where the setting is off or the run has no record yet."""
    wanted = list(wanted)
    record = read_constraint(key, root) if wanted else None  # off: no file read for each of thousands of jobs
    features = kind_features(record["features"], wanted) if record else []
    return "&".join(features) or None


def write_constraint(key: str, job_id: str, node: str, features: list[str], root: str | Path = ".") -> None:
    """Record the CPU-kind features of the node a run first ran on ([] too: it was looked at), in
    the run's checkpoint directory, which must exist; returns nothing, OSError where it cannot."""
    from drlbench.store import outputs  # here: it imports pandas, which only a record needs

    path = constraint_path(key, root)
    outputs.write_text(json.dumps({"features": features, "node": node, "slurm_job_id": job_id}), path)


def first_node(nodes: str) -> str:
    """The first node of squeue's %N (a train job has one; a hostlist like 'c[1-2]' gives 'c1')."""
    head = re.match(r"([^,\[]*)(?:\[(\d+))?", nodes.strip())
    return head.group(1) + (head.group(2) or "") if head else ""


def job_nodes(job_ids: Iterable[str], run: Run = command_output) -> dict[str, tuple[str, str, str]]:
    """{job id: (state, reason, nodes)} from squeue for `job_ids`; {} where squeue cannot say."""
    job_ids = list(job_ids)
    if not job_ids:
        return {}
    try:
        text = run("squeue", "-h", "--states=all", "-j", ",".join(job_ids), "-o", "%i|%T|%r|%N")
    except (OSError, subprocess.SubprocessError):
        return {}
    rows = (line.strip().split("|", 3) for line in text.splitlines() if line.count("|") >= 3)
    return {row[0]: (row[1], row[2], row[3]) for row in rows}


def release_with_constraint(job_id: str, constraint: str | None, run: Run = command_output) -> bool:
    """Give a job held by its own requeue the run's constraint (`scontrol update`, which SLURM
    22.05 lets a job's owner do while it pends) and release it. Returns whether both succeeded."""
    try:
        if constraint:
            run("scontrol", "update", f"jobid={job_id}", f"Features={constraint}")
        run("scontrol", "release", job_id)
    except (OSError, subprocess.SubprocessError) as error:
        stderr = getattr(error, "stderr", None)
        log.warning(
            f"SLURM job {job_id}, requeued held, could not be given its constraint and released ({(stderr or '').strip() or error}): tried again next check"
        )
        return False
    return True


def follow_kinds(hooks: Hooks, train_jobs: Mapping[str, str], run: Run = command_output, root: str | Path = ".") -> None:
    """One status check's part in keeping runs on their CPU kind (cluster.cpu_kind_features;
    nothing where unset). train_jobs: {job id: run key}. A run's job seen running for the first
    time, its training begun, leaves its node's kind features in constraint.json; a job requeued held (its own
    requeue, drlbench.jobs.allocation) is given them and released, as the workflow's own hold:
    in Hooks.own_holds while it waits, counted like any hold where its release fails."""
    if not hooks.kind_features or not train_jobs:
        return
    for job_id, (state, reason, nodes) in job_nodes(train_jobs, run).items():
        key = train_jobs.get(job_id)
        if key is None:
            continue
        # Only into the directory training made (its lease's): never after the run finished and removed it.
        training = checkpoint_paths.checkpoint_dir(key, root).is_dir()
        if state == "RUNNING" and nodes and training and read_constraint(key, root) is None:
            node = first_node(nodes)
            available = node_features(node, run)
            if available is None:
                continue
            features = kind_features(available, hooks.kind_features)
            try:
                write_constraint(key, job_id, node, features, root)
            except OSError:  # the run finished meanwhile (its directory removed): nothing left to keep
                continue
            log.info(
                f"run {key} started on node {node}: its later allocations and retries ask for {' & '.join(features) or 'any node (none of cluster.cpu_kind_features)'}"
            )
        elif state in ("PENDING", "REQUEUE_HOLD") and reason == REQUEUE_HELD:
            constraint = constraint_of(key, hooks.kind_features, root)
            hooks.own_holds.add(job_id)
            if not release_with_constraint(job_id, constraint, run):
                hooks.own_holds.discard(job_id)  # its hold counts from here: no failure waits for ever
        else:
            hooks.own_holds.discard(job_id)


# ----------------------------------------------------------------------------------------------
# Installing the hooks
# ----------------------------------------------------------------------------------------------


def install(executor_class: Any, run: Run = command_output, hooks: Hooks | None = None) -> Hooks:
    """Wrap the plugin's `check_active_jobs` (the executor interface's hook: it reports each
    finished job and yields the running ones) so that the endings above are reported as errors,
    which Snakemake retries like any failed job, and its `run_job` so that a train job adopts its
    run's live job of an earlier invocation. Idempotent; `hooks` replaces the state kept (None:
    the one installed before, or a new one). Returns the state."""
    hooks = hooks or getattr(executor_class, "_drlbench_hooks", None) or Hooks()
    executor_class._drlbench_hooks = hooks
    original = executor_class.check_active_jobs
    if getattr(original, "drlbench", False):
        return hooks
    original_run_job = getattr(executor_class, "run_job", None)
    job_info_class = getattr(inspect.getmodule(executor_class), "SubmittedJobInfo", None)

    def settle(self, job, end):
        """Cancel and record an ending (what may fail here leaves the job to the plugin)."""
        if end.cancel:
            try:
                run("scancel", job.external_jobid)
            except (OSError, subprocess.SubprocessError) as error:
                self.logger.warning(f"scancel {job.external_jobid} failed: {error}")
        if job.job.name == "train" and end.record:
            record_ending(job.job.wildcards["run"], job.external_jobid, end)

    async def check_active_jobs(self, active_jobs):
        adopted = adopted_ids(active_jobs)
        try:  # before the endings: a hold released here is not counted
            if self._drlbench_hooks.kind_features:
                follow_kinds(self._drlbench_hooks, train_keys(active_jobs), run)
        except Exception as error:  # a run that loses its kind is warned, never stopped
            self.logger.warning(f"drlbench.jobs.slurm could not keep runs on their CPU kind this check ({error!r})")
        try:
            endings = ended_jobs(self.run_uuid, [job.external_jobid for job in active_jobs], run, self._drlbench_hooks, adopted)
        except Exception as error:  # never stop Snakemake with jobs running: the plugin checks its own, adopted ones wait
            self.logger.warning(f"drlbench.jobs.slurm's status check failed ({error!r}): the plugin checks its jobs alone this time")
            endings = {}
        to_plugin = []
        for job in active_jobs:
            end = endings.get(job.external_jobid)
            if end is not None:
                try:
                    settle(self, job, end)
                except Exception as error:
                    self.logger.warning(f"drlbench.jobs.slurm could not end SLURM job {job.external_jobid} ({error!r}): left to the next check")
                    end = None
            if end is None:
                if job.external_jobid in adopted:
                    yield job  # the plugin cannot see it (another invocation's job name): still running
                else:
                    to_plugin.append(job)
            elif end.success:
                self.report_job_success(job)
            else:
                log_file = job.aux.get("slurm_logfile")
                self.report_job_error(job, msg=f"SLURM job {job.external_jobid} {end.reason}", aux_logs=[str(log_file)] if log_file else [])
        async for job in original(self, to_plugin):
            yield job

    def run_job(self, job):
        # Runs in the plugin's submission thread, where an exception would lose the job: none leaves here.
        try:
            adopted = take_adoptable(self._drlbench_hooks, job, self.run_uuid)
            info = None if adopted is None else adopted_job_info(job_info_class, job, adopted, getattr(self, "slurm_logdir", None))
        except Exception as error:
            self.logger.warning(f"drlbench.jobs.slurm could not look for a job to adopt ({error!r}): submitting")
            adopted = info = None
        if info is None:
            return original_run_job(self, job)
        (getattr(self, "_report_job_submission_threadsafe", None) or self.report_job_submission)(info)
        self.logger.info(f"adopted SLURM job {adopted.job_id} of an earlier invocation ({adopted.state}) for run {job.wildcards['run']}")

    check_active_jobs.drlbench = True
    executor_class.check_active_jobs = check_active_jobs
    if original_run_job is not None:
        executor_class.run_job = run_job
    return hooks


def on_start(workflow: Any, config: Mapping[str, Any], train_jobs: list[Any], run: Run = command_output) -> Hooks:
    """The workflow's `onstart` under the SLURM executor: the plugin's internals checked, the limit
    checked against every partition, account and QOS the train jobs are submitted with, the live
    train jobs of earlier invocations found for adoption, then the hooks installed. Returns their
    state."""
    plugin = workflow.executor_plugin
    check_plugin(plugin.executor)
    setting = getattr(workflow.executor_settings, "qos", None)
    requests = {
        (str(job.resources.get("slurm_partition") or ""), requested_account(job.resources) or "", requested_qos(job.resources, setting) or "")
        for job in train_jobs
    }
    user = user_name()
    for partition, account, qos in sorted(requests):
        check_time_limit(config["cluster"]["max_runtime"], partition or None, qos or None, run, account or None, user)
    hooks = Hooks(held_checks=config["cluster"]["held_checks"], kind_features=tuple(config["cluster"].get("cpu_kind_features", ())))
    try:
        prepare_adoption(hooks, [job.wildcards["run"] for job in train_jobs], workflow.workdir_init, run)
    except Exception as error:  # adoption saves work; without it each run is submitted, as the plugin would
        log.warning(f"drlbench.jobs.slurm could not look for live jobs of an earlier invocation ({error!r}): every train job is submitted")
        hooks.adoptable.clear()
    return install(plugin.executor, run, hooks)
