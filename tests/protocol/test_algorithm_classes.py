"""An algorithm by configuration alone: a class named by its module path, imported (never
evaluated), accepted only as a BaseAlgorithm of its policy type; what each policy type gives
(TQC's kept quantiles, CrossQ's critics in evaluation mode), and the errors that name the key."""

import copy
import subprocess
import sys

import numpy as np
import pytest
import torch
from helpers import ROOT, USER_PACKAGE, identity, user_entry, write_user_package

from drlbench.plan import software
from drlbench.plan.config import ConfigError, check_config, resolve_algorithm
from drlbench.plan.registry import CLASS_POLICY_TYPES, POLICY_TYPES
from drlbench.protocol import algorithm_classes
from drlbench.protocol.algorithm_classes import AlgorithmClassError, algorithm_class, check_algorithms, entry_errors
from drlbench.protocol.evaluation import Evaluator
from drlbench.protocol.models import build_model, make_training_env
from drlbench.protocol.policies import greedy_policy


def config_error(config):
    with pytest.raises(ConfigError) as raised:
        check_config(config)
    return str(raised.value)


def test_a_class_path_is_checked_at_parse_time_without_importing_it(config):
    config["algorithms"]["a2c"]["class"] = "os.system('true')"
    assert "algorithms.a2c.class" in config_error(config) and "does not match" in config_error(config)
    config["algorithms"]["a2c"]["class"] = "no_such_package.Agent"
    message = config_error(config)
    assert "config key 'algorithms.a2c.class'" in message and "no module 'no_such_package' is installed" in message
    config["algorithms"]["a2c"]["class"] = "stable_baselines3.DQN"  # outside the table: its policy type must be stated
    message = config_error(config)
    assert "config key 'algorithms.a2c.class'" in message and "state its policy_type" in message and all(name in message for name in POLICY_TYPES)
    config["algorithms"]["a2c"]["class"] = "stable_baselines3.A2C"
    config["algorithms"]["a2c"]["policy_type"] = "sac"  # a table class's type is its own
    assert "'sac', but stable_baselines3.A2C is of policy type 'on_policy'" in config_error(config)
    config["algorithms"]["a2c"]["policy_type"] = "gaussian"
    assert "config key 'algorithms.a2c.policy_type': unknown 'gaussian'" in config_error(config)


