import re

import pandas as pd
import pytest
import yaml
from helpers import ROOT

from drlbench.analysis.published import TABLE_COLUMNS, load_published, nearest_epoch, published_table

PUBLISHED = ROOT / "workflow" / "resources" / "published.yaml"

# The reference notes' tables ("published-results.md", sections "PyBullet (thesis libraries)",
# "MuJoCo, 1M steps" and "DeepMind Control Suite"), copied verbatim: the YAML must hold each
# number in them, and no other.
PYBULLET = """\
| A2C | 2M | 2003±54 | 2286±72 | 1627±158 | 577±65 | SB3 docs, 6 seeds |
| PPO | 2M | 1976±479 | 2364±120 | 1567±339 | 1230±147 | SB3 docs, 6 seeds |
| DDPG | 1M | 2272±69 | 1651±407 | 1201±211 | 882±186 | SB3 docs, 6 seeds |
| TD3 | 1M | 2774±35 | 3305±43 | 2429±126 | 2063±185 | SB3 docs, 3-6 seeds |
| SAC | 1M | 2757±53 | 3146±35 | 2422±168 | 2184±54 | SB3 docs, 3 seeds |
| TRPO | 2M (Hopper 1M) | 2759±327 | 2561±52 | 2565±410 | 1483±823 | rl-zoo, 1 run |
"""
MUJOCO = """\
| A2C | 1829.9±1068.3 | 3485.4±433.1 | 1253.2±458.0 | 1091.6±709.2 | Tianshou |
| PPO | 5783.9±1244.0 | 3258.4±1079.3 | 2609.3±700.8 | 3588.5±756.6 | Tianshou |
| PPO | 1442.64±46.03 | - | 2382.86±271.74 | 2287.95±571.78 | CleanRL v4 |
| TRPO | 4471.2±804.9 | 2866.7±707.9 | 2046.0±1037.9 | 3826.7±782.7 | Tianshou |
| DDPG | 11718.7±465.6 | 990.4±4.3 | 2197.0±971.6 | 1400.6±905.0 | Tianshou |
| DDPG | 10374.07±157.37 | - | 1576.78±818.98 | 1240.16±390.10 | CleanRL v4 |
| TD3 | 10201.2±772.8 | 5116.4±799.9 | 3472.2±116.8 | 3982.4±274.5 | Tianshou |
| TD3 | 9583.22±126.09 | - | 3134.61±360.18 | 4057.59±658.78 | CleanRL v4 |
| SAC | 12138.8±1049.3 | 5850.2±475.7 | 3542.2±51.5 | 5007.0±251.5 | Tianshou |
| SAC | 9634.89±1423.73 | - | 2310.46±342.82 | 3591.45±911.33 | CleanRL v4 |
"""
DMC = "CleanRL PPO, 8M steps: cheetah-run 432.56±82.54, walker-walk 392.51±56.25, hopper-hop 0.52±0.48."
# Counted in those tables: PyBullet 6 rows x 4 environments = 24; MuJoCo 6 Tianshou rows x 4 = 24
# and 4 CleanRL rows x 3 (Ant is "-") = 12; DeepMind Control Suite 3. 24 + 24 + 12 + 3 = 63.
EXPECTED_NUMBERS = 63
COLUMNS = ("cheetah", "ant", "hopper", "walker")  # the tables' column order
OURS = {"A2C": "a2c", "PPO": "ppo2", "TRPO": "trpo", "DDPG": "ddpg", "TD3": "td3", "SAC": "sac"}


def reference_numbers():
    numbers = set()
    for line in PYBULLET.splitlines():
        algorithm, steps, *cells, source = [cell.strip() for cell in line.strip("|").split("|")]
        source_id = "rl_zoo" if source.startswith("rl-zoo") else f"sb3_{algorithm.lower()}"
        for task, cell in zip(COLUMNS, cells):
            value, plus_minus = cell.split("±")
            n = 1_000_000 if algorithm == "TRPO" and task == "hopper" else int(steps[0]) * 1_000_000
            numbers.add((source_id, algorithm, OURS[algorithm], f"pybullet/{task}", n, float(value), float(plus_minus)))
    for line in MUJOCO.splitlines():
        algorithm, *cells, source = [cell.strip() for cell in line.strip("|").split("|")]
        for task, cell in zip(COLUMNS, cells):
            if cell != "-":
                value, plus_minus = cell.split("±")
                numbers.add((source.split()[0].lower(), algorithm, OURS[algorithm], f"gym/{task}", 1_000_000, float(value), float(plus_minus)))
    for task, value, plus_minus in re.findall(r"(\w+)-\w+ (\d+\.\d+)±(\d+\.\d+)", DMC):
        numbers.add(("cleanrl_dmc", "PPO", "ppo2", f"dmc/{task}", 8_000_000, float(value), float(plus_minus)))
    return numbers


