"""The contenders chapter's tables, from hand-made statistics tables: the probability of
improvement turned to the contender's side, the tests' symbols, the IQM order, the ranks, the
contenders' head-to-head, each contender's values against its paper's and its authors' code's
(read off what ran, and the copy in docs/studies.md the same), and the policy types the method
text prints, with the value estimates they describe checked against the models."""

import copy

import numpy as np
import pandas as pd
import pytest
import torch
from helpers import ROOT, identity

from drlbench.analysis.comparisons import COMPARISON_COLUMNS
from drlbench.analysis.scores import improvement, normalized_scores
from drlbench.plan.config import deep_merge, load_config
from drlbench.plan.registry import POLICY_TYPES
from drlbench.protocol.models import build_model, make_training_env
from drlbench.protocol.policies import greedy_policy
from drlbench.report.blocks import blocks_of
from drlbench.report.chapters import contenders, method
from drlbench.report.deviations import deviation_markdown, deviation_table
from drlbench.report.inputs import Inputs
from drlbench.report.reference import CONTENDER_DEVIATIONS, CONTENDER_SOURCES, NOT_READ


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
    table = contenders.contender_improvement(rows, ["tqc", "crossq"], ["sac", "a2c", "tqc", "crossq"])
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
    table = contenders.contender_tests(comparisons, "return", ["sac", "a2c", "crossq", "tqc"])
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
    table = contenders.iqm_table(intervals)
    assert table["algorithm"].tolist() == ["tqc", "a2c"] and list(table.columns) == ["algorithm", "gym", "all libraries"]


def test_the_method_text_lists_each_studied_policy_type_once(default_config):
    rows = method.policy_type_rows(default_config)
    names = [name for name, _, _ in rows]
    assert names == [name for name in POLICY_TYPES if name in names]  # each once, in the registry's order
    assert {"on_policy", "deterministic_actor", "sac", "tqc", "crossq"} <= set(names)  # the types the embedded default studies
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
    table = contenders.contender_ranks(rankings, ["tqc", "crossq"])
    assert table.to_dict("records") == [
        {"contender": "tqc", "gym/hopper": "1 of 3", "mean rank: gym": "1", "mean rank: all": "1"},
        {"contender": "crossq", "gym/hopper": "2.5 of 3", "mean rank: gym": "2.5", "mean rank: all": "2.5"},
    ]


def comparison_rows(*rows):
    """A comparisons table of the contenders study, one row per (kind, a, b, difference, significant, p_holm)."""
    base = {column: 0 for column in COMPARISON_COLUMNS} | {"study": "contenders", "library": "gym", "task": "hopper", "metric": "return"}
    base |= {"window": "final", "epochs": "2", "n_a": 2, "n_b": 2, "mean_a": 1.0, "mean_b": 0.5, "ci_low": -1.0, "ci_high": 2.0}
    keys = ("kind", "a", "b", "difference", "significant", "p_holm")
    return pd.DataFrame([base | dict(zip(keys, row)) for row in rows], columns=COMPARISON_COLUMNS)


def test_the_contenders_head_to_head_is_their_own_pairs_only():
    comparisons = comparison_rows(
        ("algorithms", "tqc", "crossq", 0.5, True, 0.01),
        ("contender", "tqc", "sac", 2.0, True, 0.001),  # a contender against one of the seven: its own table
        ("algorithms", "a2c", "sac", 1.0, True, 0.02),  # two of the seven: their own studies compare them
    )
    pairs = contenders.contender_pairs(comparisons, ["tqc", "crossq"])
    assert pairs[["environment", "a", "b", "a against b", "p (Holm)"]].values.tolist() == [["gym/hopper", "tqc", "crossq", "▲", "0.01"]]
    quiet = contenders.contender_pairs(comparison_rows(("algorithms", "crossq", "tqc", -0.5, False, 0.4)), ["tqc", "crossq"])
    assert quiet["a against b"].tolist() == ["·"] and quiet["a − b [95% CI]"].tolist() == ["-0.5 [-1, 2]"]


