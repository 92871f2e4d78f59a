"""Training one run under the thesis's protocol: train to the schedule's total steps; at every
evaluation point (0, the untrained policy, included) evaluate the frozen greedy policy, and keep
a snapshot where the retention setting says so."""

from __future__ import annotations

import contextlib
import json
import logging
import os
import shutil
import signal
import socket
import threading
import time
from importlib import metadata
from pathlib import Path
from typing import Any, Iterator, Mapping

import numpy as np
import pandas as pd
import torch
from stable_baselines3.common.callbacks import BaseCallback

from drlbench import checkpoints, io, runs
from drlbench.evaluation import Evaluator
from drlbench.logs import RunLog
from drlbench.models import build_model, make_training_env, resolved_hyperparameters
from drlbench.policies import ObservationNormalizer, greedy_policy

log = logging.getLogger(__name__)

PACKAGES = ("torch", "stable-baselines3", "sb3-contrib", "gymnasium", "mujoco", "pybullet", "dm-control", "shimmy", "numpy")


class EvaluationCallback(BaseCallback):
    """The protocol's evaluation points: evaluate the frozen greedy policy, keep a snapshot if
    asked, time both, log progress.

    Points are taken at the start of a rollout (after the preceding update) and at the end of
    training, so that an evaluation sees every update of the steps before it. The config check
    makes every evaluation interval a multiple of the rollout length, so points fall exactly.
    Evaluation uses its own environments, seeds and random generators, so training proceeds
    exactly as it would without it.

    At every point inside training (an epoch boundary) the whole training state is checkpointed
    after the evaluation, through `checkpoint(timesteps, state)`; `resume_from` is a checkpoint
    to restore once `learn` has set itself up.
    """

    def __init__(
        self, identity: Mapping[str, Any], points: list[int], evaluator: Evaluator, snapshots: Path, keep: list[int], progress: RunLog,
        checkpoint: Any = None, resume_from: Mapping[str, Any] | None = None,
    ):
        super().__init__()
        self.identity = identity
        self.points = points
        self.evaluator = evaluator
        self.snapshots = snapshots
        self.keep = set(keep)
        self.snapshot_bytes: dict[int, int] = {}
        self.progress = progress
        self.next = 0  # index of the next evaluation point
        self.timing_rows: list[dict[str, Any]] = []
        self.episode_rows: list[dict[str, Any]] = []
        self.started = time.perf_counter()
        self.checkpoint = checkpoint
        self.resume_from = resume_from
        self.resumed_at: list[int] = []  # the checkpoints this run was resumed from, in order
        if resume_from is not None:
            self.set_state(resume_from["extra"])
            self.resumed_at.append(resume_from["timesteps"])

    def state(self) -> dict[str, Any]:
        """What the callback and the evaluator have accumulated: part of a checkpoint."""
        return {
            "next": self.next,
            "timing_rows": self.timing_rows,
            "episode_rows": self.episode_rows,
            "snapshot_bytes": self.snapshot_bytes,
            "evaluation_frames": self.evaluator.frames,
            "evaluation_timing": self.evaluator.timing,
            "resumed_at": self.resumed_at,
        }

    def set_state(self, state: Mapping[str, Any]) -> None:
        for timesteps, size in state["snapshot_bytes"].items():
            path = runs.snapshot_path(self.snapshots, timesteps)
            if not path.exists() or path.stat().st_size != size:
                raise checkpoints.CheckpointError(f"the checkpoint's snapshot {path} is missing or damaged")
        self.next, self.timing_rows, self.episode_rows = state["next"], list(state["timing_rows"]), list(state["episode_rows"])
        self.snapshot_bytes = dict(state["snapshot_bytes"])
        self.evaluator.frames, self.evaluator.timing = list(state["evaluation_frames"]), list(state["evaluation_timing"])
        self.resumed_at = list(state["resumed_at"])

    def evaluate(self, train_wall: float = float("nan"), train_cpu: float = float("nan")) -> None:
        timesteps = self.points[self.next]
        if self.num_timesteps != timesteps:
            raise RuntimeError(f"evaluation point {timesteps} reached at step {self.num_timesteps}")
        state = runs.snapshot_state(self.model)
        if timesteps in self.keep:
            self.snapshot_bytes[timesteps] = runs.save_snapshot(state, runs.snapshot_path(self.snapshots, timesteps))
        normalizer = ObservationNormalizer.from_state(state["observation_normalization"])
        rows = self.evaluator(timesteps, greedy_policy(self.model, normalizer, self.identity["evaluation"]))
        self.timing_rows.append({"timesteps": timesteps, "train_wall_s": train_wall, "train_cpu_s": train_cpu})
        previous = self.points[self.next - 1] if self.next else -1
        returns = [row["return"] for row in self.episode_rows if previous < row["timesteps"] <= timesteps]
        elapsed = time.perf_counter() - self.started
        total = self.points[-1]
        eta = elapsed / max(timesteps, 1) * (total - timesteps) if timesteps else float("nan")
        self.progress.info(
            "evaluation %d/%d at %d/%d steps | %s steps/s | evaluation return %.2f (%d episodes) | training-episode return %s | ETA %s",
            self.next,
            len(self.points) - 1,
            timesteps,
            total,
            f"{(timesteps - previous) / train_wall:.0f}" if self.next else "-",
            rows["return"].mean(),
            len(rows),
            f"{np.mean(returns):.2f}" if returns else "-",
            time.strftime("%H:%M:%S", time.gmtime(eta)) if eta == eta else "-",
        )
        self.next += 1

    def _on_training_start(self) -> None:
        if self.resume_from is not None:
            path = self.resume_from["path"]
            try:
                checkpoints.restore(self.model, self.resume_from)
            except Exception as error:  # so that the next attempt starts over instead of failing alike
                shutil.rmtree(path, ignore_errors=True)
                raise checkpoints.CheckpointError(f"checkpoint {path} could not be restored ({type(error).__name__}: {error}); "
                                                  "removed, so the next attempt starts the run over") from error
            self.resume_from = None
        self._start_clock()

    def _start_clock(self) -> None:
        self.wall0, self.cpu0 = time.perf_counter(), time.process_time()

    def _on_step(self) -> bool:
        for info in self.locals["infos"]:
            episode = info.get("episode")
            if episode is not None:  # Monitor's record: raw (unnormalized) rewards
                self.episode_rows.append({"timesteps": self.num_timesteps, "return": float(episode["r"]), "length": int(episode["l"])})
        return True

    def _on_rollout_start(self) -> None:
        if self.next < len(self.points) and self.num_timesteps >= self.points[self.next]:
            self._point()
            if self.checkpoint is not None:
                self.checkpoint(self.num_timesteps, self.state())
                self._start_clock()  # the checkpoint's time is neither training nor evaluation

    def _on_training_end(self) -> None:
        self._point()

    def _point(self) -> None:
        wall, cpu = time.perf_counter() - self.wall0, time.process_time() - self.cpu0
        self.evaluate(wall, cpu)
        self._start_clock()


