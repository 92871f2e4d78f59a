"""The policy as configuration: an entry's `policy` (MlpPolicy unless named, and then left out of
the run identity), checked against what its class accepts before any job; the constructor
arguments that are not hyperparameters, refused with where each belongs; the classes refused
with their reason; and RecurrentPPO through the protocol (its LSTM state per evaluation
environment, zeroed at every episode start; batched equals one by one; a tiny study)."""

import copy

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest
import sb3_contrib
import torch
import yaml
from helpers import ROOT, TEST_CONFIG, identity, snakemake

from drlbench.plan.config import NOT_HYPERPARAMETERS, ConfigError, check_config, resolve_algorithm
from drlbench.plan.registry import CLASS_POLICY_TYPES, DEFAULT_POLICY, REFUSED_CLASSES
from drlbench.plan.studies import plan_of
from drlbench.protocol.algorithm_classes import AlgorithmClassError, check_algorithms, entry_errors
from drlbench.protocol.evaluation import Evaluator, episode_rows, episode_seed, run_episodes
from drlbench.protocol.models import build_model, make_training_env
from drlbench.protocol.policies import RecurrentGreedy, greedy_policy


def config_error(config):
    with pytest.raises(ConfigError) as raised:
        check_config(config)
    return str(raised.value)


def test_the_default_policy_named_or_not_keeps_every_run_key(config):
    before = plan_of(config).specs
    for entry in config["algorithms"].values():
        entry.setdefault("policy", DEFAULT_POLICY)
    check_config(config)
    after = plan_of(config).specs
    assert list(after) == list(before) and after == before
    config["algorithms"]["sac"]["policy"] = "stable_baselines3.sac.policies.SACPolicy"  # another spelling: another identity
    assert set(plan_of(config).specs) != set(before)


@pytest.mark.parametrize("name", sorted(NOT_HYPERPARAMETERS))
def test_a_protocol_argument_among_the_hyperparameters_says_where_it_belongs(config, name):
    config["algorithms"]["sac"]["hyperparameters"][name] = "x"
    config["variants"]["big"]["hyperparameters"][name] = "x"
    message = config_error(config)
    where = {"policy": "set it as algorithms.sac.policy", "env": "`environments` section", "seed": "`seeds`", "device": "CPU"}[name]
    assert f"config key 'algorithms.sac.hyperparameters.{name}': the {'environment' if name == 'env' else name} is not a hyperparameter" in message
    assert where in message and f"config key 'variants.big.hyperparameters.{name}'" in message
    assert "anyOf" not in message and "should not be valid" not in message


def test_a_bad_policy_is_refused_naming_the_key_and_what_the_class_takes(config):
    sac = resolve_algorithm(config, "sac", "sb3")
    (message,) = entry_errors("algorithms.sac", sac | {"policy": "MlpLstmPolicy"}, "sb3")
    assert message.startswith("config key 'algorithms.sac.policy' (variant sb3): 'MlpLstmPolicy' is not a policy stable_baselines3.SAC takes")
    assert "MlpPolicy, CnnPolicy, MultiInputPolicy" in message and "stable_baselines3.sac.policies.SACPolicy" in message
    with pytest.raises(AlgorithmClassError, match=r"algorithms\.sac\.policy"):
        check_algorithms({("sac", "sb3"): sac | {"policy": "MlpLstmPolicy"}})
    recurrent = resolve_algorithm(config, "recurrent_ppo", "default")
    default = {k: v for k, v in recurrent.items() if k != "policy"}
    (message,) = entry_errors("algorithms.recurrent_ppo", default)  # MlpPolicy, the default, is no LSTM policy
    assert "'MlpPolicy' (the default) is not a policy sb3_contrib.RecurrentPPO takes; it takes: MlpLstmPolicy" in message