def empty_stats(comparisons):
    return {
        "comparisons": comparisons,
        "score_intervals": pd.DataFrame(columns=["study", "scope", "arm", "statistic", "value", "low", "high"]),
        "rankings": pd.DataFrame(columns=["study", "arm"]),
        "improvement": pd.DataFrame(columns=["study", "scope", "x", "y", "probability", "low", "high", "tasks"]),
    }


def captions(chapter):
    return [block["caption"] for block in blocks_of(chapter) if block["kind"] == "table"]


def test_the_chapter_shows_the_contenders_against_each_other(default_config):
    """The head-to-head is computed (kind 'algorithms' within a contenders study); the chapter
    prints it, not only each contender against the seven."""
    stats = empty_stats(comparison_rows(("algorithms", "tqc", "crossq", 0.5, True, 0.01), ("contender", "tqc", "sac", 2.0, True, 0.001)))
    [chapter] = contenders.chapters(Inputs(default_config, stats=stats))
    [head_to_head] = [b for b in blocks_of(chapter) if b["kind"] == "table" and "contenders against each other" in b["caption"]]
    assert "crossq" in head_to_head["html"] and "tqc" in head_to_head["html"] and "▲" in head_to_head["html"]


ENVIRONMENT_COLUMNS = ["environment", "id", "kwargs", "obs_dim", "act_dim", "episode_limit", "fixed_horizon", "thesis_id", "thesis_obs_dim", "thesis_act_dim"]


def test_the_chapter_and_the_method_show_each_contenders_deviations(default_config):
    stats = empty_stats(comparison_rows(("algorithms", "tqc", "crossq", 0.5, True, 0.01)))
    for [chapter] in (
        contenders.chapters(Inputs(default_config, stats=stats)),
        method.chapters(Inputs(default_config, stats=stats, environments=pd.DataFrame(columns=ENVIRONMENT_COLUMNS))),
    ):
        shown = [c for c in captions(chapter) if "against its paper" in c]
        assert len(shown) == 2 and any("tqc (sb3_contrib.TQC)" in c and "SamsungLabs/tqc_pytorch" in c for c in shown)
        assert any("crossq (sb3_contrib.CrossQ)" in c and "adityab/CrossQ at commit a318a26" in c for c in shown)


def test_here_is_read_off_what_ran_never_typed_in(default_config, thesis_config):
    frame = deviation_table(thesis_config, "tqc").set_index("value")
    assert frame.loc["critics (n_critics)", "here"] == "2" and frame.loc["critics (n_critics)", "authors' code"] == "5"
    assert frame.loc["critic hidden layers", "here"] == "[256, 256]" and frame.loc["critic hidden layers", "authors' code"] == "[512, 512, 512]"
    changed = deep_merge(thesis_config, {"algorithms": {"tqc": {"hyperparameters": {"policy_kwargs": {"n_critics": 5}}}}})
    assert deviation_table(changed, "tqc").set_index("value").loc["critics (n_critics)", "here"] == "5"
    # the miniature says what it scaled; a finished run's model is read first
    mini = deviation_table(default_config, "crossq").set_index("value")
    assert mini.loc["critic hidden layers", "here"] == "[256, 256] (scaled here; the entry: [1024, 1024])"
    assert mini.loc["batch renormalization warm-up (training-mode passes on batch statistics)", "here"] == "100000"  # CrossQPolicy's signature
    assert mini.loc["batch renormalization warm-up (training-mode passes on batch statistics)", "here, read off"] == "the class's signature"
    model = {"critic.optimizer_kwargs": {"betas": [0.5, 0.999], "eps": 1e-8}, "learning_starts": 100, "policy.net_arch": {"pi": [64, 64], "qf": [256, 256]}}
    ran = deviation_table(default_config, "crossq", [model, model | {"learning_starts": 32}]).set_index("value")
    assert ran.loc["Adam betas", "here"] == "[0.5, 0.999]" and ran.loc["Adam betas", "here, read off"] == "the runs' models"
    assert ran.loc["warm-up (learning_starts)", "here"] == "100 and 32" and ran.loc["warm-up (learning_starts)", "authors' code"] == "5000"


