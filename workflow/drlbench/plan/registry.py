"""Fixed tables that turn config data into objects: algorithm classes, schedules, noise and
activations. Config values are looked up here, never evaluated.

Snakemake imports this module to plan; numpy, torch and the algorithm libraries are imported
only where an object is built, so that planning thousands of runs stays fast."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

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
    "stable_baselines3.A2C",
    "stable_baselines3.PPO",
    "sb3_contrib.TRPO",
    "drlbench.sb2.PPO1",
    "drlbench.sb2.PPO2",
    "drlbench.sb2.TRPO",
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


def is_on_policy(class_name: str) -> bool:
    return class_name in ON_POLICY


def has_entropy(class_name: str) -> bool:
    """DDPG and TD3 have deterministic policies: no entropy."""
    return class_name.rpartition(".")[2] not in ("DDPG", "TD3")


def has_squashed_entropy(class_name: str) -> bool:
    """Whether the policy is a tanh-squashed Gaussian (SAC), whose entropy the protocol's
    `sac_entropy` chooses: the Gaussian's before the tanh, or a Monte-Carlo estimate after it."""
    return class_name.rpartition(".")[2] == "SAC"


def depends_on_total_steps(algorithm: Mapping[str, Any]) -> bool:
    """Whether the run's rows depend on how long it trains in total: a schedule over training
    progress (Stable Baselines' 'linear') makes every update depend on the total length."""
    return any(isinstance(algorithm["hyperparameters"].get(key), Mapping) for key in SCHEDULED)
