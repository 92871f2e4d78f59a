"""Studies are indexes over runs: the thesis configuration's studies, what they share, and how a study
reads its epochs off a run."""

import copy

import pandas as pd
import pytest
from helpers import distinct_runs

from drlbench.analysis.aggregation import run_point_sums, study_seeds, study_timing
from drlbench.plan import runs
from drlbench.plan.config import resolve_algorithm
from drlbench.plan.studies import labels_of, plan_of

# The captions of Figures 4.1-4.19 ("Input normalization was used for ..."); every other
# on-policy (environment, algorithm) ran unnormalized, DDPG always normalized, TD3 and SAC never.
CAPTIONS = {
    "gym/hopper": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.1: "for A2C, TRPO, PPO1 and PPO2 on Gym Hopper"
    "pybullet/hopper": {"a2c", "ppo2"},  # 4.1: "for A2C and PPO2 on PyBullet Hopper"
    "dmc/hopper": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.1: "for all four on-policy algorithms on DeepMind Hopper"
    "gym/walker": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.6
    "pybullet/walker": {"trpo", "ppo1", "ppo2"},  # 4.6: "for TRPO, PPO1 and PPO2 on PyBullet Walker"
    "dmc/walker": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.6
    "gym/cheetah": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.11
    "pybullet/cheetah": {"a2c", "trpo", "ppo1"},  # 4.11: "for A2C, TRPO and PPO1 on PyBullet Cheetah"
    "dmc/cheetah": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.11
    "gym/ant": {"a2c"},  # 4.15: "for A2C on Gym Ant"
    "pybullet/ant": set(),  # 4.15: PyBullet Ant is not named
    "dmc/ant": {"a2c", "trpo", "ppo1", "ppo2"},  # 4.15: "for all four on-policy algorithms on DeepMind Ant"
}


@pytest.fixture(scope="module")
def thesis_plan(thesis_config):
    return plan_of(thesis_config)


def test_general_study_normalizes_as_the_captions_say(thesis_config):
    labels = labels_of(thesis_config, "general")
    assert {label.environment for label in labels} == set(CAPTIONS)
    for label in labels:
        normalized = bool(resolve_algorithm(thesis_config, label.algo, label.variant)["normalize"])
        expected = label.algo in CAPTIONS[label.environment] or label.algo == "ddpg"  # DDPG: its own normalizer
        assert normalized == expected, label


def test_thesis_job_counts_follow_from_the_config(thesis_config, thesis_plan):
    assert len(thesis_plan.specs) == len(distinct_runs(thesis_config))
    sizes = {name: len(s["environments"]) * len(s["algorithms"]) * len(s["variants"]) * s["seeds"] for name, s in thesis_config["studies"].items()}
    assert len(thesis_plan.labels) == sum(sizes.values())  # one variant per (environment, algorithm) in the general study


def test_network_study_bignet_runs_are_general_runs(thesis_config, thesis_plan):
    for label, key in thesis_plan.labels.items():
        if label.study == "network" and label.variant == "big":
            general = next(
                k
                for l, k in thesis_plan.labels.items()
                if l.study == "general" and (l.environment, l.algo, l.seed) == (label.environment, label.algo, label.seed)
            )
            assert key == general


def test_trpo_and_ppo2_general_runs_are_prefixes_of_normalization_runs(thesis_plan):
    normalization = set(thesis_plan.keys_of("normalization"))
    for label, key in thesis_plan.labels.items():
        if label.study != "general" or label.algo not in ("trpo", "ppo2"):
            continue
        assert key in normalization
        schedule = runs.Schedule.from_data(thesis_plan.specs[key]["schedule"])
        assert schedule.evaluate == ((16384, 5734400),)  # the general study's points are a subset
        assert set(range(0, 3276800 + 1, 32768)) <= set(schedule.points())


def test_linear_schedules_make_the_length_part_of_the_identity(thesis_plan):
    normalization = set(thesis_plan.keys_of("normalization"))
    for label, key in thesis_plan.labels.items():
        if label.study == "general" and label.algo in ("a2c", "ppo1"):
            assert key not in normalization
            assert thesis_plan.specs[key]["identity"]["total_steps"] == 3276800