def versions() -> dict[str, str]:
    return {package: metadata.version(package) for package in PACKAGES}


class TrainingStopped(RuntimeError):
    """Training stopped by a signal (SLURM sends SIGTERM before a time limit or a preemption)."""

    def __init__(self, signal_name: str):
        super().__init__(f"stopped by {signal_name}; the last epoch boundary's checkpoint stands")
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
def heartbeat(directory: Path, key: str) -> Iterator[None]:
    """Refresh the run's heartbeat file every checkpoints.HEARTBEAT_SECONDS while the block runs:
    how the status command tells a running run from one that died."""
    path = checkpoints.heartbeat_path(directory)
    who = {"run": key, "host": socket.gethostname(), "pid": os.getpid(), "slurm_job_id": os.environ.get("SLURM_JOB_ID")}
    io.write_text(json.dumps(who), path)
    done = threading.Event()

    def beat():
        while not done.wait(checkpoints.HEARTBEAT_SECONDS):
            with contextlib.suppress(OSError):
                os.utime(path)

    thread = threading.Thread(target=beat, name="heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join()
        with contextlib.suppress(OSError):
            os.utime(path, (0, 0))  # stale at once: this process no longer runs the run


def train(spec: Mapping[str, Any], out: Mapping[str, Path], eval_envs: int, keep_snapshots: Any, checkpoint_dir: Path | None = None) -> None:
    """Run the protocol for one run and write its outputs (`out`: runs.OUTPUTS names to paths),
    resuming from the run's latest checkpoint if it has one.

    spec: runs.run_spec data. eval_envs and keep_snapshots are execution settings: they change
    neither the rows nor the identity. checkpoint_dir: where the run's checkpoints live
    (default checkpoints.checkpoint_dir(key)); it is removed once the outputs are complete."""
    directory = Path(checkpoint_dir) if checkpoint_dir is not None else checkpoints.checkpoint_dir(spec["key"])
    directory.mkdir(parents=True, exist_ok=True)
    checkpoints.failure_path(directory).unlink(missing_ok=True)
    progress = RunLog(log, {"run": spec["key"]})
    reached = {"timesteps": None}
    try:
        with heartbeat(directory, spec["key"]), stop_on_signals():
            _train(spec, out, eval_envs, keep_snapshots, directory, progress, reached)
    except BaseException as error:
        failure = {
            "error": f"{type(error).__name__}: {error}",
            "signal": getattr(error, "signal_name", None) or ("SIGINT" if isinstance(error, KeyboardInterrupt) else None),
            "timesteps": reached["timesteps"],
            "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        }
        with contextlib.suppress(OSError):
            io.write_text(json.dumps(failure), checkpoints.failure_path(directory))
        raise
    shutil.rmtree(directory, ignore_errors=True)


def _train(spec, out, eval_envs, keep_snapshots, directory: Path, progress: RunLog, reached: dict) -> None:
    identity = spec["identity"]
    torch.set_num_threads(identity["threads"])
    env = make_training_env(identity)
    model = build_model(identity, env)
    evaluator = Evaluator(identity, eval_envs)
    schedule = runs.Schedule.from_data(spec["schedule"])
    points, total = schedule.points(), schedule.total_steps
    identification = {"run": spec["key"], "spec": runs.spec_digest(spec)}
    snapshots = checkpoints.snapshots_dir(directory)
    keep = runs.kept_snapshots(points, keep_snapshots)

    def save(timesteps: int, state: Mapping[str, Any]) -> None:
        checkpoints.save(directory, timesteps, identification, model, state)
        reached["timesteps"] = timesteps

    def callback_from(resume_from):
        return EvaluationCallback(identity, points, evaluator, snapshots, keep, progress, save, resume_from)

    resume_from = checkpoints.latest(directory, identification, discard=progress.warning)
    callback = None
    if resume_from is not None:
        try:
            callback = callback_from(resume_from)
        except checkpoints.CheckpointError as error:
            progress.warning("%s; the run starts over", error)
    if callback is None:
        shutil.rmtree(snapshots, ignore_errors=True)
        callback = callback_from(None)
    callback.init_callback(model)
    progress.info("%d training steps, %d evaluation points, %d threads", total, len(points), identity["threads"])
    if callback.resume_from is not None:
        reached["timesteps"] = resume_from["timesteps"]
        progress.info("resuming from checkpoint at step %d (evaluation point %d of %d)", resume_from["timesteps"], callback.next - 1, len(points) - 1)
        checkpoints.prepare(model, resume_from)
        model.learn(total_timesteps=total - model.num_timesteps, reset_num_timesteps=False, callback=callback)
    else:
        callback.evaluate()  # the untrained policy
        model.learn(total_timesteps=total, callback=callback)
    if callback.next != len(points):
        raise RuntimeError(f"{callback.next} of {len(points)} evaluation points reached")
    with io.atomic_directory(out["snapshots"]) as snapshot_dir:
        for timesteps in callback.snapshot_bytes:
            path = runs.snapshot_path(snapshots, timesteps)
            shutil.copyfile(path, runs.snapshot_path(snapshot_dir, timesteps))
    with io.atomic_directory(out["final"]) as final_dir:
        model.save(final_dir / "model.zip")
        if model.get_vec_normalize_env() is not None:
            model.get_vec_normalize_env().save(final_dir / "vecnormalize.pkl")
    evaluator.close()
    env.close()
    timing = pd.DataFrame(callback.timing_rows).merge(pd.DataFrame(evaluator.timing), on="timesteps", validate="one_to_one")
    episodes = pd.DataFrame(callback.episode_rows, columns=["timesteps", "return", "length"])
    io.write_table(io.with_run_columns(pd.concat(evaluator.frames, ignore_index=True), spec), out["evaluation"])
    io.write_table(io.with_run_columns(timing, spec), out["training"])
    io.write_table(io.with_run_columns(episodes, spec), out["training_episodes"])
    manifest = {
        "key": spec["key"],
        "identity": identity,
        "schedule": spec["schedule"],
        # resumed_at: the checkpoints (steps) the run went on from after a kill; its rows are those
        # of an uninterrupted run all the same (tests/test_resume.py).
        "execution": {"eval_envs": eval_envs, "keep_snapshots": keep_snapshots, "resumed_at": callback.resumed_at},
        "snapshot_bytes": {str(t): b for t, b in sorted(callback.snapshot_bytes.items())},
        "final_bytes": sum(path.stat().st_size for path in Path(out["final"]).iterdir()),
        "model": resolved_hyperparameters(model),
        "versions": versions(),
    }
    runs.write_manifest(manifest, out["manifest"])  # last: a run with a manifest is finished
