import copy
from pathlib import Path

import pytest

from drlbench.plan.config import load_config
from drlbench.plan.studies import Label, identity_of

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def default_config():
    return load_config(ROOT / "config.yaml")


@pytest.fixture(scope="session")
def thesis_config():
    return load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")


@pytest.fixture
def config(default_config):
    """A fresh copy of the embedded default, safe to mutate."""
    return copy.deepcopy(default_config)


def identity(config, environment, algo, variant="default", seed=0, study="general"):
    """The identity of one label of `study` (which need not list it)."""
    library, task = environment.split("/")
    return identity_of(config, Label(study, library, task, algo, variant, seed))


def independent_key(config, label, total_steps):
    """A run's identity spelled from the config by hand (not through drlbench.runs): what it
    trains on, with which resolved algorithm entry, and its length where a 'linear' schedule
    makes it matter."""
    from drlbench.plan.config import resolve_algorithm

    algorithm = resolve_algorithm(config, label.algo, label.variant)
    linear = any(isinstance(algorithm["hyperparameters"].get(k), dict) for k in ("learning_rate", "clip_range"))
    return (label.environment, repr(sorted(algorithm.items())), label.seed, total_steps if linear else None)


def distinct_runs(config):
    """The set of independent keys of every label of every study."""
    from drlbench.plan.studies import labels_of

    keys = set()
    for name, study in config["studies"].items():
        steps = study["epochs"] * study.get("epoch_steps", config["protocol"]["epoch_steps"])
        keys |= {independent_key(config, label, steps) for label in labels_of(config, name)}
    return keys


def greedy_return(model, env_id, seeds):
    """Mean undiscounted return of the model's deterministic policy over one episode per reset
    seed: the learning checks' measure of a policy."""
    import gymnasium as gym
    import numpy as np

    env = gym.make(env_id)
    returns = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total, done = total + float(reward), terminated or truncated
        returns.append(total)
    env.close()
    return float(np.mean(returns))
