"""The contenders chapter's tables, from hand-made statistics tables: the probability of
improvement turned to the contender's side, the tests' symbols, the IQM order, the ranks, and
the policy types the method text prints."""

import numpy as np
import pandas as pd
import pytest

from drlbench.analysis.scores import improvement, normalized_scores
from drlbench.plan.registry import POLICY_TYPES
from drlbench.report import tables


def test_improvement_is_turned_to_the_contenders_side_with_its_interval():
    rows = pd.DataFrame(
        {
            "study": "contenders",
            "scope": "gym",
            "x": ["a2c", "tqc", "a2c", "tqc"],
            "y": ["tqc", "sac", "sac", "crossq"],
            "probability": [0.25, 0.7, 0.5, 0.6],
            "low": [0.1, 0.55, 0.3, 0.4],
            "high": [0.4, 0.85, 0.7, 0.8],
            "tasks": 1,
        }
    )
    table = tables.contender_improvement(rows, ["tqc", "crossq"], ["sac", "a2c", "tqc", "crossq"])
    # neither two contenders nor two others; in the study's order of algorithms
    assert table[["contender", "against"]].values.tolist() == [["tqc", "sac"], ["tqc", "a2c"]]
    assert table["P(contender > against) [95% CI]"].tolist() == ["0.7 [0.55, 0.85]", "0.75 [0.6, 0.9]"]


def test_the_flip_is_exact_on_a_resampled_table():
    """P(tqc > a2c) computed with tqc first equals 1 - P(a2c > tqc), point and interval."""
    rng = np.random.default_rng(0)
    seeds = []
    for algo, shift in (("a2c", 0.0), ("tqc", 0.4)):
        for seed in range(5):
            for epoch, value in ((0, 0.0), (2, 100 * (shift + rng.normal(0, 0.3)))):
                seeds.append(
                    {"study": "s", "library": "gym", "task": "hopper", "algo": algo, "variant": "default", "seed": seed, "epoch": epoch, "return": value}
                )
    frame = pd.DataFrame(seeds)
    scores = normalized_scores(frame, {"gym/hopper": {"score": 100.0}})
    forward = improvement(scores, 500, 0).iloc[0]
    backward = improvement(scores.iloc[::-1].reset_index(drop=True), 500, 0).iloc[0]
    assert (forward["x"], backward["x"]) == ("a2c", "tqc")
    assert backward["probability"] == pytest.approx(1 - forward["probability"], abs=1e-12)


def test_contender_tests_mark_the_holm_corrected_verdicts():
    comparisons = pd.DataFrame(
        {
            "kind": ["contender", "contender", "contender", "algorithms"],
            "metric": "return",
            "window": "final",
            "library": "gym",
            "task": "hopper",
            "a": ["tqc", "tqc", "crossq", "tqc"],
            "b": ["a2c", "sac", "a2c", "crossq"],
            "difference": [5.0, -3.0, 1.0, 2.0],
            "significant": [True, True, False, True],
            "p_holm": [0.001, 0.02, 0.5, 0.01],
        }
    )
    table = tables.contender_tests(comparisons, "return", ["sac", "a2c", "crossq", "tqc"])
    assert table.to_dict("records") == [  # rows and columns in the study's order of algorithms
        {"contender": "crossq", "environment": "gym/hopper", "sac": "", "a2c": "· 0.5"},
        {"contender": "tqc", "environment": "gym/hopper", "sac": "▼ 0.02", "a2c": "▲ 0.001"},
    ]
    assert list(table.columns) == ["contender", "environment", "sac", "a2c"]


def test_iqm_table_orders_by_the_last_scope():
    intervals = pd.DataFrame(
        {
            "scope": ["gym", "gym", "all libraries", "all libraries"],
            "arm": ["a2c", "tqc", "a2c", "tqc"],
            "statistic": "IQM",
            "value": [0.5, 0.2, 0.1, 0.3],
            "low": 0.0,
            "high": 1.0,
        }
    )
    table = tables.iqm_table(intervals)
    assert table["algorithm"].tolist() == ["tqc", "a2c"] and list(table.columns) == ["algorithm", "gym", "all libraries"]


def test_the_method_text_lists_each_studied_policy_type_once(default_config):
    rows = tables.policy_type_rows(default_config)
    assert [name for name, _, _ in rows] == list(POLICY_TYPES)  # the embedded default studies every type
    by_name = {name: (algorithms, entry) for name, algorithms, entry in rows}
    assert by_name["tqc"][0] == "tqc" and "kept quantiles" in by_name["tqc"][1].value
    assert by_name["deterministic_actor"][1].entropy is None and "ddpg" in by_name["deterministic_actor"][0]


def test_contender_ranks_keep_only_the_studys_environments():
    rankings = pd.DataFrame(
        {
            "study": "contenders",
            "arm": ["tqc", "sac", "crossq"],
            "gym/hopper": [1.0, 2.5, 2.5],
            "dmc/cheetah": [np.nan] * 3,  # another study's environment: every study's columns share the table
            "mean rank: gym": [1.0, 2.5, 2.5],
            "mean rank: all": [1.0, 2.5, 2.5],
        }
    )
    table = tables.contender_ranks(rankings, ["tqc", "crossq"])
    assert table.to_dict("records") == [
        {"contender": "tqc", "gym/hopper": "1 of 3", "mean rank: gym": "1", "mean rank: all": "1"},
        {"contender": "crossq", "gym/hopper": "2.5 of 3", "mean rank: gym": "2.5", "mean rank: all": "2.5"},
    ]