def test_planning_a_contender_imports_no_torch():
    """The dry run stays light: the parse-time check finds a class's package without importing it."""
    code = (
        "import sys; from drlbench.plan.config import load_config, check_config; from drlbench.plan.studies import plan_of; "
        "c = load_config('config.yaml'); c['studies']['general']['algorithms'] += ['tqc', 'crossq']; check_config(c); "
        "keys = plan_of(c).specs; print(sum('/TQC-' in k for k in keys), sorted(m for m in ('torch', 'stable_baselines3', 'sb3_contrib') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split(maxsplit=1) == ["6", "[]\n"]  # 3 environments x 2 seeds


def test_every_shipped_entry_passes_the_full_check(default_config, thesis_config):
    for config in (default_config, thesis_config):
        check_algorithms({(a, v): resolve_algorithm(config, a, v) for a in config["algorithms"] for v in config["variants"]})


def test_the_full_check_names_each_bad_entry(config):
    tqc = resolve_algorithm(config, "tqc", "default")
    bad = copy.deepcopy(tqc) | {"hyperparameters": tqc["hyperparameters"] | {"n_quantile": 25}}
    (message,) = entry_errors("algorithms.tqc", bad)
    assert "config key 'algorithms.tqc.hyperparameters.n_quantile'" in message
    assert "top_quantiles_to_drop_per_net" in message and "learning_starts" in message  # the constructor's arguments
    missing = tqc | {"class": "sb3_contrib.no_such_module.TQC", "policy_type": "tqc"}
    (message,) = entry_errors("algorithms.tqc", missing, "big")
    assert "config key 'algorithms.tqc.class' (variant big)" in message and "'sb3_contrib.no_such_module'" in message
    absent = tqc | {"class": "sb3_contrib.NoSuchAgent", "policy_type": "tqc"}
    assert "module 'sb3_contrib' has no 'NoSuchAgent'" in next(entry_errors("algorithms.tqc", absent))
    not_an_algorithm = tqc | {"class": "collections.OrderedDict", "policy_type": "sac"}
    assert "is not a subclass of stable_baselines3's BaseAlgorithm" in next(entry_errors("algorithms.x", not_an_algorithm))
    wrong_type = tqc | {"class": "stable_baselines3.DQN", "policy_type": "on_policy", "hyperparameters": {}}
    assert "derive from stable_baselines3.common.on_policy_algorithm.OnPolicyAlgorithm" in next(entry_errors("algorithms.x", wrong_type))
    with pytest.raises(AlgorithmClassError, match="algorithms.tqc.hyperparameters.n_quantile"):
        check_algorithms({("tqc", "default"): bad})


def test_every_table_class_is_of_its_types_base():
    for name, type_name in CLASS_POLICY_TYPES.items():
        assert issubclass(algorithm_class(name), algorithm_classes._import(POLICY_TYPES[type_name].base)), name


def test_a_job_names_a_missing_package_or_another_version(config):
    algorithm = resolve_algorithm(config, "sac", "default") | {"package": {"name": "no-such-distribution", "version": "1.0"}}
    with pytest.raises(AlgorithmClassError, match="package 'no-such-distribution' is not installed on this machine"):
        algorithm_classes.check_installed_package(algorithm)
    algorithm["package"] = {"name": "stable-baselines3", "version": "0.0.1"}
    with pytest.raises(AlgorithmClassError, match="names stable-baselines3 0.0.1, but this machine has"):
        algorithm_classes.check_installed_package(algorithm)


def _model(config, algo, **hyper):
    config["protocol"]["eval_steps"] = 200
    run = identity(config, "gym/hopper", algo)
    run["algorithm"]["hyperparameters"].update(hyper)
    return run, build_model(run, make_training_env(run))


def greedy_values(config, algo, rows):
    """The greedy view's value estimates at random states, and the critic's own output at the
    greedy actions (after the view set evaluation mode: CrossQ's batch renormalization is frozen)."""
    run, model = _model(config, algo)
    obs = np.random.default_rng(0).normal(size=(rows, 11)).astype(np.float32)
    values = greedy_policy(model, None, run).value(obs)
    assert not model.policy.critic.training
    with torch.no_grad():
        x = torch.as_tensor(obs)
        mean, _, _ = model.policy.actor.get_action_dist_params(x)
        return values, model.policy.critic(x, torch.tanh(mean))


def test_tqc_value_is_the_mean_of_the_kept_quantiles(config):
    values, critic = greedy_values(config, "tqc", rows=6)
    quantiles = critic.numpy()  # (6, 2 critics, 25 quantiles)
    assert quantiles.shape == (6, 2, 25)
    pooled = np.sort(quantiles.reshape(6, 50), axis=1)
    by_hand = pooled[:, : 50 - 2 * 2].mean(axis=1)
    assert np.allclose(values, by_hand, rtol=1e-6, atol=1e-7)
    assert not np.allclose(values, pooled.mean(axis=1))  # dropping the top quantiles is not a no-op


def test_crossq_evaluation_leaves_the_model_unchanged(config):
    run, model = _model(config, "crossq", learning_starts=50, buffer_size=1000)
    model.learn(200)  # batch renormalization has running statistics of its own now
    model.policy.set_training_mode(True)  # as during an update: the mode an evaluation must not leave behind
    before = copy.deepcopy(model.policy.state_dict())
    modes = {name: module.training for name, module in model.policy.named_modules()}
    training = model.policy.training
    Evaluator(run, eval_envs=2)(200, greedy_policy(model, None, run))
    model.policy.set_training_mode(training)  # as drlbench.jobs.callback.EvaluationCallback.evaluate does
    after = model.policy.state_dict()
    assert before.keys() == after.keys() and all(torch.equal(before[k], after[k]) for k in before)
    assert {name: module.training for name, module in model.policy.named_modules()} == modes
    # The test can fail: a forward pass in training mode moves the running statistics.
    with torch.no_grad():
        model.policy.critic(torch.zeros(8, 11), torch.zeros(8, 3))
    assert not all(torch.equal(before[k], model.policy.state_dict()[k]) for k in before)


def test_crossq_value_is_the_smaller_critic_in_evaluation_mode(config):
    values, critics = greedy_values(config, "crossq", rows=5)
    q = torch.cat(critics, dim=1).numpy()
    assert np.allclose(values, q.min(axis=1))


@pytest.fixture
def user_package(tmp_path, monkeypatch):
    write_user_package(tmp_path / "site")
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    software._distributions.cache_clear()
    yield tmp_path / "site"
    software._distributions.cache_clear()
    algorithm_class.cache_clear()
    sys.modules.pop("myagents", None)


def test_a_users_class_runs_and_its_version_is_part_of_the_identity(config, user_package):
    config["algorithms"]["mine"] = user_entry()
    check_config(config)
    run = identity(config, "gym/hopper", "mine")
    assert run["algorithm"]["package"] == {"name": "myagents", "version": "0.1.0"}
    check_algorithms({("mine", "default"): run["algorithm"]})
    model = build_model(run, make_training_env(run))
    assert type(model).__name__ == "MyAgent" and model.extra_exploration == 0.1
    config["protocol"]["eval_steps"] = 200
    rows = Evaluator(identity(config, "gym/hopper", "mine"), eval_envs=1)(0, greedy_policy(model, None, run))
    assert rows["entropy"].notna().all() and np.isfinite(rows["value_estimate"]).all()


def test_a_users_class_needs_an_installed_distribution(config, tmp_path, monkeypatch):
    (tmp_path / "loose" / "myagents").mkdir(parents=True)
    (tmp_path / "loose" / "myagents" / "__init__.py").write_text(USER_PACKAGE)
    monkeypatch.syspath_prepend(str(tmp_path / "loose"))
    software._distributions.cache_clear()
    config["algorithms"]["mine"] = user_entry()
    message = config_error(config)
    software._distributions.cache_clear()
    assert "config key 'algorithms.mine.class'" in message and "no installed distribution provides package 'myagents'" in message