def test_editing_one_hyperparameter_changes_exactly_that_algorithms_runs(thesis_config, thesis_plan):
    edited = copy.deepcopy(thesis_config)
    edited["algorithms"]["td3"]["hyperparameters"]["tau"] = 0.01
    after = plan_of(edited)
    changed = {label for label in thesis_plan.labels if thesis_plan.labels[label] != after.labels[label]}
    assert changed == {label for label in thesis_plan.labels if label.algo == "td3"}
    assert set(after.specs) - set(thesis_plan.specs) == {after.labels[label] for label in changed}


def test_labels_and_execution_settings_are_not_identity(config):
    before = plan_of(config)
    relabelled = copy.deepcopy(config)
    relabelled["protocol"]["eval_envs"] = 7  # the batched evaluation is exact
    relabelled["studies"]["main"] = relabelled["studies"].pop("general")
    relabelled["variants"]["plain"] = {}
    relabelled["studies"]["main"]["variants"] = ["plain"]
    assert set(plan_of(relabelled).specs) == set(before.specs)
    threads = copy.deepcopy(config)
    threads["protocol"]["threads"] = 2  # changes the floating-point sums of big networks
    assert not set(plan_of(threads).specs) & set(before.specs)


def test_schedule_is_minimal_and_lists_points():
    schedule = runs.Schedule.of([(32, 128), (64, 64), (16, 96)])
    assert schedule.evaluate == ((16, 96), (32, 128))  # (64, 64) is a subset of (32, 128)
    assert schedule.points() == [0, 16, 32, 48, 64, 80, 96, 128]
    assert schedule.total_steps == 128
    assert runs.Schedule.of([(16, 96), (32, 128)]) == runs.Schedule.of([(32, 128), (16, 96), (32, 64)])


def test_kept_snapshots():
    points = [0, 10, 20, 30, 40, 50, 60]
    assert runs.kept_snapshots(points, "all") == points
    assert runs.kept_snapshots(points, "final") == [60]
    assert runs.kept_snapshots(points, {"every": 4}) == [0, 40, 60]


def _index():
    return pd.DataFrame(
        [
            {"study": "s", "library": "gym", "task": "hopper", "algo": "trpo", "variant": v, "seed": 0, "run": "R"}
            for v in ("default", "same")  # two labels of one run
        ]
    )


def test_a_study_reads_its_epochs_off_a_finer_run(tmp_path):
    metrics = {"discounted_return": 0.0, "length": 1, "value_estimate": 0.0, "entropy": 0.0}
    rows = pd.DataFrame({"run": "R", "timesteps": [0, 64, 128, 192, 256, 320], "episode": 0, "return": [0.0, 1, 2, 3, 4, 5], **metrics})
    rows.to_parquet(tmp_path / "evaluation.parquet")
    points = run_point_sums([tmp_path / "evaluation.parquet"], epoch_steps=128, epochs=2)
    read = study_seeds(_index(), points.assign(epoch=points["timesteps"] // 128))
    assert read[read["variant"] == "default"][["epoch", "timesteps", "return"]].values.tolist() == [[0, 0, 0.0], [1, 128, 2.0], [2, 256, 4.0]]
    assert len(read) == 6  # both labels, epochs 0-2; the run's later points are not the study's


def test_study_timing_sums_the_intervals_of_an_epoch():
    timing = pd.DataFrame(
        {
            "run": "R",
            "timesteps": [0, 64, 128, 192, 256],
            "train_wall_s": [float("nan"), 1.0, 2.0, 3.0, 4.0],
            "train_cpu_s": [float("nan"), 1.5, 2.5, 3.5, 4.5],
            "eval_wall_s": [9.0, 8, 7, 6, 5],
            "eval_cpu_s": [1.0] * 5,
            "episodes": [3] * 5,
        }
    )
    table = study_timing(_index()[:1], timing, epoch_steps=128, epochs=2)
    assert table["epoch"].tolist() == [0, 1, 2]
    assert table["train_wall_s"].tolist()[1:] == [3.0, 7.0] and pd.isna(table["train_wall_s"].iloc[0])
    assert table["eval_wall_s"].tolist() == [9.0, 7.0, 5.0]  # the evaluation at each boundary
