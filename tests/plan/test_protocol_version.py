"""The protocol version (drlbench.plan.runs.PROTOCOL_VERSION): version 1, the rows made before
versions existed, keeps every run key; a later one enters every identity and so every key; the
manifest records it; the aggregate puts no two versions in one table."""

import json
from pathlib import Path

import golden  # workflow/golden.py (pyproject.toml's pythonpath)
import pandas as pd
import pytest
from helpers import ROOT, identity

from drlbench.analysis.aggregation import aggregate_study
from drlbench.jobs import train as train_job
from drlbench.plan import runs
from drlbench.plan.config import deep_merge
from drlbench.plan.studies import plan_of
from drlbench.store import outputs

#: The embedded default as it was when versions were introduced (commit 0fb5d48): the values
#: of config.yaml that entered those runs' identities, since changed to make the default faster.
BEFORE = {
    "protocol": {"epoch_steps": 1024},
    "studies": {
        "general": {"epochs": 5},
        "normalization": {"algorithms": ["a2c", "trpo", "ppo1", "ppo2"], "epoch_steps": 512, "epochs": 18},
    },
    "scaling": {
        "algorithms": {
            "trpo": {"hyperparameters": {"n_steps": 512}},
            "ppo1": {"hyperparameters": {"n_steps": 512}},
            "ppo2": {"hyperparameters": {"n_steps": 64}},
            "td3": {"hyperparameters": {"learning_starts": 256, "train_freq": 1024, "gradient_steps": 1024}},
            "sac": {"hyperparameters": {"learning_starts": 312}},
        }
    },
}

#: Keys of that default's labels as they were before versions existed (and as the runs
#: finished then are named): (environment, algo, variant, seed, study) -> key.
KNOWN_KEYS = {
    ("gym/hopper", "sac", "default", 0, "general"): "Hopper-v4/SAC-7e828d5346/0",
    ("gym/hopper", "a2c", "default", 1, "general"): "Hopper-v4/A2C-05dc7e1bbb/1",  # 'linear': total_steps in it
    ("gym/hopper", "ppo1", "normalized", 0, "normalization"): "Hopper-v4/PPO1-34c5ff0809/0",
    ("dmc/cheetah", "trpo", "default", 0, "general"): "dm_control-cheetah-run-v0/TRPO-1c64067a3f/0",
    ("pybullet/hopper", "ddpg", "default", 1, "general"): "HopperBulletEnv-v0/DDPG-09a71e1a29/1",
}


def test_the_version_is_1():
    """Moving it means new golden rows (tests/test_golden.py) and new keys for every run: this
    test names the keys of version 1, so it moves with it on purpose."""
    assert runs.PROTOCOL_VERSION == 1


@pytest.mark.parametrize("label", list(KNOWN_KEYS))
def test_version_1_keeps_the_keys(config, label):
    environment, algo, variant, seed, study = label
    run = identity(deep_merge(config, BEFORE), environment, algo, variant, seed=seed, study=study)
    assert "protocol_version" not in run
    assert runs.run_key(run) == KNOWN_KEYS[label]


def test_a_spelled_out_version_1_is_no_version(config):
    run = identity(config, "gym/hopper", "sac")
    assert runs.digest(run | {"protocol_version": 1}) == runs.digest(run)
    assert runs.with_protocol_version(run | {"protocol_version": 1}) == run


def test_version_2_changes_every_key(config, monkeypatch):
    before = plan_of(config)
    monkeypatch.setattr(runs, "PROTOCOL_VERSION", 2)
    run = identity(deep_merge(config, BEFORE), "gym/hopper", "sac")
    assert run["protocol_version"] == 2
    assert runs.run_key(run) != KNOWN_KEYS[("gym/hopper", "sac", "default", 0, "general")]
    run = identity(config, "gym/hopper", "sac")
    after = plan_of(config)
    assert len(after.specs) == len(before.specs) and not set(after.specs) & set(before.specs)
    assert all(spec["identity"]["protocol_version"] == 2 for spec in after.specs.values())
    assert runs.digest(runs.with_protocol_version(run, 3)) not in {runs.digest(run), runs.digest(runs.with_protocol_version(run, 1))}


