"""Fixed tables that turn config data into objects: algorithm classes, schedules, noise and
activations. Config values are looked up here, never evaluated.

Snakemake imports this module to plan; numpy, torch and the algorithm libraries are imported
only where an object is built, so that planning thousands of runs stays fast."""

from __future__ import annotations

import functools
import importlib
import inspect
from typing import Any, Mapping

#: The classes a config may name, by their config spelling.
ALGORITHM_CLASSES = (
    "stable_baselines3.A2C",
    "stable_baselines3.PPO",
    "stable_baselines3.DDPG",
    "stable_baselines3.TD3",
    "stable_baselines3.SAC",
    "sb3_contrib.TRPO",
    "drlbench.algorithms.DDPG",
    # Stable Baselines 2.10's updates on SB3's structure (drlbench.sb2):
    "drlbench.sb2.PPO1",
    "drlbench.sb2.PPO2",
    "drlbench.sb2.TRPO",
    "drlbench.sb2.DDPG",
    "drlbench.sb2.TD3",
    "drlbench.sb2.SAC",
)

#: On-policy classes (their rollout is n_steps x n_envs; off-policy: train_freq x n_envs).
ON_POLICY = (
    "stable_baselines3.A2C", "stable_baselines3.PPO", "sb3_contrib.TRPO",
    "drlbench.sb2.PPO1", "drlbench.sb2.PPO2", "drlbench.sb2.TRPO",
)
#: Activation names, as torch.nn classes.
ACTIVATIONS = {"relu": "ReLU", "tanh": "Tanh", "elu": "ELU", "leaky_relu": "LeakyReLU"}
#: Optimizer names (policy_kwargs.optimizer_class): module and class.
OPTIMIZERS = {
    "adam": ("torch.optim", "Adam"),
    "rmsprop": ("torch.optim", "RMSprop"),
    # TensorFlow's RMSProp, as Stable Baselines 2's A2C: epsilon inside the square root, accumulator starting at 1
    "rmsprop_tf_like": ("stable_baselines3.common.sb2_compat.rmsprop_tf_like", "RMSpropTFLike"),
    # Stable Baselines 2's MpiAdam and TensorFlow's Adam: epsilon added before the bias correction
    "adam_tf_like": ("drlbench.sb2.optim", "MpiAdam"),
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
    return class_name in ON_POLICY


def has_entropy(class_name: str) -> bool:
    """DDPG and TD3 have deterministic policies: no entropy."""
    return class_name.rpartition(".")[2] not in ("DDPG", "TD3")


def has_squashed_entropy(class_name: str) -> bool:
    """Whether the policy is a tanh-squashed Gaussian (SAC), whose entropy the protocol's
    `sac_entropy` chooses: the Gaussian's before the tanh, or a Monte-Carlo estimate after it."""
    return class_name.rpartition(".")[2] == "SAC"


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
    import numpy as np
    import torch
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
            policy_kwargs["activation_fn"] = getattr(torch.nn, ACTIVATIONS[policy_kwargs["activation_fn"]])
        if "optimizer_class" in policy_kwargs:
            module, name = OPTIMIZERS[policy_kwargs["optimizer_class"]]
            policy_kwargs["optimizer_class"] = getattr(importlib.import_module(module), name)
        kwargs["policy_kwargs"] = policy_kwargs
    return kwargs
