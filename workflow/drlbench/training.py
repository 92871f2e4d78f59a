"""Training one run under the thesis's protocol: `epochs` epochs of `epoch_steps` steps, with a
frozen snapshot of the policy (and its observation-normalization statistics) at every epoch
boundary, epoch 0 being the untrained policy."""

from __future__ import annotations

import enum
import inspect
import json
import logging
import time
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd
import torch
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize

from drlbench import io
from drlbench.evaluation import Evaluator
from drlbench.policies import greedy_policy
from drlbench.registry import algorithm_class, make_env, model_kwargs

log = logging.getLogger(__name__)


def snapshot_paths(directory: Path, epoch: int) -> tuple[Path, Path]:
    """(model zip, VecNormalize pickle) of one epoch's snapshot."""
    return directory / f"epoch_{epoch:04d}.zip", directory / f"epoch_{epoch:04d}_vecnormalize.pkl"


def make_training_env(spec: Mapping[str, Any], seed: int) -> VecEnv:
    algorithm = spec["algorithm"]
    env = make_vec_env(
        lambda: make_env(spec["environment"]),
        n_envs=algorithm["n_envs"],
        seed=seed,
        vec_env_cls=DummyVecEnv,
    )
    if algorithm["normalize"]:
        # Observations only: rewards stay raw (no reward scaling, Section 3.2.1).
        env = VecNormalize(env, norm_obs=True, norm_reward=False)
    return env