def test_published_yaml_validates_and_holds_every_reference_number():
    sources, results = load_published(PUBLISHED)
    assert len(results) == EXPECTED_NUMBERS
    held = {tuple(row) for row in results[["source", "algorithm", "algo", "environment", "steps", "value", "plus_minus"]].itertuples(index=False)}
    assert len(held) == EXPECTED_NUMBERS and held == reference_numbers()
    assert set(results["source"]) <= set(sources["id"])
    assert sources.set_index("id").loc["tianshou", "optimistic"]
    assert not sources.set_index("id").drop("tianshou")["optimistic"].any()
    assert (results.loc[results["algorithm"] == "PPO", "algo"] == "ppo2").all()


def broken(tmp_path, edit):
    data = yaml.safe_load(PUBLISHED.read_text())
    edit(data)
    path = tmp_path / "published.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda d: d["results"][3].pop("value"), "results[3].value"),
        (lambda d: d["results"][5].update(source="nowhere"), "results[5].source"),
        (lambda d: d["results"][0].update(steps="1M"), "results[0].steps"),
        (lambda d: d["sources"][1].pop("plus_minus"), "sources[1].plus_minus"),
        (lambda d: d["sources"][1].update(id=d["sources"][0]["id"]), "sources[1].id"),
    ],
)
def test_a_broken_entry_raises_naming_its_key(tmp_path, edit, key):
    with pytest.raises(ValueError, match=re.escape(f"'{key}'")):
        load_published(broken(tmp_path, edit))


EPOCH_STEPS = 500_000
EVAL_STEPS = 16384
VERSIONS = {"gym/hopper": "Hopper-v4", "gym/walker": "Walker2d-v4", "pybullet/hopper": "HopperBulletEnv-v0"}


def toy_aggregate(groups, epochs=(0, 1, 2), n=10):
    """Returns at epochs of 500000 steps: mean 100 x epoch + 1 with an interval -7 / +9 around it."""
    rows = []
    for library, task, algo, variant in groups:
        for epoch in epochs:
            for metric, mean in (("return", 100.0 * epoch + 1), ("length", 5.0)):
                rows.append(
                    {
                        "study": "toy",
                        "library": library,
                        "task": task,
                        "algo": algo,
                        "variant": variant,
                        "epoch": epoch,
                        "timesteps": epoch * EPOCH_STEPS,
                        "metric": metric,
                        "n": n,
                        "mean": mean,
                        "std": 3.0,
                        "ci_low": mean - 7.0,
                        "ci_high": mean + 9.0,
                        "nonfinite_seeds": 0,
                        "nonfinite_episodes": 0,
                    }
                )
    return pd.DataFrame(rows)


def toy_published(**source):
    """One source whose protocol is this pipeline's (no warning of its own), and its numbers."""
    base = {
        "id": "same",
        "name": "Same protocol",
        "reference": "toy",
        "seeds": 10,
        "evaluation": "last_evaluation",
        "plus_minus": "ci95_student_t_of_mean",
        "environments": "Gymnasium MuJoCo v4",
        "environment_versions": {"gym": ["v4"]},
        "optimistic": False,
        "evaluation_steps": EVAL_STEPS,
    }
    sources = pd.DataFrame([base | source]).assign(seeds_min=lambda f: f["seeds"], seeds_max=lambda f: f["seeds"])
    results = pd.DataFrame(
        [
            {
                "source": "same",
                "algorithm": "SAC",
                "algo": "sac",
                "environment": "gym/hopper",
                "published_environment": "Hopper",
                "steps": 1_000_000,
                "value": 3000.0,
                "plus_minus": 50.0,
                "note": None,
            },
            {
                "source": "same",
                "algorithm": "SAC",
                "algo": "sac",
                "environment": "gym/hopper",
                "published_environment": "Hopper",
                "steps": 2_000_000,
                "value": 3500.0,
                "plus_minus": 60.0,
                "note": None,
            },
            {
                "source": "same",
                "algorithm": "SAC",
                "algo": "sac",
                "environment": "gym/ant",
                "published_environment": "Ant",
                "steps": 1_000_000,
                "value": 4000.0,
                "plus_minus": 70.0,
                "note": None,
            },
        ]
    )
    return results, sources


