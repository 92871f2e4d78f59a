"""Fixed tables that turn config data into objects: algorithm classes, schedules, noise and
activations. Config values are looked up here, never evaluated."""

from __future__ import annotations

import functools
import importlib
import inspect
from typing import Any, Mapping

import numpy as np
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


@functools.cache
def algorithm_class(name: str) -> type:
    if name not in ALGORITHM_CLASSES:
        raise ValueError(f"unknown algorithm class {name!r}; allowed: {list(ALGORITHM_CLASSES)}")
    module, _, cls = name.rpartition(".")
    return getattr(importlib.import_module(module), cls)


def is_on_policy(class_name: str) -> bool:
    from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

    return issubclass(algorithm_class(class_name), OnPolicyAlgorithm)


def hyperparameter(algorithm: Mapping[str, Any], name: str) -> Any:
    """The value a model of this resolved algorithm entry runs with: the config's, else the
    class's own default (read off its signature, never a default of ours)."""
    if name in algorithm["hyperparameters"]:
        return algorithm["hyperparameters"][name]
    cls = algorithm_class(algorithm["class"])
    for klass in cls.__mro__:
        if "__init__" in vars(klass):
            parameter = inspect.signature(klass.__init__).parameters.get(name)
            if parameter is not None and parameter.default is not inspect.Parameter.empty:
                return parameter.default
    raise KeyError(f"{algorithm['class']} has no hyperparameter {name!r}")


def depends_on_total_steps(algorithm: Mapping[str, Any]) -> bool:
    """Whether the run's rows depend on how long it trains in total: a schedule over training
    progress (Stable Baselines' 'linear') makes every update depend on the total length."""
    return any(isinstance(algorithm["hyperparameters"].get(key), Mapping) for key in SCHEDULED)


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
