"""The evaluation protocol of Section 3.1, batched.

A frozen policy acts greedily. Episodes are indexed 0, 1, 2, ... and episode i of the evaluation
after t training steps starts from `reset(seed=episode_seed(run_seed, t, i))`. The sequential protocol runs them in index order
until their lengths sum past the step budget; the episodes that complete within the budget
count, the one cut off does not (`drlbench.stats.episodes.episodes_within_budget`).

Here several environments run side by side, one batched forward pass per step, and each takes
the next episode index when its episode ends. Since an episode is a function of its seed and the
policy alone (a policy's memory, RecurrentPPO's LSTM state, is kept per environment and zeroed
at each episode's start), the counted episodes are exactly the sequential protocol's: an episode is cut as
soon as the lengths it and its predecessors have reached already exceed the budget (then it
cannot count), and the final selection applies the prefix rule to the finished episodes.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np
import pandas as pd

from drlbench.protocol.algorithm_classes import hyperparameter
from drlbench.protocol.envs import make_env
from drlbench.stats.episodes import discounted_return, episodes_within_budget


def episode_seed(run_seed: int, timesteps: int, episode: int) -> int:
    """The reset seed of evaluation episode `episode` after `timesteps` training steps, for run
    seed `run_seed`: `numpy.random.SeedSequence(run_seed, spawn_key=(timesteps, episode))
    .generate_state(1)[0]`, a 32-bit integer. It depends on neither the algorithm nor the
    study's epoch length, so every algorithm at a given seed and step count is evaluated from the
    same initial states, and a study with longer epochs reads the same evaluation."""
    return int(np.random.SeedSequence(run_seed, spawn_key=(timesteps, episode)).generate_state(1)[0])


class GreedyPolicy:
    """A frozen greedy policy, batched: subclasses give `act` and `value`; `step` is the two in
    one call, which a subclass may override to share the work (one actor pass for both). A policy
    with a memory (an LSTM's state) keeps one per environment slot: `begin` starts an evaluation
    over that many slots, and `step` is told each row's slot and whether its episode starts."""

    def begin(self, slots: int) -> None:
        """Before an evaluation over `slots` environments; a memoryless policy has nothing to do."""

    def act(self, observations: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """(K, obs_dim) raw observations -> (K, act_dim) environment actions and (K,) entropies
        of the policy's action distribution at these states (None where it has none)."""
        raise NotImplementedError

    def value(self, observations: np.ndarray) -> np.ndarray:
        """(K, obs_dim) raw observations -> (K,) value estimates."""
        raise NotImplementedError

    def step(self, observations: np.ndarray, first: np.ndarray, slots: np.ndarray) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
        """`act`, and (K,) value estimates at the rows where the (K,) mask `first` is set (each
        episode's initial state), NaN elsewhere; `slots`: (K,) each row's environment slot."""
        values = np.full(len(observations), np.nan)
        if first.any():
            values[first] = self.value(observations[first])
        return (*self.act(observations), values)


@dataclass
class Episode:
    index: int
    seed: int
    rewards: list[float] = field(default_factory=list)
    entropies: list[float] = field(default_factory=list)
    value_estimate: float = float("nan")
    done: bool = False


def run_episodes(
    envs: Sequence[gym.Env],
    policy: GreedyPolicy,
    seed_of: Callable[[int], int],
    budget: int,
) -> list[Episode]:
    """Run the budget's episodes over len(envs) environments; return the counted ones in order.

    Works for any number of environments (one gives the sequential protocol itself).
    """
    episodes: list[Episode] = []  # every started episode, by index
    steps = np.zeros(budget + len(envs) + 1, dtype=np.int64)  # steps run so far, by episode index
    slots: list[Episode | None] = [None] * len(envs)
    observations: list[np.ndarray | None] = [None] * len(envs)

    def start(slot: int) -> bool:
        index = len(episodes)
        if steps[:index].sum() >= budget:  # episode `index` would end past the budget
            return False
        episode = Episode(index, seed_of(index))
        observations[slot], _ = envs[slot].reset(seed=episode.seed)
        episodes.append(episode)
        slots[slot] = episode
        return True

    policy.begin(len(envs))
    for slot in range(len(envs)):
        start(slot)
    while any(episode is not None for episode in slots):
        active = [slot for slot, episode in enumerate(slots) if episode is not None]
        first = np.array([not slots[slot].rewards for slot in active])  # V at each new episode's initial state
        actions, entropies, values = policy.step(np.stack([observations[s] for s in active]), first, np.array(active))
        entropies = entropies.tolist() if entropies is not None else None
        for row, slot in enumerate(active):
            episode = slots[slot]
            if first[row]:
                episode.value_estimate = float(values[row])
            observations[slot], reward, terminated, truncated, _ = envs[slot].step(actions[row])
            episode.rewards.append(float(reward))
            steps[episode.index] += 1
            if entropies is not None:
                episode.entropies.append(entropies[row])
            if terminated or truncated:
                episode.done = True
                slots[slot] = None
        # Cut every episode that can no longer count: the steps it and its predecessors have
        # run already exceed the budget. Then give free slots the next episodes, in index order.
        reached = np.cumsum(steps[: len(episodes)])
        for slot, episode in enumerate(slots):
            if episode is not None and reached[episode.index] > budget:
                slots[slot] = None
        for slot in range(len(envs)):
            if slots[slot] is None:
                start(slot)
    lengths = []
    for episode in episodes:  # the prefix rule needs every episode up to the first unfinished
        if not episode.done:
            break
        lengths.append(len(episode.rewards))
    return episodes[: episodes_within_budget(lengths, budget)]


#: The columns of an evaluation table after `run` and `timesteps`: one row per counted episode.
EPISODE_COLUMNS = ["episode", "episode_seed", "return", "discounted_return", "length", "value_estimate", "entropy"]


def episode_rows(episodes: Sequence[Episode], gamma: float) -> pd.DataFrame:
    """One row per episode with the five metrics of Section 3.1."""
    return pd.DataFrame(
        {
            "episode": [e.index for e in episodes],
            "episode_seed": np.array([e.seed for e in episodes], dtype="int64"),
            "return": [float(np.sum(e.rewards)) for e in episodes],
            "discounted_return": [discounted_return(e.rewards, gamma) for e in episodes],
            "length": np.array([len(e.rewards) for e in episodes], dtype="int64"),
            "value_estimate": [e.value_estimate for e in episodes],
            "entropy": pd.array([float(np.mean(e.entropies)) if e.entropies else None for e in episodes], dtype="Float64"),
        }
    )


def evaluate_snapshot(envs: Sequence[gym.Env], policy: GreedyPolicy, run_seed: int, timesteps: int, budget: int, gamma: float) -> pd.DataFrame:
    episodes = run_episodes(envs, policy, lambda i: episode_seed(run_seed, timesteps, i), budget)
    if not episodes:
        raise RuntimeError(
            f"evaluation after {timesteps} steps: no episode completed within protocol.eval_steps={budget}; the budget must cover at least one full episode"
        )
    return episode_rows(episodes, gamma)


class Evaluator:
    """The protocol's evaluation for one run: its environments are built once and reused at
    every evaluation point (each episode depends on its seed alone). Collects the rows, keyed by
    the training steps before the evaluation, and the times."""

    def __init__(self, identity: Mapping[str, Any], eval_envs: int):
        self.identity = identity
        self.budget = identity["evaluation"]["eval_steps"]
        self.gamma = hyperparameter(identity["algorithm"], "gamma")
        self.envs = [make_env(identity["environment"]) for _ in range(eval_envs)]
        self.frames: list[pd.DataFrame] = []
        self.timing: list[dict[str, Any]] = []

    def __call__(self, timesteps: int, policy: GreedyPolicy) -> pd.DataFrame:
        wall0, cpu0 = time.perf_counter(), time.process_time()
        rows = evaluate_snapshot(self.envs, policy, self.identity["seed"], timesteps, self.budget, self.gamma)
        wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
        rows.insert(0, "timesteps", np.int64(timesteps))
        self.frames.append(rows)
        self.timing.append({"timesteps": timesteps, "eval_wall_s": wall, "eval_cpu_s": cpu, "episodes": len(rows)})
        return rows

    def close(self) -> None:
        for env in self.envs:
            env.close()
