import gymnasium as gym
import numpy as np
import pytest

from drlbench.protocol.evaluation import GreedyPolicy, episode_rows, episode_seed, evaluate_snapshot, run_episodes
from drlbench.stats.episodes import discounted_return, episodes_within_budget

pytestmark = pytest.mark.slow


class ToyEnv(gym.Env):
    """Deterministic given the reset seed: the seed fixes the episode's length (3..40) and
    start state; reward = action . state, so returns depend on the policy too."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (2,), np.float64)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float64)

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.horizon = int(self.np_random.integers(3, 41))
        self.state = self.np_random.normal(size=2)
        self.t = 0
        return self.state.copy(), {}

    def step(self, action):
        reward = float(np.dot(action, self.state))
        self.state = 0.9 * self.state + 0.1 * np.asarray(action)
        self.t += 1
        return self.state.copy(), reward, self.t >= self.horizon, False, {}


class ToyPolicy(GreedyPolicy):
    """Batched and row-independent: each row's outputs depend on that row alone."""

    def act(self, observations):
        actions = np.tanh(observations[:, ::-1] * 2.0)
        return actions, np.abs(observations).sum(axis=1)

    def value(self, observations):
        return observations.sum(axis=1) * 10.0


def sequential_reference(policy, seed_of, budget):
    """The protocol written as the thesis states it: one environment, episodes in order."""
    env, episodes, used = ToyEnv(), [], 0
    index = 0
    while used < budget:
        obs, _ = env.reset(seed=seed_of(index))
        value = float(policy.value(obs[None])[0])
        rewards, entropies, done = [], [], False
        while not done:
            action, entropy = policy.act(obs[None])
            obs, reward, terminated, truncated, _ = env.step(action[0])
            rewards.append(reward)
            entropies.append(entropy[0])
            done = terminated or truncated
        used += len(rewards)
        if used <= budget:
            episodes.append((index, rewards, value, float(np.mean(entropies))))
        index += 1
    return episodes


@pytest.mark.parametrize("n_envs", [1, 3, 8])
@pytest.mark.parametrize("budget", [1, 57, 200, 1000])
def test_batched_equals_sequential(n_envs, budget):
    seed_of = lambda i: episode_seed(7, 2, i)
    policy = ToyPolicy()
    batched = run_episodes([ToyEnv() for _ in range(n_envs)], policy, seed_of, budget)
    reference = sequential_reference(policy, seed_of, budget)
    assert [e.index for e in batched] == [r[0] for r in reference]
    for episode, (_, rewards, value, entropy) in zip(batched, reference):
        assert episode.rewards == rewards
        assert episode.value_estimate == value
        assert np.mean(episode.entropies) == entropy
    assert sum(len(e.rewards) for e in batched) <= budget


def test_rows_hold_the_five_metrics():
    episodes = run_episodes([ToyEnv() for _ in range(4)], ToyPolicy(), lambda i: episode_seed(0, 0, i), 300)
    rows = episode_rows(episodes, gamma=0.99)
    assert rows["episode"].tolist() == list(range(len(episodes)))
    assert episodes_within_budget(rows["length"].tolist(), 300) == len(rows)
    first = episodes[0]
    assert rows.loc[0, "return"] == pytest.approx(sum(first.rewards))
    assert rows.loc[0, "discounted_return"] == pytest.approx(discounted_return(first.rewards, 0.99))
    assert rows.loc[0, "entropy"] == pytest.approx(np.mean(first.entropies))
    assert rows.loc[0, "episode_seed"] == episode_seed(0, 0, 0)


def test_episode_seeds_are_a_documented_function():
    expected = int(np.random.SeedSequence(3, spawn_key=(5, 11)).generate_state(1)[0])  # seed 3, after 5 steps, episode 11
    assert episode_seed(3, 5, 11) == expected
    seeds = {episode_seed(s, e, i) for s in range(3) for e in range(3) for i in range(20)}
    assert len(seeds) == 180  # distinct across seeds, epochs and episodes


def test_budget_shorter_than_any_episode_is_an_error():
    with pytest.raises(RuntimeError, match="eval_steps=2"):
        evaluate_snapshot([ToyEnv()], ToyPolicy(), run_seed=0, timesteps=0, budget=2, gamma=0.99)
