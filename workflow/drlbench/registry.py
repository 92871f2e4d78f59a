"""Fixed tables that turn config data into objects: algorithm classes, schedules, noise,
activations, environment wrappers. Config values are looked up here, never evaluated."""

from __future__ import annotations

import importlib
from typing import Any, Callable, Mapping

import gymnasium as gym
import numpy as np
import pandas as pd
import torch

#: The classes a config may name, by their config spelling.
ALGORITHM_CLASSES = (
    "stable_baselines3.A2C",
    "stable_baselines3.PPO",
    "stable_baselines3.DDPG",
    "stable_baselines3.TD3",
    "stable_baselines3.SAC",
    "sb3_contrib.TRPO",
    "drlbench.algorithms.DDPG",
)

ACTIVATIONS = {
    "relu": torch.nn.ReLU,
    "tanh": torch.nn.Tanh,
    "elu": torch.nn.ELU,
    "leaky_relu": torch.nn.LeakyReLU,
}

#: Hyperparameters that may be given as a schedule.
SCHEDULED = ("learning_rate", "critic_learning_rate", "clip_range")

WRAPPERS: dict[str, Callable[..., gym.Wrapper]] = {
    "flatten_observation": gym.wrappers.FlattenObservation,
    "clip_action": gym.wrappers.ClipAction,
    "time_limit": gym.wrappers.TimeLimit,
}

# Modules whose import registers environment ids, tried for ids of their namespace.
_ENV_MODULES = {"dm_control/": "shimmy", "Bullet": "pybullet_envs_gymnasium"}


def algorithm_class(name: str) -> type:
    if name not in ALGORITHM_CLASSES:
        raise ValueError(f"unknown algorithm class {name!r}; allowed: {list(ALGORITHM_CLASSES)}")
    module, _, cls = name.rpartition(".")
    return getattr(importlib.import_module(module), cls)


def is_on_policy(class_name: str) -> bool:
    from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

    return issubclass(algorithm_class(class_name), OnPolicyAlgorithm)


def model_kwargs(hyperparameters: Mapping[str, Any], action_dim: int) -> dict[str, Any]:
    """Constructor keyword arguments from config data (schedules, noise, activations)."""
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.utils import LinearSchedule

    kwargs = dict(hyperparameters)
    for key in SCHEDULED:
        value = kwargs.get(key)
        if isinstance(value, Mapping):  # schedule: linear, Stable Baselines' 'linear': initial * progress_remaining
            kwargs[key] = LinearSchedule(start=value["initial"], end=0.0, end_fraction=1.0)
    noise = kwargs.get("action_noise")
    if isinstance(noise, Mapping):
        kwargs["action_noise"] = NormalActionNoise(
            mean=np.zeros(action_dim), sigma=noise["sigma"] * np.ones(action_dim)
        )
    if "policy_kwargs" in kwargs:
        policy_kwargs = dict(kwargs["policy_kwargs"])
        if "activation_fn" in policy_kwargs:
            policy_kwargs["activation_fn"] = ACTIVATIONS[policy_kwargs["activation_fn"]]
        kwargs["policy_kwargs"] = policy_kwargs
    return kwargs


def register_environments(env_id: str) -> None:
    """Import the module that registers `env_id`, if it belongs to a plugin library."""
    for marker, module in _ENV_MODULES.items():
        if marker in env_id:
            imported = importlib.import_module(module)
            if module == "shimmy":
                gym.register_envs(imported)


def make_env(entry: Mapping[str, Any]) -> gym.Env:
    """Build one environment from its registry entry, warmed up so that every episode is a
    function of its reset seed alone.

    PyBullet's first episode after creating an environment differs from every later one with the
    same seed (its first reset loads the scene; later resets restore a saved state). One reset
    right after creation, not counted anywhere, removes that: every later `reset(seed=s)` gives
    the same episode whatever ran before. It is harmless for the other libraries, so it is done
    for every environment.
    """
    register_environments(entry["id"])
    env = gym.make(entry["id"])
    for wrapper in entry.get("wrappers", []):
        if isinstance(wrapper, str):
            env = WRAPPERS[wrapper](env)
        else:
            (name, params), = wrapper.items()
            env = WRAPPERS[name](env, **params)
    env.reset(seed=0)
    return env


def episode_limit(env: gym.Env) -> int | None:
    """The environment's step limit: Gymnasium's TimeLimit, else dm_control's own."""
    if env.spec is not None and env.spec.max_episode_steps is not None:
        limit = env.spec.max_episode_steps
    else:
        limit = getattr(getattr(env.unwrapped, "_env", None), "_step_limit", None)
    for wrapper_env in _wrappers(env):
        if isinstance(wrapper_env, gym.wrappers.TimeLimit):
            limit = wrapper_env._max_episode_steps if limit is None else min(limit, wrapper_env._max_episode_steps)
    return None if limit is None else int(limit)


def _wrappers(env: gym.Env):
    while isinstance(env, gym.Wrapper):
        yield env
        env = env.env


def environment_table(environments: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """Table 2.1, measured: one row per registered environment, built and read off."""
    rows = []
    for name, entry in environments.items():
        env = make_env(entry)
        library, task = name.split("/")
        thesis = entry.get("thesis", {})
        rows.append(
            {
                "environment": name,
                "library": library,
                "task": task,
                "id": entry["id"],
                "obs_dim": int(np.prod(env.observation_space.shape)),
                "act_dim": int(np.prod(env.action_space.shape)),
                "episode_limit": episode_limit(env),
                "fixed_horizon": bool(entry["fixed_horizon"]),
                "thesis_id": thesis.get("id"),
                "thesis_obs_dim": thesis.get("obs_dim"),
                "thesis_act_dim": thesis.get("act_dim"),
                "note": thesis.get("note"),
            }
        )
        env.close()
    return pd.DataFrame(rows).astype({"episode_limit": "Int64", "thesis_obs_dim": "Int64", "thesis_act_dim": "Int64"})
