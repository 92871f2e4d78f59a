"""Training one run under the thesis's protocol: train to the schedule's total steps; at every
evaluation point (0, the untrained policy, included) evaluate the frozen greedy policy, and keep
a snapshot where the retention setting says so."""

from __future__ import annotations

import contextlib
import json
import logging
import shutil
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd
import torch

from drlbench.jobs import checkpoint_paths, checkpoints, faults, lease, live, tracking
from drlbench.jobs.allocation import Allocation, AllocationEnds, continue_in_next
from drlbench.jobs.callback import EvaluationCallback
from drlbench.jobs.logs import RunLog
from drlbench.jobs.signals import heartbeat, stop_on_signals
from drlbench.plan import runs
from drlbench.plan.software import versions
from drlbench.protocol.evaluation import Evaluator
from drlbench.protocol.models import build_model, make_training_env, resolved_hyperparameters
from drlbench.store import outputs

log = logging.getLogger(__name__)


def train(
    spec: Mapping[str, Any],
    out: Mapping[str, Path],
    eval_envs: int,
    keep_snapshots: Any,
    checkpoint_dir: Path | None = None,
    allocation: Allocation | None = None,
    tensorboard_dir: Path | None = None,
    wandb_group: str | None = None,
) -> None:
    """Run the protocol for one run and write its outputs (`out`: runs.OUTPUTS names to paths),
    resuming from the run's latest checkpoint if it has one.

    spec: runs.run_spec data. eval_envs, keep_snapshots and allocation are execution settings:
    they change neither the rows nor the identity. checkpoint_dir: where the run's checkpoints live
    (default checkpoint_paths.checkpoint_dir(key)); it is removed once the outputs are complete.
    allocation: when the job's time runs out and how often to checkpoint inside an epoch (default:
    never, no end); training raises AllocationEnds at a checkpoint before its end.
    tensorboard_dir: the run's event files (drlbench.jobs.live; default live.tensorboard_dir(key),
    or `tensorboard/` beside a checkpoint_dir given). wandb_group: the run's W&B group where
    tracking is on (drlbench.jobs.tracking).

    The run's lease comes first (drlbench.jobs.lease): while another live process holds the run,
    this one waits and touches none of its files; where that process finished the run meanwhile,
    there is nothing left to do."""
    if runs.protocol_version_of(spec["identity"]) != runs.PROTOCOL_VERSION:
        # Its rows would be this code's under a key that names another version's.
        raise ValueError(
            f"run {spec['key']} was planned for protocol version {runs.protocol_version_of(spec['identity'])}, and this code is "
            f"version {runs.PROTOCOL_VERSION} (drlbench.plan.runs.PROTOCOL_VERSION): plan it again (its key changes with the version)"
        )
    directory = Path(checkpoint_dir) if checkpoint_dir is not None else checkpoint_paths.checkpoint_dir(spec["key"])
    if tensorboard_dir is None:
        tensorboard_dir = directory.parent / "tensorboard" if checkpoint_dir is not None else live.tensorboard_dir(spec["key"])
    progress = RunLog(log, {"run": spec["key"]})
    held = lease.acquire(directory, log=progress.info)
    try:
        if _finished_as(spec, Path(out["manifest"])):
            progress.info("finished meanwhile by the process this one waited for: nothing to do")
            held.release()
            with contextlib.suppress(OSError):  # made for the lease alone
                directory.rmdir()
            return
        _remove_temporary(directory, Path(out["manifest"]).parent)
        checkpoint_paths.failure_path(directory).unlink(missing_ok=True)
        checkpoint_paths.scheduler_path(directory).unlink(missing_ok=True)
        reached = {"timesteps": None}
        try:
            with heartbeat(directory, spec["key"], held.holds), stop_on_signals():
                _train(spec, out, eval_envs, keep_snapshots, directory, Path(tensorboard_dir), progress, reached, allocation, held, wandb_group)
        except BaseException as error:
            failure = {
                "error": f"{type(error).__name__}: {error}",
                "signal": getattr(error, "signal_name", None) or ("SIGINT" if isinstance(error, KeyboardInterrupt) else None),
                "timesteps": reached["timesteps"],
                "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                # Stopped for its allocation's end, to go on in the next: not a failure (drlbench.jobs.status).
                "continues": isinstance(error, AllocationEnds) and error.progressed,
            }
            with contextlib.suppress(OSError):
                if held.holds():
                    outputs.write_text(json.dumps(failure), checkpoint_paths.failure_path(directory))
            raise
        held.check()
        shutil.rmtree(directory, ignore_errors=True)
    finally:
        with contextlib.suppress(OSError):
            held.release()


