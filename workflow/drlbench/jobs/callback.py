"""A training job's evaluation points, as a Stable-Baselines3 callback."""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from drlbench.jobs import checkpoints
from drlbench.jobs.allocation import Allocation, AllocationEnds
from drlbench.jobs.live import LiveRecord
from drlbench.jobs.logs import RunLog
from drlbench.jobs.snapshots import save_snapshot, snapshot_state
from drlbench.plan import cpu_kind, runs
from drlbench.protocol.evaluation import Evaluator
from drlbench.protocol.policies import ObservationNormalizer, greedy_policy


class EvaluationCallback(BaseCallback):
    """The protocol's evaluation points: evaluate the frozen greedy policy, keep a snapshot if
    asked, time both, log progress.

    Points are taken at the start of a rollout (after the preceding update) and at the end of
    training, so that an evaluation sees every update of the steps before it. The config check
    makes every evaluation interval a multiple of the rollout length, so points fall exactly.
    Evaluation uses its own environments, seeds and random generators, so training proceeds
    exactly as it would without it.

    At every point inside training (an epoch boundary) the whole training state is checkpointed
    after the evaluation, through `checkpoint(timesteps, state, inside_epoch)`; inside an epoch it
    is checkpointed at the first rollout start once `allocation.checkpoint_every` seconds have
    passed since the last, and where the allocation is about to end, before training stops with
    AllocationEnds. A rollout start follows an update, so a checkpoint there resumes exactly
    wherever it falls. `resume_from` is a checkpoint to restore once `learn` has set itself up.
    """

    def __init__(
        self,
        identity: Mapping[str, Any],
        points: list[int],
        evaluator: Evaluator,
        snapshots: Path,
        keep: list[int],
        progress: RunLog,
        checkpoint: Any = None,
        resume_from: Mapping[str, Any] | None = None,
        allocation: Allocation | None = None,
        live: LiveRecord | None = None,
    ):
        super().__init__()
        self.live = live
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
        self.allocation = allocation or Allocation()
        self.start_steps = self.checkpointed = 0 if resume_from is None else resume_from["timesteps"]
        # Training time of the epoch so far, before the last checkpoint inside it (its timing row sums both).
        self.epoch_wall = self.epoch_cpu = 0.0
        self.last_checkpoint = self.last_rollout = self.allocation.clock()
        self.longest_rollout = 0.0  # the longest stretch between two checks of the allocation's end, at rollout starts
        # Where each process that trained the run ran, and from which step (Snakemake's log of a job is rewritten by each attempt).
        self.allocations: list[dict[str, Any]] = []
        if resume_from is not None:
            self.set_state(resume_from["extra"])
            self.resumed_at.append(resume_from["timesteps"])
        here = cpu_kind.this_machine()
        before = cpu_kind.names_of(self.allocations)[-1] if self.allocations else None
        if before not in (None, cpu_kind.UNRECORDED, here["name"]):
            # Its rows from here on come from another kind of CPU: recorded, and said (docs/cluster.md).
            self.progress.warning("resumed on CPU kind %s; its checkpoint was written on %s: the run's rows now come from two kinds", here["name"], before)
        self.allocations.append({"from_step": self.start_steps, "slurm_job_id": self.allocation.job_id, "host": socket.gethostname(), "cpu_kind": here})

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
            "epoch_time": (self.epoch_wall, self.epoch_cpu),
            "allocations": self.allocations,
        }

    def set_state(self, state: Mapping[str, Any]) -> None:
        for timesteps, size in state["snapshot_bytes"].items():
            path = runs.snapshot_path(self.snapshots, timesteps)
            try:
                found = os.stat(path).st_size
            except FileNotFoundError:
                found = None  # an I/O error propagates: it proves nothing
            if found != size:
                raise checkpoints.CheckpointError(f"the checkpoint's snapshot {path} is {found} bytes, {size} written (missing or damaged)")
        self.next, self.timing_rows, self.episode_rows = state["next"], list(state["timing_rows"]), list(state["episode_rows"])
        self.snapshot_bytes = dict(state["snapshot_bytes"])
        self.evaluator.frames, self.evaluator.timing = list(state["evaluation_frames"]), list(state["evaluation_timing"])
        self.resumed_at = list(state["resumed_at"])
        # A checkpoint written before these were kept: taken at a boundary, its processes unrecorded.
        self.epoch_wall, self.epoch_cpu = state.get("epoch_time", (0.0, 0.0))
        self.allocations = list(state.get("allocations", []))

    def evaluate(self, train_wall: float = float("nan"), train_cpu: float = float("nan")) -> None:
        timesteps = self.points[self.next]
        if self.num_timesteps != timesteps:
            raise RuntimeError(f"evaluation point {timesteps} reached at step {self.num_timesteps}")
        state = snapshot_state(self.model)
        if timesteps in self.keep:
            self.snapshot_bytes[timesteps] = save_snapshot(state, runs.snapshot_path(self.snapshots, timesteps))
        normalizer = ObservationNormalizer.from_state(state["observation_normalization"])
        training = self.model.policy.training
        rows = self.evaluator(timesteps, greedy_policy(self.model, normalizer, self.identity))
        # The view set evaluation mode (CrossQ's batch renormalization updates its statistics only in training mode).
        self.model.policy.set_training_mode(training)
        self.timing_rows.append({"timesteps": timesteps, "train_wall_s": train_wall, "train_cpu_s": train_cpu})
        previous = self.points[self.next - 1] if self.next else -1
        if self.live is not None:
            rate = (timesteps - previous) / train_wall if self.next and train_wall > 0 else None
            history = [(timing["timesteps"], frame) for timing, frame in zip(self.evaluator.timing, self.evaluator.frames, strict=True)]
            self.live.point(timesteps, rows, history, rate, cpu_kind.names_of(self.allocations))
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
            except OSError:
                raise
            except Exception as error:  # read whole and checked: what no longer fits is the code
                raise checkpoints.WrittenByOtherCode(
                    f"checkpoint {path} could not be restored ({type(error).__name__}: {error}): it no longer fits this code. It is "
                    f"left in place: install the code that wrote it to resume, or move {path} away to start the run over"
                ) from error
            self.resume_from = None
        self._start_clock()
        self.last_rollout = self.allocation.clock()

    def _start_clock(self) -> None:
        self.wall0, self.cpu0 = time.perf_counter(), time.process_time()

    def _on_step(self) -> bool:
        for info in self.locals["infos"]:
            episode = info.get("episode")
            if episode is not None:  # Monitor's record: raw (unnormalized) rewards
                self.episode_rows.append({"timesteps": self.num_timesteps, "return": float(episode["r"]), "length": int(episode["l"])})
        return True

    def _on_rollout_start(self) -> None:
        at_point = self.next < len(self.points) and self.num_timesteps >= self.points[self.next]
        if at_point:
            self._point()
        # From the last check to this one: the last checkpoint, a rollout and its update, this evaluation.
        now = self.allocation.clock()
        self.longest_rollout, self.last_rollout = max(self.longest_rollout, now - self.last_rollout), now
        ending = self.allocation.ends_within(2 * self.longest_rollout)
        due = ending or now - self.last_checkpoint >= self.allocation.checkpoint_every
        if self.checkpoint is not None and (at_point or (due and self.num_timesteps > self.checkpointed)):
            if not at_point:  # the epoch's training so far, kept for its timing row
                self.epoch_wall += time.perf_counter() - self.wall0
                self.epoch_cpu += time.process_time() - self.cpu0
            self.checkpoint(self.num_timesteps, self.state(), not at_point)
            self.last_checkpoint, self.checkpointed = self.allocation.clock(), self.num_timesteps
            self._start_clock()  # the checkpoint's time is neither training nor evaluation
        if ending and self.checkpoint is not None:
            raise AllocationEnds(self.num_timesteps, self.num_timesteps > self.start_steps, self.allocation.seconds_left())

    def _on_training_end(self) -> None:
        self._point()

    def _point(self) -> None:
        wall, cpu = time.perf_counter() - self.wall0 + self.epoch_wall, time.process_time() - self.cpu0 + self.epoch_cpu
        self.epoch_wall = self.epoch_cpu = 0.0
        self.evaluate(wall, cpu)
        self._start_clock()