def test_a_manifest_without_a_version_is_version_1():
    manifest = json.loads((ROOT / "tests" / "data" / "before_layers" / "manifest.json").read_text())
    assert "protocol_version" not in manifest
    assert runs.protocol_version_of(manifest) == 1
    assert runs.protocol_version_of({"protocol_version": 2}) == 2


def test_the_manifest_records_the_version_and_training_refuses_another(tmp_path, monkeypatch):
    spec = golden.spec_of(golden.BY_NAME["ppo2-gym"])
    out = {name: tmp_path / "run" / file for name, file in runs.OUTPUTS.items()}
    train_job.train(spec, out, eval_envs=1, keep_snapshots="final", checkpoint_dir=tmp_path / "checkpoint")
    assert outputs.read_manifest(out["manifest"])["protocol_version"] == runs.PROTOCOL_VERSION == 1
    monkeypatch.setattr(runs, "PROTOCOL_VERSION", 2)
    with pytest.raises(ValueError, match=f"run {spec['key']} was planned for protocol version 1, and this code is version 2"):
        train_job.train(spec, out, eval_envs=1, keep_snapshots="final", checkpoint_dir=tmp_path / "checkpoint")


EPOCH = 100


def write_run(key, version):
    """A run's evaluation and timing tables at epochs 0 and 1, and its manifest (version None:
    one written before versions existed, without the field)."""
    rows = pd.DataFrame(
        {"timesteps": [0, EPOCH], "episode": 0, "episode_seed": 0, "return": 1.0, "discounted_return": 1.0, "length": 5, "value_estimate": 0.5}
    ).assign(entropy=pd.array([None, None], dtype="Float64"))
    paths = runs.run_outputs(key)
    outputs.write_table(outputs.with_run_columns(rows, {"key": key}), paths["evaluation"])
    timing = pd.DataFrame({"timesteps": [0, EPOCH], "train_wall_s": 1.0, "train_cpu_s": 1.0, "eval_wall_s": 1.0, "eval_cpu_s": 1.0, "episodes": 1})
    outputs.write_table(outputs.with_run_columns(timing, {"key": key}), paths["training"])
    manifest = {"key": key} | ({} if version is None else {"protocol_version": version})
    outputs.write_manifest(manifest, Path(paths["manifest"]))
    return paths["evaluation"], paths["manifest"]


def study(versions, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    keys = [f"Hopper-v4/TD3-0123456789/{seed}" for seed in range(len(versions))]
    files = [write_run(key, version) for key, version in zip(keys, versions)]
    index = [dict(study="s", library="gym", task="hopper", algo="td3", variant="default", seed=seed, run=key) for seed, key in enumerate(keys)]
    return index, [evaluation for evaluation, _ in files], [manifest for _, manifest in files]


def test_the_aggregate_refuses_two_versions_naming_both(tmp_path, monkeypatch):
    index, evaluation, manifests = study([None, 1, 2, 2], tmp_path, monkeypatch)
    for given in (manifests, None):  # the rule's input, or the manifests beside the evaluation files
        with pytest.raises(ValueError) as error:
            aggregate_study(index, evaluation, EPOCH, 1, manifests=given)
        message = str(error.value)
        assert "the runs are of 2 protocol versions (1, 2)" in message
        assert "version 1: 2 runs: Hopper-v4/TD3-0123456789/0, Hopper-v4/TD3-0123456789/1\n" in message
        assert "version 2: 2 runs: Hopper-v4/TD3-0123456789/2, Hopper-v4/TD3-0123456789/3\n" in message
        assert "This code is version 1" in message


def test_the_aggregate_takes_runs_of_one_version(tmp_path, monkeypatch):
    index, evaluation, manifests = study([None, 1], tmp_path, monkeypatch)  # no field is version 1
    tables = aggregate_study(index, evaluation, EPOCH, 1, manifests=manifests)
    assert tables["index"]["finished"].all()


def test_a_missing_manifest_fails_the_aggregate_naming_it(tmp_path, monkeypatch):
    index, evaluation, manifests = study([1, 1], tmp_path, monkeypatch)
    Path(manifests[1]).unlink()
    with pytest.raises(outputs.CorruptOutput, match=f"{manifests[1]} is missing"):
        aggregate_study(index, evaluation, EPOCH, 1, manifests=manifests)