def _finished_as(spec: Mapping[str, Any], manifest: Path) -> bool:
    """Whether `manifest` is an intact finished run of this spec (identity and schedule): what a
    process that waited for another writer finds where that writer finished the run."""
    try:
        written = json.loads(manifest.read_text())
    except FileNotFoundError:
        return False
    same = written.get("key") == spec["key"] and written.get("identity") == spec["identity"] and written.get("schedule") == spec["schedule"]
    return same and runs.damage_in(manifest.parent) is None


def _remove_temporary(*directories: Path) -> None:
    """The temporary files and directories a killed writer left (checkpoint_paths.is_temporary)."""
    for directory in directories:
        for entry in directory.iterdir() if directory.is_dir() else []:
            if checkpoint_paths.is_temporary(entry.name):
                shutil.rmtree(entry) if entry.is_dir() else entry.unlink()


def _train(
    spec, out, eval_envs, keep_snapshots, directory: Path, tensorboard: Path, progress, reached: dict, allocation: Allocation | None, held, group
) -> None:
    identity = spec["identity"]
    torch.set_num_threads(identity["threads"])
    env = make_training_env(identity)
    model = build_model(identity, env)
    evaluator = Evaluator(identity, eval_envs)
    schedule = runs.Schedule.from_data(spec["schedule"])
    points, total = schedule.points(), schedule.total_steps
    identification = checkpoints.identification(spec)
    snapshots = checkpoint_paths.snapshots_dir(directory)
    keep = runs.kept_snapshots(points, keep_snapshots)

    def save(timesteps: int, state: Mapping[str, Any], inside_epoch: bool) -> None:
        held.check()  # fencing: a process that lost the run writes nothing more
        checkpoints.save(directory, timesteps, identification, model, state, inside_epoch)
        reached["timesteps"] = timesteps

    def callback_from(resume_from):
        return EvaluationCallback(identity, points, evaluator, snapshots, keep, progress, save, resume_from, allocation)

    resume_from = checkpoints.latest(directory, identification, discard=progress.warning)
    callback = None
    if resume_from is not None:
        try:
            callback = callback_from(resume_from)
        except checkpoints.CheckpointError as error:  # the snapshots it needs are damaged: both set aside
            moved = checkpoints.set_aside(resume_from["path"], resume_from["timesteps"])
            checkpoints.set_aside(snapshots, resume_from["timesteps"])
            progress.warning("%s; the checkpoint and the snapshots are set aside (%s): the run starts over", error, moved.parent)
    if callback is None:
        if snapshots.exists():  # kept with what was set aside, or until the first checkpoint is durable
            aside = checkpoint_paths.set_aside_dir(directory)
            steps = [checkpoint_paths.set_aside_steps(entry.name) for entry in aside.iterdir()] if aside.is_dir() else []
            checkpoints.set_aside(snapshots, max((s for s in steps if s is not None), default=0))
        callback = callback_from(None)
    callback.init_callback(model)
    progress.info("%d training steps, %d evaluation points, %d threads", total, len(points), identity["threads"])
    if allocation is not None and allocation.end is not None:
        progress.info(
            "SLURM job %s: its allocation ends in %.0f s; training stops %.0f s before", allocation.job_id, allocation.seconds_left(), allocation.stop_before
        )
    # The live record: event files and the curve so far, written beside training, changing none of it;
    # synced to W&B where DRLBENCH_WANDB_PROJECT is set (drlbench.jobs.tracking), which must come first.
    with tracking.tracked(spec, tensorboard, group):
        callback.live = live.LiveRecord(spec, tensorboard, directory, 0 if callback.resume_from is None else resume_from["timesteps"], held.check)
        model.set_logger(callback.live.logger)
        try:
            if callback.resume_from is not None:
                reached["timesteps"] = resume_from["timesteps"]
                progress.info(
                    "resuming from checkpoint at step %d (after evaluation point %d of %d)", resume_from["timesteps"], callback.next - 1, len(points) - 1
                )
                checkpoints.prepare(model, resume_from)
                model.learn(total_timesteps=total - model.num_timesteps, reset_num_timesteps=False, callback=callback)
            else:
                callback.evaluate()  # the untrained policy
                model.learn(total_timesteps=total, callback=callback)
        finally:
            callback.live.close()
    if callback.next != len(points):
        raise RuntimeError(f"{callback.next} of {len(points)} evaluation points reached")
    held.check()
    with outputs.atomic_directory(out["snapshots"]) as snapshot_dir:
        for timesteps in callback.snapshot_bytes:
            path = runs.snapshot_path(snapshots, timesteps)
            shutil.copyfile(path, runs.snapshot_path(snapshot_dir, timesteps))
    with outputs.atomic_directory(out["final"]) as final_dir:
        model.save(final_dir / "model.zip")
        if model.get_vec_normalize_env() is not None:
            model.get_vec_normalize_env().save(final_dir / "vecnormalize.pkl")
    evaluator.close()
    env.close()
    timing = pd.DataFrame(callback.timing_rows).merge(pd.DataFrame(evaluator.timing), on="timesteps", validate="one_to_one")
    episodes = pd.DataFrame(callback.episode_rows, columns=["timesteps", "return", "length"])
    outputs.write_table(outputs.with_run_columns(pd.concat(evaluator.frames, ignore_index=True), spec), out["evaluation"])
    outputs.write_table(outputs.with_run_columns(timing, spec), out["training"])
    outputs.write_table(outputs.with_run_columns(episodes, spec), out["training_episodes"])
    manifest = {
        "key": spec["key"],
        # The version of the code that made the rows (runs.PROTOCOL_VERSION); the aggregate puts
        # no two in one table. A manifest without it is of version 1.
        "protocol_version": runs.PROTOCOL_VERSION,
        "identity": identity,
        "schedule": spec["schedule"],
        # resumed_at: the checkpoints (steps) the run went on from after a kill or an allocation's
        # end; its rows are those of an uninterrupted run all the same (tests/jobs/test_resume.py,
        # tests/jobs/test_allocation.py). allocations: each training process's SLURM job, host and first step.
        "execution": {
            "eval_envs": eval_envs,
            "keep_snapshots": keep_snapshots,
            "resumed_at": callback.resumed_at,
            "allocations": callback.allocations,
        },
        "snapshot_bytes": {str(t): b for t, b in sorted(callback.snapshot_bytes.items())},
        "final_bytes": sum(path.stat().st_size for path in Path(out["final"]).iterdir()),
        "model": resolved_hyperparameters(model),
        "versions": versions(),
        # What runs.damage checks the files against before a run is taken as finished.
        "files": runs.file_sizes(out),
    }
    held.check()
    outputs.write_manifest(manifest, out["manifest"])  # last: a run with a manifest is finished
    Path(out["manifest"]).with_name(runs.DAMAGED_MANIFEST).unlink(missing_ok=True)


def run_job(spec: Mapping[str, Any], out: Mapping[str, Path], protocol: Mapping[str, Any], cluster: Mapping[str, Any], group: str | None = None) -> None:
    """The train rule's job: train in this process's allocation (its SLURM job's, if any) with
    the config's execution settings, and where the allocation ends first, requeue the job to go
    on in the next. group: the run's W&B group where tracking is on (tracking.study_group), an
    execution setting too."""
    faults.install()  # a test's hook; nothing unless its variable is set
    allocation = Allocation.of_this_job(cluster)
    with live.allocation_log(spec["key"]):  # kept whatever Snakemake does with the declared log
        try:
            train(spec, out, eval_envs=protocol["eval_envs"], keep_snapshots=protocol["snapshots"], allocation=allocation, wandb_group=group)
        except AllocationEnds as stopped:
            continue_in_next(allocation, stopped, RunLog(log, {"run": spec["key"]}))