def build_model(spec: Mapping[str, Any], env: VecEnv, seed: int) -> BaseAlgorithm:
    algorithm = spec["algorithm"]
    cls = algorithm_class(algorithm["class"])
    kwargs = model_kwargs(algorithm["hyperparameters"], env.action_space.shape[0])
    return cls("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **kwargs)


def _plain(value: Any) -> Any:
    """A JSON-friendly spelling of a hyperparameter value."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (np.integer, np.floating)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, type):
        return value.__name__
    if isinstance(value, enum.Enum):
        return _plain(value.value)
    if isinstance(value, NormalActionNoise):  # its arrays' length is the action dimension
        return f"NormalActionNoise(mean={_uniform(value._mu)}, sigma={_uniform(value._sigma)})"
    return repr(value)


def _uniform(array: np.ndarray) -> Any:
    """One number for an array holding one value throughout, else the list."""
    values = np.unique(array)
    return values[0].item() if len(values) == 1 else array.tolist()


def resolved_hyperparameters(model: BaseAlgorithm) -> dict[str, Any]:
    """Every constructor argument the model runs with, defaults included, plus every policy
    constructor argument and the optimizers' actual learning rates at the start."""
    skip = {"self", "policy", "env", "verbose", "tensorboard_log", "device", "_init_setup_model", "seed", "args", "kwargs"}
    values: dict[str, Any] = {}
    for cls in type(model).__mro__:
        if "__init__" not in vars(cls) or not issubclass(cls, BaseAlgorithm):
            continue
        for name in inspect.signature(cls.__init__).parameters:
            if name in skip or name in values or not hasattr(model, name):
                continue
            values[name] = getattr(model, name)
    values["policy_class"] = type(model.policy)
    policy = model.policy._get_constructor_parameters()
    for name in ("observation_space", "action_space", "lr_schedule"):
        policy.pop(name, None)
    values.update({f"policy.{k}": v for k, v in policy.items()})
    for name in ("actor", "critic", "policy"):
        optimizer = getattr(getattr(model, name, None), "optimizer", None)
        if optimizer is not None and f"{name}.optimizer" not in values:
            values[f"{name}.optimizer"] = type(optimizer).__name__
            values[f"{name}.optimizer_learning_rate_at_start"] = optimizer.param_groups[0]["lr"]
            values[f"{name}.optimizer_kwargs"] = {k: v for k, v in optimizer.defaults.items() if k != "lr"}
    return {k: _plain(v) for k, v in sorted(values.items())}


class EpochCallback(BaseCallback):
    """The protocol's epoch boundaries: snapshot the policy, evaluate it frozen and greedy,
    time both, log progress.

    Boundaries are taken at the start of a rollout (after the preceding update) and at the end of
    training, so that a snapshot holds every update of the steps before it. The config check
    makes epoch_steps a multiple of the rollout length, so boundaries fall exactly. Evaluation
    uses its own environments, seeds and random generators, so training proceeds exactly as it
    would without it.
    """

    def __init__(self, spec: Mapping[str, Any], snapshots: Path, evaluator: Evaluator, progress: logging.Logger):
        super().__init__()
        self.spec = spec
        self.epoch_steps = spec["protocol"]["epoch_steps"]
        self.epochs = spec["epochs"]
        self.snapshots = snapshots
        self.evaluator = evaluator
        self.progress = progress
        self.epoch = 0
        self.epoch_rows: list[dict[str, Any]] = []
        self.episode_rows: list[dict[str, Any]] = []
        self.started = time.perf_counter()

    def snapshot_and_evaluate(self, train_wall: float = float("nan"), train_cpu: float = float("nan")) -> None:
        model_path, norm_path = snapshot_paths(self.snapshots, self.epoch)
        self.model.save(model_path)
        normalizer = self.model.get_vec_normalize_env()
        if normalizer is not None:
            normalizer.save(norm_path)
        rows = self.evaluator(self.epoch, greedy_policy(self.model, normalizer, self.spec["protocol"]))
        self.epoch_rows.append({"epoch": self.epoch, "timesteps": self.num_timesteps, "train_wall_s": train_wall, "train_cpu_s": train_cpu})
        returns = [row["return"] for row in self.episode_rows if row["epoch"] == self.epoch]
        elapsed = time.perf_counter() - self.started
        eta = elapsed / (self.epoch + 1) * (self.epochs - self.epoch)
        self.progress.info(
            "epoch %d/%d | %d steps | %s steps/s | evaluation return %.2f (%d episodes) | training-episode return %s | ETA %s",
            self.epoch,
            self.epochs,
            self.num_timesteps,
            f"{self.epoch_steps / train_wall:.0f}" if self.epoch else "-",
            rows["return"].mean(),
            len(rows),
            f"{np.mean(returns):.2f}" if returns else "-",
            time.strftime("%H:%M:%S", time.gmtime(eta)),
        )

    def _on_training_start(self) -> None:
        self._start_clock()

    def _start_clock(self) -> None:
        self.wall0, self.cpu0 = time.perf_counter(), time.process_time()

    def _on_step(self) -> bool:
        for info in self.locals["infos"]:
            episode = info.get("episode")
            if episode is not None:  # Monitor's record: raw (unnormalized) rewards
                self.episode_rows.append(
                    {"epoch": self.epoch + 1, "timesteps": self.num_timesteps, "return": float(episode["r"]), "length": int(episode["l"])}
                )
        return True

    def _on_rollout_start(self) -> None:
        if self.num_timesteps >= (self.epoch + 1) * self.epoch_steps:
            self._end_epoch()

    def _on_training_end(self) -> None:
        self._end_epoch()

    def _end_epoch(self) -> None:
        wall, cpu = time.perf_counter() - self.wall0, time.process_time() - self.cpu0
        self.epoch += 1
        expected = self.epoch * self.epoch_steps
        if self.num_timesteps != expected:
            raise RuntimeError(f"epoch {self.epoch} ended at step {self.num_timesteps}, not {expected}")
        self.snapshot_and_evaluate(wall, cpu)
        self._start_clock()


def train(spec: Mapping[str, Any], out: Mapping[str, Path], threads: int) -> None:
    """Run the protocol for one run: train epoch by epoch, snapshot and evaluate at every
    boundary (epoch 0 included), and write the outputs named in `out` (snapshots, final,
    hyperparameters, training, training_episodes, evaluation)."""
    torch.set_num_threads(threads)
    seed = spec["run"]["seed"]
    env = make_training_env(spec, seed)
    model = build_model(spec, env, seed)
    record = {"spec": spec, "threads": threads, "model": resolved_hyperparameters(model)}
    evaluator = Evaluator(spec)

    with io.atomic_directory(out["snapshots"]) as snapshot_dir:
        callback = EpochCallback(spec, snapshot_dir, evaluator, log)
        callback.init_callback(model)
        log.info("run %s: %d epochs of %d steps", spec["run"], spec["epochs"], callback.epoch_steps)
        callback.snapshot_and_evaluate()  # epoch 0: the untrained policy
        model.learn(total_timesteps=spec["epochs"] * callback.epoch_steps, callback=callback)
    with io.atomic_directory(out["final"]) as final_dir:
        model.save(final_dir / "model.zip")
        if model.get_vec_normalize_env() is not None:
            model.get_vec_normalize_env().save(final_dir / "vecnormalize.pkl")
    evaluator.close()
    env.close()
    timing = pd.DataFrame(callback.epoch_rows).merge(
        pd.DataFrame(evaluator.timing), on=["epoch", "timesteps"], validate="one_to_one"
    )
    episodes = pd.DataFrame(callback.episode_rows, columns=["epoch", "timesteps", "return", "length"])
    io.write_table(evaluator.episodes(), out["evaluation"])
    io.write_table(io.with_run_columns(timing, spec["run"]), out["training"])
    io.write_table(io.with_run_columns(episodes, spec["run"]), out["training_episodes"])
    io.write_text(json.dumps(record, indent=2, sort_keys=True), out["hyperparameters"])