def test_every_value_has_its_source_and_no_paper_value_is_guessed():
    assert set(CONTENDER_DEVIATIONS) == set(CONTENDER_SOURCES)
    for cls, deviations in CONTENDER_DEVIATIONS.items():
        assert len(CONTENDER_SOURCES[cls].commit) == 40
        for d in deviations:
            assert d.code and d.code_source and (d.model or d.entry), (cls, d.what)
            assert d.paper == NOT_READ or d.paper_source, (cls, d.what)  # a paper value names where it was read
            assert d.paper_source == "" or d.paper != NOT_READ


def test_docs_print_the_deviations_the_code_prints(thesis_config):
    studies = (ROOT / "docs" / "studies.md").read_text()
    assert deviation_markdown(thesis_config) in studies
    assert "the paper it comes from" not in studies


def _tiny(algo, **hyper):
    config = copy.deepcopy(load_config(ROOT / "config.yaml"))
    run = identity(config, "gym/hopper", algo)
    run["algorithm"]["hyperparameters"].update({"buffer_size": 1000} | hyper)
    return run, build_model(run, make_training_env(run))


def test_tqc_value_reads_the_online_critics_truncated():
    """The registry's words: the online critics (the actor loss's), truncated as the target is;
    neither the target critics nor the actor loss's mean of all quantiles."""
    run, model = _tiny("tqc")
    with torch.no_grad():
        for parameter in model.policy.critic_target.parameters():
            parameter.add_(1.0)  # target critics that differ from the online ones
    obs = np.random.default_rng(0).normal(size=(5, 11)).astype(np.float32)
    values = greedy_policy(model, None, run).value(obs)
    with torch.no_grad():
        x = torch.as_tensor(obs)
        action = torch.tanh(model.policy.actor.get_action_dist_params(x)[0])
        online, target = model.policy.critic(x, action).reshape(5, -1), model.policy.critic_target(x, action).reshape(5, -1)
    kept = online.shape[1] - model.top_quantiles_to_drop_per_net * model.policy.critic.n_critics
    assert np.allclose(values, torch.sort(online, dim=1).values[:, :kept].mean(dim=1).numpy(), rtol=1e-6, atol=1e-6)
    assert not np.allclose(values, torch.sort(target, dim=1).values[:, :kept].mean(dim=1).numpy())
    assert not np.allclose(values, online.mean(dim=1).numpy())  # the actor loss's mean of all quantiles


def test_crossq_value_is_its_actor_loss_reading_not_its_target_pass():
    """The smallest critic in evaluation mode (CrossQ's actor loss); the target's training-mode
    joint pass normalizes by its batch and gives other values."""
    run, model = _tiny("crossq")
    obs = np.random.default_rng(1).normal(size=(8, 11)).astype(np.float32)
    values = greedy_policy(model, None, run).value(obs)
    critic = model.policy.critic
    with torch.no_grad():
        x = torch.as_tensor(obs)
        action = torch.tanh(model.policy.actor.get_action_dist_params(x)[0])
        evaluation = torch.cat(critic(x, action), dim=1).min(dim=1).values
        state = copy.deepcopy(critic.state_dict())
        critic.set_bn_training_mode(True)
        joint = torch.cat(critic(torch.cat([x, x]), torch.cat([action, action])), dim=1).min(dim=1).values[8:]
        critic.set_bn_training_mode(False)
        critic.load_state_dict(state)
    assert np.allclose(values, evaluation.numpy(), rtol=1e-6, atol=1e-6)
    assert not np.allclose(values, joint.numpy(), rtol=1e-3)
    assert "actor loss" in POLICY_TYPES["crossq"].value and "joint batch" in POLICY_TYPES["crossq"].value
    assert "online critics" in POLICY_TYPES["tqc"].value and "actor loss" in POLICY_TYPES["tqc"].value
