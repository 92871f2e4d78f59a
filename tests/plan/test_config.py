"""A bad config fails before any work, with a message naming the key and the allowed values; the
schema's defaults are filled when a config is loaded or checked."""

import copy
import os
import shutil
import subprocess
import sys

import pytest
import yaml
from helpers import ROOT

from drlbench.plan.config import (
    METRICS,
    SCHEMA_PATH,
    ConfigError,
    RepositoryError,
    check_config,
    check_repository,
    fill_defaults,
    load_config,
    resolve_algorithm,
    with_defaults,
)
from drlbench.plan.studies import plan_of


def expect_error(config, *fragments):
    with pytest.raises(ConfigError) as raised:
        check_config(config)
    for fragment in fragments:
        assert fragment in str(raised.value)


def test_shipped_configs_are_valid(default_config, thesis_config):
    check_config(default_config)
    check_config(thesis_config)


def test_unknown_algorithm(config):
    config["studies"]["general"]["algorithms"].append("dqn")
    expect_error(config, "studies.general.algorithms[7]", "'dqn'", "'a2c'", "'sac'")


def test_the_published_study_must_be_a_study(config):
    config["statistics"]["published_study"] = "genral"
    expect_error(config, "statistics.published_study", "'genral'", "'general'")


def test_unknown_library_and_task(config):
    config["studies"]["general"]["environments"] = ["mujoco/hopper", "gym/swimmer"]
    expect_error(config, "studies.general.environments[0]", "unknown library", "studies.general.environments[1]", "'gym/walker'")


def test_unknown_variant(config):
    config["studies"]["general"]["variants"] = ["huge"]
    expect_error(config, "studies.general.variants[0]", "'huge'", "'normalized'")


def test_bad_per_environment_variants(config):
    config["studies"]["general"]["variants_for"]["gym/hoper"] = {"a2c": ["normalized"]}
    config["studies"]["general"]["variants_for"]["gym/hopper"] = {"a3c": ["normalized"], "trpo": ["normalised"]}
    expect_error(
        config,
        "studies.general.variants_for.gym/hoper",
        "studies.general.variants_for.gym/hopper.a3c",
        "studies.general.variants_for.gym/hopper.trpo[0]",
        "'normalised'",
        "'normalized'",
    )


def test_bad_figure_spec(config):
    config["studies"]["normalization"]["figures"]["groups"]["ppo"] = ["ppo3"]
    expect_error(config, "studies.normalization.figures.groups.ppo[0]", "'ppo3'", "'ppo1'")
    config["studies"]["network"]["figures"]["metrics"] = ["reward"]
    expect_error(config, "studies.network.figures.metrics[0]", "'reward' is not allowed", "'discounted_return'")


@pytest.mark.parametrize("key, value", [("epoch_steps", 0), ("eval_steps", -5), ("eval_envs", 0)])
def test_non_positive_step_counts(config, key, value):
    config["protocol"][key] = value
    expect_error(config, f"config key 'protocol.{key}'", f"{value} is less than the minimum of 1")


def test_non_positive_epochs_and_seeds(config):
    config["studies"]["general"]["epochs"] = 0
    expect_error(config, "studies.general.epochs")


def test_bad_snapshot_retention(config):
    config["protocol"]["snapshots"] = "some"
    expect_error(config, "protocol.snapshots")
    config["protocol"]["snapshots"] = {"every": 0}
    expect_error(config, "protocol.snapshots")


def test_partial_flag_spelled_as_snakemake_reads_it(config):
    config["partial"] = "true"  # what `--config partial=true` gives: Snakemake parses only True/False
    expect_error(config, "config key 'partial'", "partial=True")


def test_selecting_studies(config):
    from drlbench.plan.config import selected_studies

    assert list(selected_studies(config)) == ["general", "normalization", "network", "port", "contenders"]
    config["select_studies"] = ["network"]
    assert list(selected_studies(config)) == ["network"]
    config["select_studies"] = ["networks"]
    expect_error(config, "select_studies[0]", "'networks'", "'normalization'")


def test_missing_key(config):
    del config["protocol"]["eval_steps"]
    expect_error(config, "config key 'protocol'", "'eval_steps' is a required property")


def test_misspelled_key(config):
    config["protocol"]["epoch_step"] = 10
    expect_error(config, "config key 'protocol'", "'epoch_step' was unexpected")


def test_class_that_is_not_a_module_path(config):
    config["algorithms"]["a2c"]["class"] = "__import__('os').system"
    expect_error(config, "algorithms.a2c.class", "does not match")  # more: tests/protocol/test_algorithm_classes.py


