"""A bad config fails before any work, with a message naming the key and the allowed values."""

import pytest

from drlbench.config import ConfigError, check_config, load_config, run_spec, runs_of
from conftest import ROOT


def expect_error(config, *fragments):
    with pytest.raises(ConfigError) as raised:
        check_config(config)
    for fragment in fragments:
        assert fragment in str(raised.value)


def test_shipped_configs_are_valid(default_config):
    check_config(default_config)
    check_config(load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml"))


def test_unknown_algorithm(config):
    config["studies"]["general"]["algorithms"].append("dqn")
    expect_error(config, "studies.general.algorithms[7]", "'dqn'", "'a2c'", "'sac'")


def test_unknown_library_and_task(config):
    config["studies"]["general"]["environments"] = ["mujoco/hopper", "gym/swimmer"]
    expect_error(config, "studies.general.environments[0]", "unknown library", "studies.general.environments[1]", "'gym/walker'")


def test_unknown_variant(config):
    config["studies"]["general"]["variants"] = ["huge"]
    expect_error(config, "studies.general.variants[0]", "'huge'", "'normalized'")


@pytest.mark.parametrize("key, value", [("epoch_steps", 0), ("eval_steps", -5), ("eval_envs", 0)])
def test_non_positive_step_counts(config, key, value):
    config["protocol"][key] = value
    expect_error(config, f"config key 'protocol.{key}'", f"{value} is less than the minimum of 1")


def test_non_positive_epochs_and_seeds(config):
    config["studies"]["general"]["epochs"] = 0
    expect_error(config, "studies.general.epochs")


def test_missing_key(config):
    del config["protocol"]["eval_steps"]
    expect_error(config, "config key 'protocol'", "'eval_steps' is a required property")


def test_misspelled_key(config):
    config["protocol"]["epoch_step"] = 10
    expect_error(config, "config key 'protocol'", "'epoch_step' was unexpected")


def test_class_outside_the_allowed_modules(config):
    config["algorithms"]["a2c"]["class"] = "os.system"
    expect_error(config, "algorithms.a2c.class", "does not match")
    config["algorithms"]["a2c"]["class"] = "stable_baselines3.DQN"
    expect_error(config, "algorithms.a2c.class", "'stable_baselines3.DQN'", "'sb3_contrib.TRPO'")


def test_bad_enumerations(config):
    config["algorithms"]["sac"]["hyperparameters"]["policy_kwargs"]["activation_fn"] = "__import__('os')"
    config["environments"]["dmc/cheetah"]["wrappers"] = ["normalize_everything"]
    expect_error(config, "algorithms.sac.hyperparameters.policy_kwargs.activation_fn", "'relu'", "environments.dmc/cheetah.wrappers[0]")


def test_epoch_not_a_multiple_of_the_rollout(config):
    config["protocol"]["epoch_steps"] = 3000
    expect_error(config, "protocol.epoch_steps", "trpo (default)'s rollout of 512 steps")


def test_runs_and_specs(default_config):
    runs = runs_of(default_config)
    assert len(runs) == 3 * 7 * 3
    assert runs[0].path == "general/gym/hopper/a2c/default/0"
    spec = run_spec(default_config, runs_of(default_config)[-1])
    scaled = default_config["scaling"]["algorithms"]["sac"]["hyperparameters"]["learning_starts"]
    assert spec["algorithm"]["hyperparameters"]["learning_starts"] == scaled != 10000  # scaling wins over the registry
    assert spec["algorithm"]["hyperparameters"]["tau"] == 0.01  # from the registry