def test_a_policy_class_by_module_path_is_imported_and_checked(config):
    ppo = resolve_algorithm(config, "ppo1", "sb3")
    assert not list(entry_errors("algorithms.ppo1", ppo | {"policy": "stable_baselines3.common.policies.ActorCriticPolicy"}))
    (message,) = entry_errors("algorithms.ppo1", ppo | {"policy": "stable_baselines3.sac.policies.SACPolicy"})
    assert "is not a subclass of stable_baselines3.common.policies.ActorCriticPolicy, the policy stable_baselines3.PPO builds" in message
    (message,) = entry_errors("algorithms.ppo1", ppo | {"policy": "no_such_package.Policy"})
    assert message.startswith("config key 'algorithms.ppo1.policy': policy class 'no_such_package.Policy': module 'no_such_package' is not installed")
    (message,) = entry_errors("algorithms.ppo1", ppo | {"policy": "MultiInputPolicy"})  # accepted by PPO, but not by the protocol
    assert "reads dict observations" in message
    run = identity(config, "gym/hopper", "ppo1", "sb3")
    run["algorithm"]["policy"] = "stable_baselines3.common.policies.ActorCriticPolicy"
    assert type(build_model(run, make_training_env(run)).policy).__name__ == "ActorCriticPolicy"


def test_a_policy_with_bad_syntax_is_refused_at_parse_time(config):
    config["algorithms"]["sac"]["policy"] = "__import__('os')"
    assert "config key 'algorithms.sac.policy'" in config_error(config)


@pytest.mark.parametrize("name", sorted(REFUSED_CLASSES))
def test_a_refused_class_is_refused_before_any_job_with_its_reason(config, name):
    config["algorithms"]["a2c"]["class"] = name
    message = config_error(config)
    assert f"config key 'algorithms.a2c.class': {name} cannot run through the protocol: {REFUSED_CLASSES[name]}" in message
    if name == "sb3_contrib.ARS":
        assert "no critic" in message and "no action distribution" in message
    entry = resolve_algorithm(config, "a2c", "default") | {"policy_type": "on_policy"}
    (message,) = entry_errors("algorithms.a2c", entry)  # the full check says it too, for a subclass as well
    assert f"cannot run through the protocol: {REFUSED_CLASSES[name]}" in message


