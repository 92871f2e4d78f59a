"""Training one run under the thesis's protocol: train to the schedule's total steps; at every
evaluation point (0, the untrained policy, included) evaluate the frozen greedy policy, and keep
a snapshot where the retention setting says so."""

from __future__ import annotations

import logging
import time
from importlib import metadata
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd
import torch
from stable_baselines3.common.callbacks import BaseCallback

from drlbench import io, runs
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
    """

    def __init__(self, identity: Mapping[str, Any], points: list[int], evaluator: Evaluator, snapshots: Path, keep: list[int], progress: RunLog):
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

    def _on_training_end(self) -> None:
        self._point()

    def _point(self) -> None:
        wall, cpu = time.perf_counter() - self.wall0, time.process_time() - self.cpu0
        self.evaluate(wall, cpu)
        self._start_clock()


def versions() -> dict[str, str]:
    return {package: metadata.version(package) for package in PACKAGES}


def train(spec: Mapping[str, Any], out: Mapping[str, Path], eval_envs: int, keep_snapshots: Any) -> None:
    """Run the protocol for one run and write its outputs (`out`: runs.OUTPUTS names to paths).

    spec: runs.run_spec data. eval_envs and keep_snapshots are execution settings: they change
    neither the rows nor the identity."""
    identity = spec["identity"]
    torch.set_num_threads(identity["threads"])
    progress = RunLog(log, {"run": spec["key"]})
    env = make_training_env(identity)
    model = build_model(identity, env)
    evaluator = Evaluator(identity, eval_envs)
    schedule = runs.Schedule.from_data(spec["schedule"])
    points, total = schedule.points(), schedule.total_steps

    with io.atomic_directory(out["snapshots"]) as snapshot_dir:
        callback = EvaluationCallback(identity, points, evaluator, snapshot_dir, runs.kept_snapshots(points, keep_snapshots), progress)
        callback.init_callback(model)
        progress.info("%d training steps, %d evaluation points, %d threads", total, len(points), identity["threads"])
        callback.evaluate()  # the untrained policy
        model.learn(total_timesteps=total, callback=callback)
        if callback.next != len(points):
            raise RuntimeError(f"{callback.next} of {len(points)} evaluation points reached")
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
        "execution": {"eval_envs": eval_envs, "keep_snapshots": keep_snapshots},
        "snapshot_bytes": {str(t): b for t, b in sorted(callback.snapshot_bytes.items())},
        "final_bytes": sum(path.stat().st_size for path in Path(out["final"]).iterdir()),
        "model": resolved_hyperparameters(model),
        "versions": versions(),
    }
    runs.write_manifest(manifest, out["manifest"])  # last: a run with a manifest is finished
