"""Stable Baselines 2.10's behaviours where Stable-Baselines3 differs, shown in built models and
environments (the thesis configuration), against the `sb3` variant (SB3's own)."""

import numpy as np
import pytest
import torch
from helpers import identity
from stable_baselines3.common.sb2_compat.rmsprop_tf_like import RMSpropTFLike

from drlbench.jobs.snapshots import snapshot_state
from drlbench.protocol.envs import make_env
from drlbench.protocol.models import FlooredVecNormalize, build_model, make_training_env
from drlbench.protocol.policies import ObservationNormalizer, gaussian_entropy, greedy_policy

pytestmark = pytest.mark.slow

LIMIT = 10  # a time limit short enough to end episodes inside one rollout


def short_episodes(config, algo, variant, **hyperparameters):
    """A model on DeepMind Cheetah (no termination) whose episodes end by a 10-step time limit."""
    config["scaling"]["enabled"] = False
    config["environments"]["dmc/cheetah"]["wrappers"] = ["flatten_observation", {"time_limit": {"max_episode_steps": LIMIT}}]
    config["algorithms"][algo]["hyperparameters"].update(hyperparameters)
    run = identity(config, "dmc/cheetah", algo, variant)
    return build_model(run, make_training_env(run))


def test_shimmy_ends_deepmind_episodes_by_truncation(default_config):
    env = make_env(default_config["environments"]["dmc/cheetah"])
    env.reset(seed=0)
    for step in range(1, 1001):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            break
    assert (step, terminated, truncated) == (1000, False, True)  # SB3 would bootstrap it; SB2 did not


def test_on_policy_time_limit_is_terminal(config):
    """SB3's rollout adds gamma * V(s_T) to the reward of a truncated step; Stable Baselines 2
    (the default) keeps the reward as it is. Same seed and weights: the rollouts agree
    everywhere but at the truncated steps."""
    rollouts = {}
    for variant in ("default", "sb3"):
        model = short_episodes(config, "a2c", variant)
        model.learn(32)  # one rollout of 32 steps, then one update
        rollouts[variant] = (model.rollout_buffer.rewards.ravel().copy(), model.rollout_buffer.episode_starts.ravel().copy())
    (faithful, starts), (native, _) = rollouts["default"], rollouts["sb3"]
    truncated = np.arange(LIMIT - 1, 32, LIMIT)
    assert np.all(starts[truncated + 1] == 1)  # the steps where an episode ended by its time limit
    differs = np.flatnonzero(~np.isclose(faithful, native))
    assert list(differs) == list(truncated)
    assert np.all(native[truncated] - faithful[truncated] != 0)


@pytest.mark.parametrize("algo", ["td3", "sac", "ddpg"])
def test_off_policy_time_limit_is_stored_as_terminal(config, algo):
    for variant, stored_as_done in (("default", 1.0), ("sb3", 0.0)):
        model = short_episodes(config, algo, variant, learning_starts=100)
        model.learn(2 * LIMIT + 5)
        buffer = model.replay_buffer
        ends = np.arange(LIMIT - 1, 2 * LIMIT, LIMIT)
        effective = buffer.dones.ravel() * (1 - buffer.timeouts.ravel())  # what the critic's target sees
        assert np.all(buffer.dones.ravel()[ends] == 1)
        assert np.all(effective[ends] == stored_as_done), variant
        assert effective[: 2 * LIMIT + 5].sum() == (len(ends) if stored_as_done else 0)


def test_a2c_optimizer_is_tensorflows_rmsprop(config):
    config["scaling"]["enabled"] = False
    faithful = build_model(run := identity(config, "gym/hopper", "a2c"), make_training_env(run))
    native = build_model(run := identity(config, "gym/hopper", "a2c", "sb3"), make_training_env(run))
    assert type(faithful.policy.optimizer) is RMSpropTFLike
    assert (faithful.policy.optimizer.defaults["alpha"], faithful.policy.optimizer.defaults["eps"]) == (0.99, 1e-5)
    assert type(native.policy.optimizer) is torch.optim.RMSprop
    # TensorFlow's: the square average starts at 1 and epsilon sits inside the square root.
    parameter = torch.nn.Parameter(torch.zeros(1))
    optimizer = RMSpropTFLike([parameter], lr=0.1, alpha=0.99, eps=1e-5)
    parameter.grad = torch.ones(1)
    optimizer.step()
    square_average = 0.99 * 1 + 0.01 * 1**2
    assert parameter.item() == pytest.approx(-0.1 / np.sqrt(square_average + 1e-5))


def test_ddpg_observations_are_clipped_at_five_with_a_floored_scale(config):
    config["scaling"]["enabled"] = False
    run = identity(config, "gym/hopper", "ddpg")
    model = build_model(run, make_training_env(run))
    env = model.get_env()
    assert isinstance(env, FlooredVecNormalize) and env.clip_obs == 5.0 and env.min_var == 0.01
    env.obs_rms.mean = np.zeros(11)
    env.obs_rms.var = np.full(11, 1e-4)  # below the floor: the scale is sqrt(1e-2) = 0.1
    obs = np.linspace(-1.0, 1.0, 11)[None, :]
    assert np.allclose(env.normalize_obs(obs), np.clip(obs / 0.1, -5, 5))
    assert env.normalize_obs(obs).min() == -5.0 and env.normalize_obs(obs).max() == 5.0
    # Evaluation's frozen copy transforms as training does.
    frozen = ObservationNormalizer.from_state(snapshot_state(model)["observation_normalization"])
    assert np.allclose(frozen.normalize_obs(obs), env.normalize_obs(obs))


def test_sac_entropy_is_the_gaussians_before_the_tanh(config):
    config["scaling"]["enabled"] = False
    run = identity(config, "gym/hopper", "sac")
    assert run["evaluation"]["sac_entropy"] == "gaussian" and "entropy_samples" not in run["evaluation"]
    model = build_model(run, make_training_env(run))
    obs = np.random.default_rng(0).normal(size=(5, 11)).astype(np.float32)
    _, entropy = greedy_policy(model, None, run).act(obs)
    _, log_std, _ = model.policy.actor.get_action_dist_params(torch.as_tensor(obs))
    by_hand = (log_std.detach().numpy() + 0.5 * np.log(2 * np.pi * np.e)).sum(axis=1)
    assert np.allclose(entropy, by_hand, atol=1e-5)
    assert np.allclose(gaussian_entropy(torch.zeros(1, 3)).numpy(), 3 * 0.5 * np.log(2 * np.pi * np.e))
    config["protocol"]["sac_entropy"] = "squashed"  # the other estimate stays available
    squashed = identity(config, "gym/hopper", "sac")
    _, estimate = greedy_policy(model, None, squashed).act(obs)
    assert np.all(estimate < entropy)  # tanh contracts: the squashed entropy is lower