def test_a_subclass_of_a_refused_class_is_refused(config, tmp_path, monkeypatch):
    (tmp_path / "myars.py").write_text("from sb3_contrib import ARS\n\n\nclass MyARS(ARS):\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    entry = resolve_algorithm(config, "a2c", "default") | {"class": "myars.MyARS", "policy_type": "on_policy", "hyperparameters": {}}
    (message,) = entry_errors("algorithms.mine", entry)
    assert "myars.MyARS (a subclass of sb3_contrib.ARS) cannot run through the protocol: Augmented Random Search has no critic" in message


def test_every_sb3_contrib_class_runs_or_is_refused():
    classes = {f"sb3_contrib.{name}" for name in sb3_contrib.__all__}
    assert classes <= set(CLASS_POLICY_TYPES) | set(REFUSED_CLASSES), sorted(classes - set(CLASS_POLICY_TYPES) - set(REFUSED_CLASSES))


def test_a_recurrent_class_stated_as_on_policy_is_refused(config, tmp_path, monkeypatch):
    """RecurrentPPO is an OnPolicyAlgorithm, but the on_policy view reads no LSTM state."""
    (tmp_path / "myrecurrent.py").write_text("from sb3_contrib import RecurrentPPO\n\n\nclass Mine(RecurrentPPO):\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    entry = resolve_algorithm(config, "recurrent_ppo", "default") | {"class": "myrecurrent.Mine", "policy_type": "on_policy"}
    (message,) = entry_errors("algorithms.mine", entry)
    assert (
        message
        == "config key 'algorithms.mine.policy_type': myrecurrent.Mine derives from sb3_contrib.RecurrentPPO, whose policy type is 'recurrent'; state that one"
    )
    assert not list(entry_errors("algorithms.mine", entry | {"policy_type": "recurrent"}))


# ---- RecurrentPPO through the protocol --------------------------------------------------------

LIMIT = 40  # short episodes: several per evaluation, so that slots are reused


def recurrent_run(config, normalize=False):
    config["protocol"]["eval_steps"] = 400
    config["environments"]["gym/hopper"]["wrappers"] = [{"time_limit": {"max_episode_steps": LIMIT}}]
    run = identity(config, "gym/hopper", "recurrent_ppo")
    run["algorithm"]["normalize"] = normalize
    run["algorithm"]["hyperparameters"].update(n_steps=64, batch_size=64, n_epochs=2, policy_kwargs={"lstm_hidden_size": 16, "net_arch": [16]})
    return run


@pytest.fixture(scope="module")
def trained(default_config):
    """A RecurrentPPO model trained a little (its LSTM's weights matter), and its run."""
    run = recurrent_run(copy.deepcopy(default_config))
    model = build_model(run, make_training_env(run))
    model.learn(512)
    return run, model


class NoReset(RecurrentGreedy):
    """The view without its reset at episode starts: what the tests must tell apart."""

    def _greedy(self, obs, state, starts):
        return super()._greedy(obs, state, torch.zeros_like(starts))


class Toy(gym.Env):
    """Hopper's spaces, episodes of 3 to 40 steps as the reset seed says (an untrained Hopper
    stands to the time limit); reward and next state depend on the action."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (11,), np.float64)
    action_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.horizon, self.state, self.t = int(self.np_random.integers(3, 41)), self.np_random.normal(size=11), 0
        return self.state.copy(), {}

    def step(self, action):
        reward = float(np.dot(action, self.state[:3]))
        self.state = 0.9 * self.state
        self.state[:3] += np.asarray(action, dtype=np.float64)
        self.t += 1
        return self.state.copy(), reward, self.t >= self.horizon, False, {}


def toy_rows(policy, n_envs, budget=600):
    episodes = run_episodes([Toy() for _ in range(n_envs)], policy, lambda i: episode_seed(0, 512, i), budget)
    return episode_rows(episodes, gamma=0.99)


@pytest.mark.slow
def test_recurrent_evaluation_batched_equals_one_by_one(trained):
    """As for every view: the same episodes, seeds and lengths exactly; the floats to the
    rounding of a batched matrix product against a single row's (pandas' rtol 1e-5, as
    tests/jobs/test_train.py compares the MLP views' reevaluation)."""
    run, model = trained
    rows = {n: toy_rows(greedy_policy(model, None, run), n) for n in (1, 3, 8)}
    assert len(rows[1]) >= 20 and rows[1]["length"].nunique() > 5  # slots are reused unevenly
    for n in (3, 8):
        pd.testing.assert_frame_equal(rows[1], rows[n])
    # The test can fail: without the reset, an episode starts from the state its slot's last one left.
    unreset = toy_rows(NoReset(model, None), 1)
    assert rows[1]["return"].iloc[0] == unreset["return"].iloc[0]  # the first starts from zero either way
    assert (rows[1]["return"] != unreset["return"]).sum() >= len(rows[1]) - 1
    # Through the Evaluator on Hopper itself, too.
    hopper = {n: Evaluator(run, eval_envs=n)(512, greedy_policy(model, None, run)) for n in (1, 3)}
    pd.testing.assert_frame_equal(hopper[1], hopper[3])


@pytest.mark.slow
def test_recurrent_state_is_zeroed_at_each_episode_start(trained):
    """By hand, one environment (each episode in the slot its predecessor left): V(s0) is the
    critic's LSTM from a zero state, and the episode is SB3's own `predict` from a fresh state,
    carried step to step, with `episode_start` set at the reset."""
    run, model = trained
    rows = Evaluator(run, eval_envs=1)(512, greedy_policy(model, None, run))
    assert len(rows) > 1
    policy = model.policy
    from drlbench.protocol.envs import make_env

    env = make_env(run["environment"])
    lstm = policy.lstm_critic
    for row in rows.to_dict("records"):
        obs, _ = env.reset(seed=row["episode_seed"])
        assert row["episode_seed"] == episode_seed(run["seed"], 512, row["episode"])
        with torch.no_grad():
            x = torch.as_tensor(obs[None], dtype=torch.float32)
            zeros = torch.zeros(lstm.num_layers, 1, lstm.hidden_size)
            latent, _ = lstm(x[None], (zeros, zeros))
            value = policy.value_net(policy.mlp_extractor.forward_critic(latent[0])).item()
        assert row["value_estimate"] == value
        state, start, total, done, length = None, np.ones(1, dtype=bool), 0.0, False, 0
        while not done:
            action, state = policy.predict(obs[None], state, start, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action[0])
            start, total, done, length = np.zeros(1, dtype=bool), total + reward, terminated or truncated, length + 1
        assert (row["length"], row["return"]) == (length, pytest.approx(total, rel=1e-12))  # the sums' order alone differs
    env.close()


@pytest.mark.slow
def test_recurrent_snapshots_reevaluate_to_the_rows_training_wrote(default_config, tmp_path):
    """Training evaluates with protocol.eval_envs environments, reevaluation with one: the same rows."""
    from drlbench.jobs import snapshots, train
    from drlbench.plan import runs

    run = recurrent_run(copy.deepcopy(default_config), normalize=True)
    spec = runs.run_spec(runs.run_key(run), run, runs.Schedule.of([(128, 256)]))
    out = {name: tmp_path / "run" / file for name, file in runs.OUTPUTS.items()}
    train.train(spec, out, eval_envs=4, keep_snapshots="all", checkpoint_dir=tmp_path / "checkpoints")
    written = pd.read_parquet(out["evaluation"]).drop(columns="run")
    pd.testing.assert_frame_equal(snapshots.reevaluate(run, out["snapshots"]), written)


def tiny_study(tmp_path, **entry):
    overlay = {
        "algorithms": {
            "recurrent_ppo": {"hyperparameters": {"n_steps": 64, "batch_size": 64, "n_epochs": 2, "policy_kwargs": {"lstm_hidden_size": 16}}} | entry
        },
        "studies": {
            "recurrent": {
                "title": "RecurrentPPO",
                "environments": ["gym/hopper"],
                "algorithms": ["recurrent_ppo", "a2c"],
                "variants": ["default"],
                "seeds": 2,
                "epochs": 2,
            }
        },
        "select_studies": ["recurrent"],
    }
    (tmp_path / "recurrent.yaml").write_text(yaml.safe_dump(overlay))
    return tmp_path / "recurrent.yaml"


@pytest.mark.slow
def test_a_bad_policy_fails_before_any_job(tmp_path):
    result = snakemake(tmp_path, "--cores", "1", overlay=tiny_study(tmp_path, policy="MlpPolicy"), check=False)
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "config key 'algorithms.recurrent_ppo.policy': 'MlpPolicy' (the default) is not a policy sb3_contrib.RecurrentPPO takes" in output
    assert "it takes: MlpLstmPolicy, CnnLstmPolicy, MultiInputLstmPolicy" in output
    assert not (tmp_path / "results" / "runs").exists()


@pytest.mark.slow
def test_recurrent_ppo_runs_through_a_tiny_study(tmp_path):
    from drlbench.plan import runs
    from drlbench.plan.config import load_config

    overlay = tiny_study(tmp_path)
    snakemake(tmp_path, "--cores", "2", overlay=overlay)
    plan = plan_of(load_config(ROOT / "config.yaml", TEST_CONFIG, overlay))
    keys = [key for label, key in plan.labels.items() if label.algo == "recurrent_ppo"]
    assert len(keys) == 2 and all("/RecurrentPPO-" in key for key in keys)
    assert all((tmp_path / runs.run_outputs(key)["manifest"]).exists() for key in keys)
    seeds = pd.read_parquet(tmp_path / "results" / "recurrent" / "seeds.parquet")
    mine = seeds[seeds["algo"] == "recurrent_ppo"]
    assert len(mine) and mine["entropy"].notna().all() and np.isfinite(mine["value_estimate"]).all()
    html = (tmp_path / "results" / "report" / "report.html").read_text()
    assert "carries its own state from step to step, zeroed at every episode start" in html  # the method's policy types