def test_bad_enumerations(config):
    config["algorithms"]["sac"]["hyperparameters"]["policy_kwargs"]["activation_fn"] = "__import__('os')"
    config["environments"]["dmc/cheetah"]["wrappers"] = ["normalize_everything"]
    expect_error(config, "algorithms.sac.hyperparameters.policy_kwargs.activation_fn", "'relu'", "environments.dmc/cheetah.wrappers[0]")


def test_epoch_not_a_multiple_of_the_rollout(config):
    config["protocol"]["epoch_steps"] = 3000
    expect_error(config, "protocol.epoch_steps", "trpo (normalized)'s rollout of 256 steps")
    config["protocol"]["epoch_steps"] = 1024
    config["studies"]["normalization"]["epoch_steps"] = 64  # ppo2's 16 x 8 = 128 does not divide it
    expect_error(config, "studies.normalization.epoch_steps", "64 (study normalization)", "ppo2 (normalized)'s rollout of 128")


def test_scaling_and_variants_merge_in_order(config):
    sac = resolve_algorithm(config, "sac", "default")
    assert sac["hyperparameters"]["learning_starts"] == config["scaling"]["algorithms"]["sac"]["hyperparameters"]["learning_starts"] != 10000
    assert sac["hyperparameters"]["tau"] == 0.01  # from the registry
    big = resolve_algorithm(config, "sac", "big")
    assert big == sac  # the miniature's BigNet is its general study's (64, 64): one run
    assert resolve_algorithm(config, "sac", "small")["hyperparameters"]["policy_kwargs"]["net_arch"] == {"pi": [32, 32], "qf": [32, 32]}
    config["scaling"]["enabled"] = False
    assert resolve_algorithm(config, "sac", "big")["hyperparameters"]["policy_kwargs"]["net_arch"] == {"pi": [400, 300], "qf": [400, 300]}


def test_bad_stable_baselines_2_settings_name_their_key(config):
    config["algorithms"]["a2c"]["time_limits"] = "truncate"
    config["algorithms"]["ppo1"]["hyperparameters"]["policy_kwargs"]["optimizer_class"] = "sgd"
    expect_error(
        config,
        "algorithms.a2c.time_limits",
        "'truncate'",
        "'terminal'",
        "'bootstrap'",
        "algorithms.ppo1.hyperparameters.policy_kwargs.optimizer_class",
        "'rmsprop_tf_like'",
    )


def test_an_algorithms_own_variant_must_be_a_named_variant(config):
    config["algorithms"]["td3"]["variants"]["sb2"] = {"time_limits": "terminal"}
    config["studies"]["port"]["contrast"] = ["default", "native"]
    expect_error(config, "algorithms.td3.variants.sb2", "'sb3'", "studies.port.contrast[1]", "'native'")


def test_a_class_in_any_override_is_checked(config):
    config["algorithms"]["sac"]["variants"]["sb3"]["class"] = "drlbench.protocol.sb2.SAC3"
    config["scaling"]["algorithms"]["sac"]["class"] = "stable_baselines3.SAC2"
    expect_error(
        config,
        "algorithms.sac.variants.sb3.class",
        "'drlbench.protocol.sb2.SAC3'",
        "scaling.algorithms.sac.class",
        "'stable_baselines3.SAC2'",
        "'drlbench.protocol.sb2.SAC'",
    )


def test_an_algorithms_own_variant_is_merged_last_and_leaves_no_trace(config):
    native = resolve_algorithm(config, "ppo1", "sb3")
    assert native["class"] == "stable_baselines3.PPO" and native["time_limits"] == "bootstrap"
    assert native["hyperparameters"]["batch_size"] == 32 and native["hyperparameters"]["n_epochs"] == 10
    faithful = resolve_algorithm(config, "ppo1", "default")
    assert faithful["class"] == "drlbench.protocol.sb2.PPO1" and "variants" not in faithful
    config["algorithms"]["ppo1"]["variants"]["sb3"]["hyperparameters"]["batch_size"] = 16
    assert resolve_algorithm(config, "ppo1", "default") == faithful  # the default run's identity is untouched


def test_a_study_names_two_variants_to_contrast_or_none(config):
    config["studies"]["port"]["contrast"] = ["default"]
    expect_error(config, "config key 'studies.port.contrast'", "name two of the study's variants (first - second), or none")
    config["studies"]["port"]["contrast"] = []
    check_config(config)


