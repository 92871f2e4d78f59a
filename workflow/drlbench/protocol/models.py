"""Stable-Baselines3 models built from a run's identity, and every value they run with."""

from __future__ import annotations

import enum
import importlib
import inspect
from collections.abc import Mapping
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecEnvWrapper, VecNormalize

from drlbench.plan.registry import ACTIVATIONS, OPTIMIZERS, SCHEDULED
from drlbench.protocol.algorithm_classes import algorithm_class, check_installed_package, policy_of
from drlbench.protocol.envs import make_env
from drlbench.protocol.sb3_patches import skip_dynamo_import


class TimeLimitAsTerminal(VecEnvWrapper):
    """Every episode end is terminal, the time limit's included, as in Stable Baselines 2 (it
    stored `done` and bootstrapped nowhere). SB3 bootstraps where `info["TimeLimit.truncated"]`
    is set (the on-policy rollout adds gamma * V(s_T) to the last reward, replay buffers keep
    a timeout flag); clearing the flag turns both off."""

    def reset(self):
        return self.venv.reset()

    def step_wait(self):
        observations, rewards, dones, infos = self.venv.step_wait()
        for info in infos:
            info["TimeLimit.truncated"] = False
        return observations, rewards, dones, infos


class FlooredVecNormalize(VecNormalize):
    """VecNormalize whose scale is sqrt(max(var, min_var)) with no epsilon, as Stable Baselines
    2's DDPG normalized observations (its RunningMeanStd's std = sqrt(max(var, 1e-2)))."""

    def __init__(self, venv: VecEnv, clip_obs: float, min_var: float):
        super().__init__(venv, norm_obs=True, norm_reward=False, clip_obs=clip_obs, epsilon=0.0)
        self.min_var = min_var

    def _normalize_obs(self, obs: np.ndarray, obs_rms) -> np.ndarray:
        return np.clip((obs - obs_rms.mean) / np.sqrt(np.maximum(obs_rms.var, self.min_var)), -self.clip_obs, self.clip_obs)

    def _unnormalize_obs(self, obs: np.ndarray, obs_rms) -> np.ndarray:
        return obs * np.sqrt(np.maximum(obs_rms.var, self.min_var)) + obs_rms.mean


def make_training_env(identity: Mapping[str, Any]) -> VecEnv:
    algorithm = identity["algorithm"]
    env = make_vec_env(
        lambda: make_env(identity["environment"]),
        n_envs=algorithm["n_envs"],
        seed=identity["seed"],
        vec_env_cls=DummyVecEnv,
    )
    if algorithm["time_limits"] == "terminal":
        env = TimeLimitAsTerminal(env)
    normalize = algorithm["normalize"]
    if isinstance(normalize, Mapping):  # {clip_obs, min_var}: Stable Baselines 2 DDPG's own normalization
        env = FlooredVecNormalize(env, clip_obs=normalize["clip_obs"], min_var=normalize["min_var"])
    elif normalize:
        # VecNormalize on observations only, clipped to 10 (Section 4.2): rewards stay raw.
        env = VecNormalize(env, norm_obs=True, norm_reward=False, clip_obs=10.0)
    return env


def build_model(identity: Mapping[str, Any], env: VecEnv) -> BaseAlgorithm:
    algorithm = identity["algorithm"]
    check_installed_package(algorithm)
    cls = algorithm_class(algorithm["class"])
    kwargs = model_kwargs(algorithm["hyperparameters"], env.action_space.shape[0])
    skip_dynamo_import()
    return cls(policy_of(algorithm), env, seed=identity["seed"], device="cpu", verbose=0, **kwargs)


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
    normalizer = model.get_vec_normalize_env()
    if normalizer is not None:
        values["observation_normalization"] = {"clip_obs": normalizer.clip_obs, "epsilon": normalizer.epsilon, "min_var": getattr(normalizer, "min_var", 0.0)}
    return {k: _plain(v) for k, v in sorted(values.items())}


def model_kwargs(hyperparameters: Mapping[str, Any], action_dim: int) -> dict[str, Any]:
    """Constructor keyword arguments from config data (schedules, noise, activations)."""
    kwargs = dict(hyperparameters)
    for key in SCHEDULED:
        value = kwargs.get(key)
        if isinstance(value, Mapping):  # schedule: linear, Stable Baselines' 'linear': initial * progress_remaining
            kwargs[key] = LinearSchedule(start=value["initial"], end=0.0, end_fraction=1.0)
    noise = kwargs.get("action_noise")
    if isinstance(noise, Mapping):
        kwargs["action_noise"] = NormalActionNoise(mean=np.zeros(action_dim), sigma=noise["sigma"] * np.ones(action_dim))
    if "policy_kwargs" in kwargs:
        policy_kwargs = dict(kwargs["policy_kwargs"])
        if "activation_fn" in policy_kwargs:
            policy_kwargs["activation_fn"] = getattr(torch.nn, ACTIVATIONS[policy_kwargs["activation_fn"]])
        if "optimizer_class" in policy_kwargs:
            module, name = OPTIMIZERS[policy_kwargs["optimizer_class"]]
            policy_kwargs["optimizer_class"] = getattr(importlib.import_module(module), name)
        kwargs["policy_kwargs"] = policy_kwargs
    return kwargs
