"""The 12 environments of Table 2.1, built for real."""

import gymnasium as gym
import numpy as np
import pytest

from drlbench.protocol.envs import environment_table, make_env, random_episode_lengths, register_environments

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def table(default_config):
    return environment_table(default_config["environments"]).set_index("environment")


def test_all_twelve_build_with_their_dimensions(table, default_config):
    assert len(table) == 12
    for name, entry in default_config["environments"].items():
        row = table.loc[name]
        env = make_env(entry)
        assert row["obs_dim"] == env.observation_space.shape[0]
        assert row["act_dim"] == env.action_space.shape[0]
        assert len(env.observation_space.shape) == 1  # DMC's Dict observations arrive flattened
        env.close()
        assert row["episode_limit"] == 1000
        if name != "gym/ant":  # Ant-v3 had 111 with 84 always-zero contact forces: the report explains it
            assert (row["obs_dim"], row["act_dim"]) == (entry["thesis"]["obs_dim"], entry["thesis"]["act_dim"])
    assert table.loc["gym/ant", "obs_dim"] == 111 - 84
    assert "contact-force" in table.loc["gym/ant", "note"]


def test_gym_tasks_are_the_v4_closest_to_the_thesis_v3(table, default_config):
    """v4 = v3 on the new bindings (the thesis ran v3); Ant without contact forces, whose
    entries and cost were zero under mujoco-py 2.0, so its reward has no contact cost."""
    for name in ("gym/hopper", "gym/walker", "gym/cheetah", "gym/ant"):
        assert table.loc[name, "id"].endswith("-v4")
        assert table.loc[name, "thesis_id"] == table.loc[name, "id"].replace("-v4", "-v3")
    assert table.loc["gym/ant", "kwargs"] == "use_contact_forces=False"
    env = make_env(default_config["environments"]["gym/ant"])
    env.reset(seed=0)
    _, _, _, _, info = env.step(env.action_space.sample())
    assert "reward_ctrl" in info and "contact_cost" not in info
    with_forces = gym.make("Ant-v4", use_contact_forces=True)
    assert with_forces.observation_space.shape == (111,)  # the thesis's count, but the forces are no longer zero


def _episode(env, seed, steps=60):
    obs, _ = env.reset(seed=seed)
    actions = np.random.default_rng(123).uniform(-1, 1, size=(steps, env.action_space.shape[0]))
    observations, rewards = [obs], []
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action.astype(env.action_space.dtype))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards)


@pytest.mark.parametrize("name", ["gym/hopper", "pybullet/hopper", "dmc/cheetah"])
def test_an_episode_is_a_function_of_its_seed_alone(default_config, name):
    entry = default_config["environments"][name]
    fresh = make_env(entry)
    used = make_env(entry)
    _episode(used, seed=999)  # whatever ran before...
    _episode(used, seed=5)
    obs_fresh, rewards_fresh = _episode(fresh, seed=77)
    obs_used, rewards_used = _episode(used, seed=77)  # ...the same seed gives the same episode
    np.testing.assert_array_equal(obs_fresh, obs_used)
    np.testing.assert_array_equal(rewards_fresh, rewards_used)


def test_pybullet_first_episode_trap_is_real():
    """Why make_env warms up: without it, PyBullet's first episode differs from later ones."""
    register_environments("HopperBulletEnv-v0")
    env = gym.make("HopperBulletEnv-v0")
    _, first = _episode(env, seed=3)
    _, second = _episode(env, seed=3)
    assert not np.array_equal(first, second)


def test_fixed_horizon_flags_match_the_environments(default_config):
    """A fixed-horizon environment never ends an episode early, not even under random actions
    (PyBullet's HalfCheetah: its _isDone is always False); Hopper and Walker fall at once."""
    for name, entry in default_config["environments"].items():
        env = make_env(entry)
        lengths = random_episode_lengths(env, episodes=2)
        env.close()
        if entry["fixed_horizon"]:
            assert lengths == [1000, 1000], name
        elif name.split("/")[1] in ("hopper", "walker"):
            assert max(lengths) < 1000, name