def test_loading_fills_the_schemas_defaults_and_keeps_what_is_written(default_config):
    port, general = default_config["studies"]["port"], default_config["studies"]["general"]
    assert port["variants_for"] == {} and port["contenders"] == [] and default_config["studies"]["network"]["note"] == ""
    assert general["variants_for"]["dmc/ant"] == {algo: ["normalized"] for algo in ("a2c", "trpo", "ppo1", "ppo2")}  # as written
    assert general["figures"] == {"one_per_metric": True, "metrics": list(METRICS)}  # one_per_metric as written, metrics filled
    assert default_config["studies"]["normalization"]["figures"]["one_per_metric"] is False
    assert default_config["studies"]["contenders"]["figures"] == {"metrics": list(METRICS), "one_per_metric": True}
    hopper = default_config["environments"]["gym/hopper"]
    assert (hopper["id"], hopper["kwargs"], hopper["wrappers"]) == ("Hopper-v4", {}, [])
    assert default_config["environments"]["gym/ant"]["kwargs"] == {"use_contact_forces": False}
    assert default_config["algorithms"]["tqc"]["variants"] == {} and default_config["partial"] is False
    assert "select_studies" not in default_config and "epoch_steps" not in general and "groups" not in general["figures"]


def test_the_metrics_default_is_every_metric():
    schema = yaml.safe_load(SCHEMA_PATH.read_text())
    study = schema["properties"]["studies"]["additionalProperties"]["properties"]
    assert tuple(study["figures"]["properties"]["metrics"]["default"]) == METRICS


def test_a_study_without_a_title_is_titled_by_its_name(tmp_path):
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text("studies: {mine: {environments: [gym/hopper], algorithms: [sac], variants: [default], seeds: 1, epochs: 1}}\n")
    config = load_config(ROOT / "config.yaml", overlay)
    assert config["studies"]["mine"]["title"] == "mine" and config["studies"]["general"]["title"] == "General benchmark (Section 4.1)"


def test_an_overlay_read_alone_is_as_written():
    """Its defaults, merged over a config, would replace what that config sets (the contenders study's contenders)."""
    overlay = load_config(ROOT / "config" / "thesis.yaml")
    assert "contenders" not in overlay["studies"]["contenders"] and "title" not in overlay["studies"]["general"]
    assert load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")["studies"]["contenders"]["contenders"] == ["tqc", "crossq"]


def test_checking_fills_what_was_added_after_loading(config):
    config["studies"]["mine"] = {"environments": ["gym/hopper"], "algorithms": ["sac"], "variants": ["default"], "seeds": 1, "epochs": 1}
    config["environments"]["gym/swimmer"] = {"id": "Swimmer-v5", "fixed_horizon": False}
    check_config(config)
    assert config["studies"]["mine"]["variants_for"] == {} and config["studies"]["mine"]["title"] == "mine"
    assert config["environments"]["gym/swimmer"]["wrappers"] == [] and config["environments"]["gym/swimmer"]["kwargs"] == {}


def test_filling_is_idempotent_and_changes_no_run(default_config, thesis_config):
    for filled in (default_config, thesis_config):
        assert fill_defaults(copy.deepcopy(filled)) == filled
    unfilled = yaml.safe_load((ROOT / "config.yaml").read_text())
    plan = plan_of(default_config)
    assert plan.specs and plan.labels == plan_of(with_defaults(unfilled)).labels


def test_a_rules_params_filled_by_its_script_are_the_filled_config(default_config):
    """The rules' params hold sections of the config as written (workflow/rules/common.smk's
    config_read_by); their scripts fill them (with_defaults) and read what the Snakefile reads."""
    written = yaml.safe_load((ROOT / "config.yaml").read_text())
    sections = ("statistics", "studies", "environments", "algorithms", "variants", "scaling")
    assert written["studies"]["port"].keys() < default_config["studies"]["port"].keys()  # something was filled
    filled = with_defaults({section: written[section] for section in sections})
    assert {section: filled[section] for section in sections} == {section: default_config[section] for section in sections}
    assert "variants_for" not in written["studies"]["port"]  # with_defaults filled a copy


def test_the_package_away_from_its_repository_says_how_to_install_it(tmp_path):
    """A copy of the package outside the repository (as a wheel or `pip install .` would leave it)
    stops at its first import, naming the missing schema and the install in place."""
    shutil.copytree(ROOT / "workflow" / "drlbench", tmp_path / "site" / "drlbench", ignore=shutil.ignore_patterns("__pycache__"))
    env = os.environ | {"PYTHONPATH": str(tmp_path / "site")}
    done = subprocess.run([sys.executable, "-c", "import drlbench.plan.config"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode != 0
    assert "RepositoryError" in done.stderr and str(tmp_path / "site" / "schemas" / "config.schema.yaml") in done.stderr, done.stderr
    assert "`pip install -e .` in the repository's root" in done.stderr and str(tmp_path / "site" / "drlbench") in done.stderr
    assert str(ROOT) not in done.stderr  # it did not import the repository's own package


def test_the_repository_check_names_what_is_missing(tmp_path):
    check_repository([SCHEMA_PATH, ROOT / "workflow" / "resources"])  # here, in place: nothing missing
    with pytest.raises(RepositoryError, match="missing.yaml is not there"):
        check_repository([SCHEMA_PATH, tmp_path / "missing.yaml"])
