"""Building environments from their registry entries, and measuring them (Table 2.1)."""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable, Mapping
from typing import Any

import gymnasium as gym
import numpy as np
import pandas as pd

WRAPPERS: dict[str, Callable[..., gym.Wrapper]] = {
    "flatten_observation": gym.wrappers.FlattenObservation,
    "clip_action": gym.wrappers.ClipAction,
    "time_limit": gym.wrappers.TimeLimit,
}

# Modules whose import registers environment ids, tried for ids of their namespace.
_ENV_MODULES = {"dm_control/": "shimmy", "Bullet": "pybullet_envs_gymnasium"}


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
    with warnings.catch_warnings():
        # The v4 MuJoCo tasks are chosen on purpose (config.yaml says why); Gymnasium warns on each build.
        warnings.filterwarnings("ignore", message=".*is out of date. You should consider upgrading")
        env = gym.make(entry["id"], **entry["kwargs"])
    for wrapper in entry["wrappers"]:
        if isinstance(wrapper, str):
            env = WRAPPERS[wrapper](env)
        else:
            ((name, params),) = wrapper.items()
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


def random_episode_lengths(env: gym.Env, episodes: int, seed: int = 0) -> list[int]:
    """Lengths of `episodes` episodes under uniform random actions (reset seeds seed, seed+1, ...)."""
    rng = np.random.default_rng(seed)
    lengths = []
    for episode in range(episodes):
        env.reset(seed=seed + episode)
        steps, done = 0, False
        while not done:
            action = rng.uniform(env.action_space.low, env.action_space.high).astype(env.action_space.dtype)
            _, _, terminated, truncated, _ = env.step(action)
            steps += 1
            done = terminated or truncated
        lengths.append(steps)
    return lengths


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
                "kwargs": ", ".join(f"{k}={v}" for k, v in entry["kwargs"].items()) or None,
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
