"""Fixed tables that turn config data into objects: policy types, schedules, noise and
activations. Config values are looked up here, never evaluated; a class is named by its module
path, which is imported (drlbench.protocol.algorithm_classes), never evaluated.

Snakemake imports this module to plan; numpy, torch and the algorithm libraries are imported
only where an object is built, so that planning thousands of runs stays fast."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from drlbench._moved import real_path


#: The policy types: what the protocol measures of each (drlbench.protocol.policies evaluates each
#: type; the report's method text prints these). A class belongs to a type by deriving from its
#: base, checked before any job (drlbench.protocol.algorithm_classes.check_algorithms).
@dataclass(frozen=True)
class PolicyType:
    on_policy: bool  # its rollout is n_steps x n_envs; off-policy: train_freq x n_envs
    base: str  # the Stable-Baselines3 class an algorithm of this type derives from
    action: str  # the greedy action
    value: str  # the value estimate V at an episode's initial state s0
    entropy: str | None  # None: the policy has none, and its runs have no entropy rows
    squashed: bool = False  # a tanh-squashed Gaussian, whose entropy protocol.sac_entropy chooses


_SQUASHED = "protocol.sac_entropy's: the Gaussian's before the tanh (gaussian) or a Monte-Carlo estimate after it (squashed)"
POLICY_TYPES = {
    "on_policy": PolicyType(
        on_policy=True,
        base="stable_baselines3.common.on_policy_algorithm.OnPolicyAlgorithm",
        action="the distribution's mode, clipped to the action bounds",
        value="the critic's V(s0)",
        entropy="the distribution's exact entropy (a diagonal Gaussian's: sum_i log std_i + 0.5 log(2 pi e))",
    ),
    "recurrent": PolicyType(
        on_policy=True,
        base="sb3_contrib.RecurrentPPO",
        action="the distribution's mode given the actor's LSTM state, clipped to the action bounds; each evaluation environment "
        "carries its own state from step to step, zeroed at every episode start",
        value="the critic's V(s0) at the episode start, its LSTM state zeroed (the critic's own LSTM; the actor's with shared_lstm)",
        entropy="the distribution's exact entropy given the actor's LSTM state (a diagonal Gaussian's: sum_i log std_i + 0.5 log(2 pi e))",
    ),
    "deterministic_actor": PolicyType(
        on_policy=False,
        base="stable_baselines3.TD3",  # SB3's DDPG is a TD3
        action="mu(s)",
        value="the smallest critic at (s0, mu(s0)); DDPG has one critic",
        entropy=None,
    ),
    "sac": PolicyType(
        on_policy=False,
        base="stable_baselines3.SAC",
        action="tanh(mean)",
        value="min(Q1, Q2) at (s0, tanh(mean)), Section 3.1's 'minimum value of the two Q-value functions'",
        entropy=_SQUASHED,
        squashed=True,
    ),
    "tqc": PolicyType(
        on_policy=False,
        base="sb3_contrib.TQC",
        action="tanh(mean)",
        value="the mean of the kept quantiles at (s0, tanh(mean)): the online critics' quantiles pooled and sorted, the top "
        "top_quantiles_to_drop_per_net x n_critics dropped. The online critics, as TQC's actor loss reads them (its target reads the "
        "target critics, a Polyak-averaged copy that lags the model evaluated); truncated, as its target truncates the next state's "
        "quantiles, which is how TQC values a state when it bootstraps (the actor loss instead takes the mean of all the quantiles, "
        "none dropped); without the target's entropy term",
        entropy=_SQUASHED,
        squashed=True,
    ),
    "crossq": PolicyType(
        on_policy=False,
        base="sb3_contrib.CrossQ",
        action="tanh(mean)",
        value="the smallest critic at (s0, tanh(mean)), the batch renormalization in evaluation mode (its running statistics "
        "used, none updated), as CrossQ's actor loss reads the critics; not as its target, which takes the smallest critic at "
        "(s', a') from the training-mode forward pass over the joint batch of (s, a) and (s', a'), normalized by that batch's "
        "statistics, which an evaluation has no batch to take from (CrossQ has no target networks)",
        entropy=_SQUASHED,
        squashed=True,
    ),
}
#: The policy type of each class the thesis's rows and the contenders use, by real path (a run's
#: identity spells a moved class's old path: class_policy_type reads either); a class outside this
#: table (a user's own) states its `policy_type` in its config entry.
CLASS_POLICY_TYPES = {
    "stable_baselines3.A2C": "on_policy",
    "stable_baselines3.PPO": "on_policy",
    "sb3_contrib.TRPO": "on_policy",
    "sb3_contrib.RecurrentPPO": "recurrent",
    "drlbench.protocol.sb2.PPO1": "on_policy",
    "drlbench.protocol.sb2.PPO2": "on_policy",
    "drlbench.protocol.sb2.TRPO": "on_policy",
    "stable_baselines3.DDPG": "deterministic_actor",
    "stable_baselines3.TD3": "deterministic_actor",
    "drlbench.protocol.ddpg_two_rates.DDPG": "deterministic_actor",
    "drlbench.protocol.sb2.DDPG": "deterministic_actor",
    "drlbench.protocol.sb2.TD3": "deterministic_actor",
    "stable_baselines3.SAC": "sac",
    "drlbench.protocol.sb2.SAC": "sac",  # Stable Baselines 2.10's updates on SB3's structure
    "sb3_contrib.TQC": "tqc",
    "sb3_contrib.CrossQ": "crossq",
}
#: Classes that cannot run through the protocol, refused before any job (a subclass too) with the reason.
REFUSED_CLASSES = {
    "sb3_contrib.ARS": "Augmented Random Search has no critic, so no value estimate V(s0), and its policy is a plain linear or MLP "
    "map with no action distribution; it trains by running whole episodes of 2 x n_delta perturbed copies of its weights, so the "
    "steps between two updates follow the episodes' lengths and an epoch cannot end on an update",
    "sb3_contrib.MaskablePPO": "MaskablePPO samples masked categorical distributions over discrete actions (Discrete, MultiDiscrete, "
    "MultiBinary) and needs each environment's action_masks(); every task here has continuous (Box) actions",
    "sb3_contrib.QRDQN": "QR-DQN chooses among discrete actions (Discrete only) by its quantile Q-network; every task here has continuous (Box) actions",
}
#: The policy an entry runs with unless it names one (its `policy`); left out of the run identity,
#: so that the entries that never named one keep their runs' keys.
DEFAULT_POLICY = "MlpPolicy"
#: The top-level packages whose versions every run's manifest records (drlbench.plan.software):
#: a class from any other package has its distribution's version in its runs' identity.
STACK_MODULES = ("stable_baselines3", "sb3_contrib", "drlbench")

#: Activation names, as torch.nn classes.
ACTIVATIONS = {"relu": "ReLU", "tanh": "Tanh", "elu": "ELU", "leaky_relu": "LeakyReLU"}
#: Optimizer names (policy_kwargs.optimizer_class): module and class.
OPTIMIZERS = {
    "adam": ("torch.optim", "Adam"),
    "rmsprop": ("torch.optim", "RMSprop"),
    # TensorFlow's RMSProp, as Stable Baselines 2's A2C: epsilon inside the square root, accumulator starting at 1
    "rmsprop_tf_like": ("stable_baselines3.common.sb2_compat.rmsprop_tf_like", "RMSpropTFLike"),
    # Stable Baselines 2's MpiAdam and TensorFlow's Adam: epsilon added before the bias correction
    "adam_tf_like": ("drlbench.protocol.sb2.optim", "MpiAdam"),
}

#: Hyperparameters that may be given as a schedule.
SCHEDULED = ("learning_rate", "critic_learning_rate", "clip_range")


def class_policy_type(path: str) -> str | None:
    """The table's policy type of a class, named by its real path or its identity name."""
    return CLASS_POLICY_TYPES.get(real_path(path))


def policy_type_name(algorithm: Mapping[str, Any]) -> str:
    """The policy type of a (resolved) algorithm entry: its class's in the table, else the
    entry's `policy_type` (the config check makes sure there is one, and that the two agree)."""
    return class_policy_type(algorithm["class"]) or algorithm["policy_type"]


def policy_type(algorithm: Mapping[str, Any]) -> PolicyType:
    return POLICY_TYPES[policy_type_name(algorithm)]


def depends_on_total_steps(algorithm: Mapping[str, Any]) -> bool:
    """Whether the run's rows depend on how long it trains in total: a schedule over training
    progress (Stable Baselines' 'linear') makes every update depend on the total length."""
    return any(isinstance(algorithm["hyperparameters"].get(key), Mapping) for key in SCHEDULED)
