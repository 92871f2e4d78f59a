"""drlbench.analysis on hand-made per-seed tables (the columns of drlbench.analysis.aggregation.seed_means): which pairs
are compared and in which Holm family, the epoch windows, normalized scores, their aggregates and
rankings, each checked against numbers worked out by hand or recomputed with drlbench.stats
from the raw values."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from drlbench.analysis import comparisons
from drlbench.analysis import scores as score_tables
from drlbench.plan.config import METRICS
from drlbench.stats import hypothesis

COLUMNS = ["study", "library", "task", "algo", "variant", "epoch", "seed", "timesteps", "episodes", *METRICS, *(f"{m}_nonfinite" for m in METRICS)]


def seed_table(rows):
    """A per-seed table from (study, environment, algo, variant, seed, epoch, {metric: value}):
    metrics not given are 0 in every row (constant and equal: comparisons skip them)."""
    records = []
    for study, environment, algo, variant, seed, epoch, values in rows:
        library, task = environment.split("/")
        records.append(
            {
                "study": study,
                "library": library,
                "task": task,
                "algo": algo,
                "variant": variant,
                "epoch": epoch,
                "seed": seed,
                "timesteps": 1024 * epoch,
                "episodes": 3,
                **{m: 0.0 for m in METRICS},
                **values,
                **{f"{m}_nonfinite": 0 for m in METRICS},
            }
        )
    return pd.DataFrame(records, columns=COLUMNS)


# The normalization study's arms on one environment: return = base + 10 epoch + k seed, so each
# arm's mean and spread are known by hand; seeds 0..2, epochs 0..3.
ARMS = {("a2c", "normalized"): (100, 1), ("a2c", "unnormalized"): (80, 2), ("trpo", "normalized"): (90, 3), ("trpo", "unnormalized"): (60, 1)}


def two_variant_table(last_epoch=None):
    """last_epoch: {(algo, variant): the last epoch its runs reach} (default 3)."""
    rows = []
    for (algo, variant), (base, k) in ARMS.items():
        for seed in range(3):
            for epoch in range((last_epoch or {}).get((algo, variant), 3) + 1):
                values = {
                    "return": base + 10 * epoch + k * seed,
                    "discounted_return": base / 10 + epoch + k * seed**2,
                    "length": 1000.0,
                    "entropy": np.nan if algo == "trpo" else 1.0 - 0.1 * epoch + 0.05 * k * seed,
                }
                rows.append(("normalization", "gym/hopper", algo, variant, seed, epoch, values))
    return seed_table(rows)


def test_windows():
    # the epoch itself, and the last k epochs up to it; epoch 0 (before training) never counts
    assert comparisons.windows(5, 2) == {"final": [5], "last 2": [4, 5]}
    assert comparisons.windows(3, 10) == {"final": [3], "last 10": [1, 2, 3]}


def test_window_values_average_per_seed_and_leave_out_incomplete_runs():
    table = two_variant_table()
    table = table[~((table["algo"] == "a2c") & (table["variant"] == "normalized") & (table["seed"] == 2) & (table["epoch"] == 2))]
    values = comparisons.window_values(table, "return", [2, 3])
    mine = values[(values["algo"] == "a2c") & (values["variant"] == "normalized")]
    # seed s: (100 + 20 + s + 100 + 30 + s) / 2 = 125 + s; seed 2 lacks epoch 2: left out, not averaged over one
    assert mine["seed"].tolist() == [0, 1] and mine["value"].tolist() == pytest.approx([125.0, 126.0])
    assert len(values) == 3 * 4 - 1


def test_window_means_are_window_values_of_every_metric():
    table = two_variant_table({("trpo", "unnormalized"): 2})
    means = comparisons.window_means(table, [1, 2, 3])
    for metric in METRICS:
        values = comparisons.window_values(table, metric, [1, 2, 3])
        pd.testing.assert_series_equal(means[metric], values["value"], check_names=False)
    assert len(means) == 3 * 3  # trpo unnormalized lacks epoch 3: left out


def test_arm_summaries_are_each_arms_sample_summary():
    # arms of 9, 9 and 12 runs (reduced in two batches; numpy adds 8 or more values pairwise), values of mixed scales, a NaN, a constant
    rng = np.random.default_rng(2)
    rows = [
        ("general", "gym/hopper", algo, "default", seed, 1, {m: float(rng.normal() * 10 ** rng.uniform(-3, 3)) for m in METRICS})
        for algo, runs in (("sac", 9), ("td3", 9), ("ppo2", 12))
        for seed in range(runs)
    ]
    table = seed_table(rows)
    table.loc[table["algo"] == "td3", "entropy"] = np.nan
    table.loc[(table["algo"] == "sac") & (table["seed"] == 2), "value_estimate"] = np.nan
    table.loc[table["algo"] == "ppo2", "length"] = 1000.0
    means = comparisons.window_means(table, [1])
    summaries = comparisons.arm_summaries(means)
    for (algo, variant), group in means.groupby(["algo", "variant"]):
        for metric in METRICS:
            got = summaries[("general", "gym", "hopper", algo, variant, metric)]
            x = group[metric].to_numpy()
            assert (got.n, got.mean, got.s) == pytest.approx(hypothesis.sample_summary(x), nan_ok=True, rel=0, abs=0)
            assert got.missing == np.isnan(x).all() and (got.constant is not None) == bool(np.all(x == x[0]))
    assert summaries[("general", "gym", "hopper", "td3", "default", "entropy")].missing
    assert summaries[("general", "gym", "hopper", "ppo2", "default", "length")].constant == 1000.0


def test_comparisons_pairs_within_a_variant_and_arms_by_contrast():
    table = comparisons.comparisons(two_variant_table(), ["normalized", "unnormalized"], alpha=0.05, power=0.8, last_k=2)
    assert list(table.columns) == comparisons.COMPARISON_COLUMNS
    final = table[(table["metric"] == "return") & (table["window"] == "final")]
    # algorithm pairs only within one variant (no a2c normalized against trpo unnormalized); the
    # arms of each algorithm in the contrast's order
    assert set(zip(final["kind"], final["a"], final["b"])) == {
        ("algorithms", "a2c (normalized)", "trpo (normalized)"),
        ("algorithms", "a2c (unnormalized)", "trpo (unnormalized)"),
        ("arms", "a2c (normalized)", "a2c (unnormalized)"),
        ("arms", "trpo (normalized)", "trpo (unnormalized)"),
    }
    families = dict(zip(final["a"] + " - " + final["b"], final["family"]))
    assert families["a2c (normalized) - trpo (normalized)"] == "normalization: algorithms (normalized), gym/hopper, return, final"
    assert families["a2c (normalized) - a2c (unnormalized)"] == "normalization: arms, gym/hopper, return, final"
    assert families["trpo (normalized) - trpo (unnormalized)"] == "normalization: arms, gym/hopper, return, final"
    assert final.set_index("family")["family_size"].to_dict() == {
        "normalization: algorithms (normalized), gym/hopper, return, final": 1,
        "normalization: algorithms (unnormalized), gym/hopper, return, final": 1,
        "normalization: arms, gym/hopper, return, final": 2,
    }
    # by hand at epoch 3: a2c normalized 130 + s (mean 131), a2c unnormalized 110 + 2 s (mean 112)
    row = final[final["a"] == "a2c (normalized)"].set_index("b").loc["a2c (unnormalized)"]
    assert (row["mean_a"], row["mean_b"], row["difference"], row["epochs"]) == (131.0, 112.0, 19.0, "3")
    t, df, p = hypothesis.welch_test([130, 131, 132], [110, 112, 114])
    assert (row["t"], row["df"], row["p"]) == (pytest.approx(t), pytest.approx(df), pytest.approx(p))


def test_comparisons_skip_constant_and_missing_metrics():
    table = comparisons.comparisons(two_variant_table(), ["normalized", "unnormalized"], alpha=0.05, power=0.8, last_k=2)
    # length is 1000 everywhere (a fixed horizon): nothing to compare; value_estimate is 0 everywhere
    assert not table["metric"].isin(["length", "value_estimate"]).any()
    # trpo has no entropy (NaN, as DDPG and TD3): only a2c's arms are compared on it
    entropy = table[table["metric"] == "entropy"]
    assert set(zip(entropy["a"], entropy["b"])) == {("a2c (normalized)", "a2c (unnormalized)")}


def test_comparisons_holm_within_each_family():
    table = comparisons.comparisons(two_variant_table(), ["normalized", "unnormalized"], alpha=0.05, power=0.8, last_k=2)
    assert table["family"].nunique() > 4
    for _, family in table.groupby("family"):
        assert family["p_holm"].to_numpy() == pytest.approx(hypothesis.holm(family["p"].to_numpy()), nan_ok=True)
        assert (family["family_size"] == np.isfinite(family["p"]).sum()).all()
        assert family[["study", "library", "task", "metric", "window", "kind"]].drop_duplicates().shape[0] == 1
    assert (table["significant"] == (table["p_holm"] < 0.05)).all()
    arms = table[table["family"] == "normalization: arms, gym/hopper, return, final"]
    assert len(arms) == 2 and (arms["p_holm"] >= arms["p"]).all() and (arms["p_holm"] > arms["p"]).any()


def test_comparisons_last_k_window_by_hand():
    table = comparisons.comparisons(two_variant_table(), ["normalized", "unnormalized"], alpha=0.05, power=0.8, last_k=2)
    row = table[(table["metric"] == "return") & (table["window"] == "last 2") & (table["a"] == "trpo (normalized)")].iloc[0]
    # trpo normalized, seed s: (90 + 20 + 3 s + 90 + 30 + 3 s) / 2 = 115 + 3 s -> 115, 118, 121;
    # unnormalized: 85 + s -> 85, 86, 87
    assert row["epochs"] == "2-3" and row["b"] == "trpo (unnormalized)"
    assert (row["mean_a"], row["mean_b"], row["n_a"], row["n_b"]) == (118.0, 86.0, 3, 3)
    assert row["p"] == pytest.approx(stats.ttest_ind([115, 118, 121], [85, 86, 87], equal_var=False).pvalue)


def test_comparisons_contrast_order_and_all_variant_pairs():
    reversed_ = comparisons.comparisons(two_variant_table(), ["unnormalized", "normalized"], 0.05, 0.8, 2)
    arms = reversed_[(reversed_["kind"] == "arms") & (reversed_["metric"] == "return") & (reversed_["window"] == "final")]
    assert set(zip(arms["a"], arms["b"])) == {("a2c (unnormalized)", "a2c (normalized)"), ("trpo (unnormalized)", "trpo (normalized)")}
    assert (arms["difference"] < 0).all()  # unnormalized is lower in the toy: the sign follows the order
    # without a contrast every pair of an algorithm's variants, in the table's order
    every = comparisons.comparisons(two_variant_table(), None, 0.05, 0.8, 2)
    arms = every[(every["kind"] == "arms") & (every["metric"] == "return") & (every["window"] == "final")]
    assert set(zip(arms["a"], arms["b"])) == {("a2c (normalized)", "a2c (unnormalized)"), ("trpo (normalized)", "trpo (unnormalized)")}


def test_comparisons_at_the_last_epoch_both_have_reached():
    # trpo unnormalized stops at epoch 2: its pairs are made at epoch 2, the others at 3
    table = comparisons.comparisons(two_variant_table({("trpo", "unnormalized"): 2}), ["normalized", "unnormalized"], 0.05, 0.8, 2)
    final = table[(table["metric"] == "return") & (table["window"] == "final")].set_index(["a", "b"])
    assert final.loc[("trpo (normalized)", "trpo (unnormalized)"), "epochs"] == "2"
    assert final.loc[("a2c (unnormalized)", "trpo (unnormalized)"), "epochs"] == "2"
    assert final.loc[("a2c (normalized)", "trpo (normalized)"), "epochs"] == "3"
    # at epoch 2: trpo normalized 110 + 3 s (mean 113) against trpo unnormalized 80 + s (mean 81)
    assert final.loc[("trpo (normalized)", "trpo (unnormalized)"), "difference"] == pytest.approx(32.0)


def test_comparisons_in_a_one_variant_study():
    # The general study: one variant per algorithm and environment (a2c normalized, sac default):
    # the pair is made across them and the arms are named by the algorithm alone.
    rows = [
        ("general", "gym/hopper", algo, variant, seed, epoch, {"return": base + epoch + seed * spread})
        for algo, variant, base, spread in (("a2c", "normalized", 10.0, 1.0), ("sac", "default", 20.0, 2.0))
        for seed in range(4)
        for epoch in range(3)
    ]
    table = comparisons.comparisons(seed_table(rows), None, 0.05, 0.8, 2)
    assert sorted(zip(table["kind"], table["a"], table["b"], table["window"])) == [
        ("algorithms", "a2c", "sac", "final"),
        ("algorithms", "a2c", "sac", "last 2"),
    ]
    assert set(table["family"]) == {"general: algorithms, gym/hopper, return, final", "general: algorithms, gym/hopper, return, last 2"}
    final = table[table["window"] == "final"].iloc[0]
    # epoch 2: a2c 12 + s (mean 13.5), sac 22 + 2 s (mean 25)
    assert (final["mean_a"], final["mean_b"], final["difference"]) == (13.5, 25.0, -11.5)
    assert final["p_holm"] == final["p"]  # a family of one


# --- normalized scores and their aggregates --------------------------------------------------

REFERENCE = {"gym/hopper": {"score": 1025.0}, "dmc/cheetah": {"score": 1010.0}}


def scores_toy():
    """2 environments x sac, td3 x 2 seeds at epochs 0 and 2, and a third td3 seed on
    dmc/cheetah that only has epoch 0."""
    returns = {  # (environment, algo, seed): (return at epoch 0, at epoch 2)
        ("gym/hopper", "sac", 0): (10, 125),
        ("gym/hopper", "sac", 1): (20, 225),
        ("gym/hopper", "td3", 0): (30, 175),
        ("gym/hopper", "td3", 1): (40, 1025),
        ("dmc/cheetah", "sac", 0): (0, 110),
        ("dmc/cheetah", "sac", 1): (10, 60),
        ("dmc/cheetah", "td3", 0): (0, 310),
        ("dmc/cheetah", "td3", 1): (10, 1010),
    }
    rows = [
        ("general", env, algo, "default", seed, epoch, {"return": float(value)})
        for (env, algo, seed), pair in returns.items()
        for epoch, value in zip((0, 2), pair)
    ]
    rows.append(("general", "dmc/cheetah", "td3", "default", 2, 0, {"return": 30.0}))
    return seed_table(rows)


def test_normalized_scores_by_hand():
    scores = score_tables.normalized_scores(scores_toy(), REFERENCE)
    # gym/hopper: R0 = (10 + 20 + 30 + 40) / 4 = 25, R1 = 1025: score = (R - 25) / 1000
    # dmc/cheetah: R0 = (0 + 10 + 0 + 10 + 30) / 5 = 10 (every run at epoch 0, the one that stops
    # there too), R1 = 1010: score = (R - 10) / 1000; that run has no final epoch: left out
    by_run = scores.set_index(["library", "task", "arm", "seed"])
    assert by_run["r0"].groupby(level=[0, 1]).first().to_dict() == {("dmc", "cheetah"): 10.0, ("gym", "hopper"): 25.0}
    expected = {
        ("gym", "hopper", "sac", 0): 0.1,
        ("gym", "hopper", "sac", 1): 0.2,
        ("gym", "hopper", "td3", 0): 0.15,
        ("gym", "hopper", "td3", 1): 1.0,
        ("dmc", "cheetah", "sac", 0): 0.1,
        ("dmc", "cheetah", "sac", 1): 0.05,
        ("dmc", "cheetah", "td3", 0): 0.3,
        ("dmc", "cheetah", "td3", 1): 1.0,
    }
    assert set(by_run.index) == set(expected)
    for key, score in expected.items():
        assert by_run.loc[key, "score"] == pytest.approx(score), key
    assert (scores["epoch"] == 2).all() and list(scores.columns) == [
        "study",
        "library",
        "task",
        "algo",
        "variant",
        "arm",
        "seed",
        "epoch",
        "return",
        "r0",
        "r1",
        "score",
    ]


def test_score_intervals_and_improvement_on_the_toy():
    scores = score_tables.normalized_scores(scores_toy(), REFERENCE)
    intervals = score_tables.score_intervals(scores, resamples=200, seed=0)
    assert set(intervals["scope"]) == {"gym", "dmc", "all libraries"}
    both = intervals[(intervals["scope"] == "all libraries") & (intervals["arm"] == "sac")].set_index("statistic")
    # sac pooled over both tasks: 0.1, 0.05 (dmc) and 0.1, 0.2 (gym): mean 0.1125, median 0.1
    assert both.loc["mean", "value"] == pytest.approx(0.1125) and both.loc["median", "value"] == pytest.approx(0.1)
    assert both.loc["optimality gap", "value"] == pytest.approx(1 - 0.1125)
    assert (both["tasks"] == 2).all() and (both["runs"] == 4).all()
    assert (both["low"] <= both["value"] + 1e-12).all() and (both["value"] <= both["high"] + 1e-12).all()
    # P(sac > td3): gym: only 0.2 > 0.15 of 4 pairs -> 1/4; dmc: none -> 0; mean 1/8
    improvement = score_tables.improvement(scores, resamples=200, seed=0).set_index("scope")
    assert improvement.loc["all libraries", "probability"] == pytest.approx(0.125)
    assert improvement.loc["gym", "probability"] == pytest.approx(0.25)
    assert (improvement.loc["all libraries", "x"], improvement.loc["all libraries", "tasks"]) == ("sac", 2)


def test_improvement_only_on_shared_tasks():
    # partial results: sac has reached the final epoch only on gym/hopper, td3 only on dmc/cheetah.
    # No task to compare them on: no row (and no error); where they share one, only that one counts.
    scores = score_tables.normalized_scores(scores_toy(), REFERENCE)
    apart = scores[((scores["arm"] == "sac") & (scores["library"] == "gym")) | ((scores["arm"] == "td3") & (scores["library"] == "dmc"))]
    assert len(score_tables.improvement(apart, resamples=50, seed=0)) == 0
    one_shared = scores[~((scores["arm"] == "td3") & (scores["library"] == "gym"))]
    table = score_tables.improvement(one_shared, resamples=50, seed=0).set_index("scope")
    assert table.loc["all libraries", "tasks"] == 1 and table.loc["all libraries", "probability"] == pytest.approx(0.0)


def test_profiles_on_the_toy():
    scores = score_tables.normalized_scores(scores_toy(), REFERENCE)
    profiles = score_tables.profiles(scores, resamples=200, seed=0)
    taus = score_tables.profile_taus(scores)
    assert taus[0] == 0.0 and taus[-1] == 1.0  # scores within [0, 1]: the profile spans [0, 1]
    td3 = profiles[(profiles["scope"] == "all libraries") & (profiles["arm"] == "td3")].set_index("tau")
    # td3 scores: gym 0.15, 1.0; dmc 0.3, 1.0. Above 0.5: 1/2 on each task -> 0.5; above 0: 1
    assert td3.loc[0.0, "fraction"] == pytest.approx(1.0)
    assert td3["fraction"].iloc[np.argmin(abs(taus - 0.5))] == pytest.approx(0.5)
    assert td3.loc[1.0, "fraction"] == pytest.approx(0.0)  # nothing above 1.0


def test_rankings_by_hand():
    # mean return per environment (two runs each): rank 1 the highest, ties share the mean rank
    means = {
        "gym/hopper": {"a": 10, "b": 20, "c": 30},  # ranks a 3, b 2, c 1
        "gym/walker": {"a": 5, "b": 5, "c": 1},  # a 1.5, b 1.5, c 3
        "dmc/cheetah": {"a": 100, "b": 50, "c": 75},
    }  # a 1, b 3, c 2
    rows = [
        {"study": "general", "library": env.split("/")[0], "task": env.split("/")[1], "arm": arm, "return": mean + offset}
        for env, by_arm in means.items()
        for arm, mean in by_arm.items()
        for offset in (-1.0, 1.0)
    ]
    table = score_tables.rankings(pd.DataFrame(rows)).set_index("arm")
    assert table.loc["a", ["gym/hopper", "gym/walker", "dmc/cheetah"]].tolist() == [3.0, 1.5, 1.0]
    assert table.loc["b", ["gym/hopper", "gym/walker", "dmc/cheetah"]].tolist() == [2.0, 1.5, 3.0]
    # per library: gym a (3 + 1.5) / 2 = 2.25, b 1.75, c 2; dmc a 1, b 3, c 2
    assert table["mean rank: gym"].to_dict() == {"a": 2.25, "b": 1.75, "c": 2.0}
    assert table["mean rank: dmc"].to_dict() == {"a": 1.0, "b": 3.0, "c": 2.0}
    # over all: a 5.5 / 3, b 6.5 / 3, c 6 / 3; sorted by it
    assert table["mean rank: all"].to_numpy() == pytest.approx([5.5 / 3, 2.0, 6.5 / 3])
    assert table.index.tolist() == ["a", "c", "b"]


def test_a_contender_is_set_against_every_other_algorithm_in_its_own_holm_family():
    arms = [("a2c", "normalized"), ("sac", "default"), ("tqc", "default"), ("crossq", "default")]
    pairs = comparisons.pairs_of(arms, None, contenders=["tqc", "crossq"])
    assert [(kind, group, a[0], b[0]) for kind, group, a, b in pairs] == [
        ("algorithms", "", "tqc", "crossq"),  # the contenders against each other
        ("contender", "tqc", "tqc", "a2c"),
        ("contender", "tqc", "tqc", "sac"),
        ("contender", "crossq", "crossq", "a2c"),
        ("contender", "crossq", "crossq", "sac"),
    ]  # a2c against sac is its own studies' comparison, not repeated here
    base = {"a2c": 10.0, "sac": 30.0, "tqc": 60.0, "crossq": 20.0}
    rows = [
        ("contenders", "gym/hopper", algo, variant, seed, epoch, {"return": base[algo] + 7 * seed + 5 * epoch * (algo != "a2c")})
        for algo, variant in arms
        for seed in range(3)
        for epoch in (0, 1)
    ]
    table = comparisons.comparisons(seed_table(rows), None, 0.05, 0.8, 1, contenders=["tqc", "crossq"])
    final = table[(table["metric"] == "return") & (table["window"] == "final")]
    tqc = final[final["family"] == "contenders: contender (tqc), gym/hopper, return, final"]
    assert tqc["b"].tolist() == ["a2c", "sac"]
    assert (tqc["family_size"] == 2).all()
    assert tqc["p_holm"].tolist() == pytest.approx(hypothesis.holm(tqc["p"].to_numpy()))
    # by hand: at epoch 1 the means over seeds 0-2 are tqc 60 + 5 + 7, a2c 10 + 7, sac 30 + 5 + 7
    assert tqc["difference"].tolist() == pytest.approx([72.0 - 17.0, 72.0 - 42.0])
    by_hand = stats.ttest_ind(60 + 5 + 7 * np.arange(3), 10 + 7 * np.arange(3), equal_var=False).pvalue
    assert tqc["p"].iloc[0] == pytest.approx(by_hand)