def table(aggregate, results, sources, seeds_expected=10):
    return published_table(aggregate, results, sources, EPOCH_STEPS, EVAL_STEPS, seeds_expected, VERSIONS)


def test_nearest_epoch_is_one_the_table_has_and_the_later_on_a_tie():
    assert nearest_epoch([0, 1, 2], 1_000_000, EPOCH_STEPS) == 2
    assert nearest_epoch([0, 1, 2], 2_000_000, EPOCH_STEPS) == 2
    assert nearest_epoch([0, 1], 1_000_000, EPOCH_STEPS) == 1
    assert nearest_epoch([1, 2], 750_000, EPOCH_STEPS) == 2
    assert nearest_epoch(range(101), 1_000_000, 32768) == 31
    assert nearest_epoch(range(101), 2_000_000, 32768) == 61


def test_toy_table_epochs_half_widths_and_warnings_exactly_where_protocols_differ():
    results, sources = toy_published()
    out = table(toy_aggregate([("gym", "hopper", "sac", "default")]), results, sources)
    assert list(out.columns) == TABLE_COLUMNS
    assert list(out["steps"]) == [1_000_000, 2_000_000]  # gym/ant is not in the aggregate: left out
    assert list(out["epoch"]) == [2, 2] and list(out["our_steps"]) == [1_000_000, 1_000_000]
    assert list(out["our_mean"]) == [201.0, 201.0]
    assert list(out["our_half_width"]) == [8.0, 8.0]  # (ci_high - ci_low) / 2, not ci_high - mean
    assert list(out["published_value"]) == [3000.0, 3500.0] and list(out["published_plus_minus"]) == [50.0, 60.0]
    assert out["warning"].iloc[0] == ""  # the same protocol at the same steps: nothing differs
    assert out["warning"].iloc[1] == "this run reaches 1000000 steps, the source 2000000"
    assert "10 of 10 seeds" in out["our_protocol"].iloc[0] and "Hopper-v4" in out["our_protocol"].iloc[0]
    assert "16384 steps" in out["our_protocol"].iloc[0] and "10 seeds" in out["source_protocol"].iloc[0]


def test_toy_table_names_each_difference():
    results, sources = toy_published(
        plus_minus="std_across_seeds",
        optimistic=True,
        evaluation="max_over_training",
        environment_versions={"gym": ["v3", "v4"]},
        seeds=1,
        evaluation_steps=150000,
    )
    aggregate = toy_aggregate([("gym", "hopper", "sac", "normalized")], epochs=(0, 1), n=3)
    (warning,) = table(aggregate, results.iloc[:1], sources)["warning"]
    parts = warning.split("; ")
    assert parts == [
        "± differs: the source's is the standard deviation across seeds, ours the half-width of the 95% confidence "
        "interval of the mean (our_std is the standard deviation across our seeds)",
        "the source's protocol is optimistic (biased upwards)",
        "the source reports the maximum over training, this run the value at one epoch (1)",
        "the source evaluates over 150000 steps, this run over 16384",
        "possibly a different environment version: the source ran v3 or v4, this run Hopper-v4",
        "this run reaches 500000 steps, the source 1000000",
        "one agent only: the source trained a single agent",
        "this run has 3 seeds, fewer than 5",
        "3 of the study's 10 seeds at this epoch",
        "this row is the 'normalized' variant of this run, not its default configuration",
    ]


def test_real_sources_on_a_toy_table():
    sources, results = load_published(PUBLISHED)
    aggregate = toy_aggregate([("pybullet", "hopper", "td3", "default"), ("gym", "walker", "ppo2", "default")])
    out = table(aggregate, results, sources)
    assert list(zip(out["environment"], out["source"])) == [("gym/walker", "tianshou"), ("gym/walker", "cleanrl"), ("pybullet/hopper", "sb3_td3")]
    tianshou, cleanrl, sb3 = out["warning"]
    assert "maximum over training" in tianshou and "optimistic" in tianshou and "v3 or v4" in tianshou
    assert "training episodes" in cleanrl and "environment version" not in cleanrl and "optimistic" not in cleanrl
    assert "standard error across seeds" in sb3 and "does not state its environment version" in sb3
    assert "steps, the source" not in "".join(out["warning"])  # 1M steps is epoch 2 exactly
    assert "3-6 seeds" in out["source_protocol"].iloc[2]


def test_nothing_matching_gives_an_empty_table_with_the_columns():
    results, sources = toy_published()
    out = table(toy_aggregate([("dmc", "ant", "sac", "default")]), results, sources)
    assert out.empty and list(out.columns) == TABLE_COLUMNS
