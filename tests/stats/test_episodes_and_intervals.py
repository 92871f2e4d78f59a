import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from drlbench.analysis.aggregation import aggregate, seed_means
from drlbench.stats.episodes import discounted_return, episodes_within_budget
from drlbench.stats.intervals import t_interval, t_quantile


def test_discounted_return_by_hand():
    # 1 + 0.5*2 + 0.25*3 = 2.75
    assert discounted_return([1.0, 2.0, 3.0], 0.5) == pytest.approx(2.75)
    assert discounted_return([1.0] * 3, 0.99) == pytest.approx(1 + 0.99 + 0.99**2)
    assert discounted_return([], 0.99) == 0.0


@pytest.mark.parametrize(
    "lengths, budget, counted",
    [
        ([10, 10, 10], 30, 3),  # exactly filling the budget: all complete within it
        ([10, 10, 10], 29, 2),  # the third is cut off at step 29 and does not count
        ([10, 10, 10], 25, 2),
        ([40, 1, 1], 30, 0),  # the first episode alone exceeds the budget
        ([5, 30, 1], 30, 1),  # once one is cut, none after it counts, even a short one
        ([], 30, 0),
    ],
)
def test_budget_prefix_rule(lengths, budget, counted):
    assert episodes_within_budget(lengths, budget) == counted


@pytest.mark.parametrize("values", [[1.0, 2.0, 4.0], [3.5, 3.5, 3.6, 10.0, -2.0], list(np.linspace(-1, 1, 25))])
def test_t_interval_matches_scipy(values):
    n, mean, std, low, high = t_interval(values)
    expected_low, expected_high = stats.t.interval(0.95, len(values) - 1, loc=np.mean(values), scale=stats.sem(values))
    assert n == len(values)
    assert mean == pytest.approx(np.mean(values))
    assert std == pytest.approx(np.std(values, ddof=1))
    assert low == pytest.approx(expected_low)
    assert high == pytest.approx(expected_high)


def test_t_quantile_is_scipys_t_ppf():
    df = np.array([-1.0, 0.0, 0.5, 1.0, 2.0, 3.7, 9.0, 29.0, 1e3, 1e9, np.inf, np.nan])
    for q in (0.025, 0.5, 0.975, 0.995):
        np.testing.assert_array_equal(t_quantile(q, df), stats.t.ppf(q, df))


def test_t_interval_by_hand():
    # x = (1, 2, 3): mean 2, s = 1, t_{0.975, 2} = 4.302652729911275
    _, mean, s, low, high = t_interval([1.0, 2.0, 3.0])
    half = 4.302652729911275 / math.sqrt(3)
    assert (mean, s) == (2.0, 1.0)
    assert (low, high) == (pytest.approx(2 - half), pytest.approx(2 + half))


def test_t_interval_small_samples():
    assert t_interval([5.0])[:2] == (1, 5.0) and math.isnan(t_interval([5.0])[3])
    assert t_interval([])[0] == 0
    # Non-finite values are kept (never dropped): the mean is non-finite, s and the bounds NaN
    n, mean, s, low, high = t_interval([1.0, np.nan, 3.0])
    assert n == 3 and all(math.isnan(v) for v in (mean, s, low, high))
    assert t_interval([1.0, np.inf])[:2] == (2, np.inf) and math.isnan(t_interval([1.0, np.inf])[3])
    assert math.isnan(t_interval([np.inf, -np.inf])[1])


def _episodes():
    rows = []
    # seed 0: epoch 0 returns 1, 3 (mean 2); seed 1: returns 4 (mean 4); seed 2: 6, 6, 9 (mean 7)
    for seed, returns in ((0, [1.0, 3.0]), (1, [4.0]), (2, [6.0, 6.0, 9.0])):
        for episode, value in enumerate(returns):
            rows.append(
                {
                    "study": "s",
                    "library": "gym",
                    "task": "hopper",
                    "algo": "td3",
                    "variant": "default",
                    "seed": seed,
                    "epoch": 0,
                    "timesteps": 0,
                    "episode": episode,
                    "return": value,
                    "discounted_return": value / 2,
                    "length": 10 * (episode + 1),
                    "value_estimate": 1.0,
                    "entropy": None,
                }
            )
    frame = pd.DataFrame(rows)
    frame["entropy"] = frame["entropy"].astype("Float64")
    return frame


def test_interval_is_over_per_seed_means():
    episodes = _episodes()
    means = seed_means(episodes)
    assert means["return"].tolist() == [2.0, 4.0, 7.0]
    assert means["episodes"].tolist() == [2, 1, 3]
    table = aggregate(episodes).set_index("metric")
    row = table.loc["return"]
    _, _, _, low, high = t_interval([2.0, 4.0, 7.0])
    assert (row["n"], row["mean"]) == (3, pytest.approx(13 / 3))
    assert (row["ci_low"], row["ci_high"]) == (pytest.approx(low), pytest.approx(high))
    assert table.loc["length", "mean"] == pytest.approx(np.mean([15.0, 10.0, 20.0]))
    assert "entropy" not in table.index  # TD3 has no entropy: no rows rather than NaN rows


def test_welch_interval_matches_scipy():
    from scipy import stats

    from drlbench.stats.intervals import welch_interval

    rng = np.random.default_rng(4)
    a, b = rng.normal(1.0, 2.0, size=7), rng.normal(0.0, 0.5, size=12)
    d, low, high, df = welch_interval(len(a), a.mean(), a.std(ddof=1), len(b), b.mean(), b.std(ddof=1))
    expected = stats.ttest_ind(a, b, equal_var=False).confidence_interval(0.95)
    assert (low, high) == pytest.approx((expected.low, expected.high))
    assert d == pytest.approx(a.mean() - b.mean())
    assert df == pytest.approx(stats.ttest_ind(a, b, equal_var=False).df)
    assert np.isnan(welch_interval(1, 0.0, float("nan"), 3, 0.0, 1.0)[1])  # one seed: no interval


def test_arms_are_compared_at_the_last_common_epoch():
    from drlbench.analysis.comparisons import comparisons

    rng = np.random.default_rng(7)
    per_seed = {"default": rng.normal(5.0, 1.0, size=4), "sb3": rng.normal(3.0, 2.0, size=5)}
    rows = []
    for variant, values in per_seed.items():
        for epoch in (0, 1) if variant == "sb3" else (0, 1, 2):  # only one arm has reached epoch 2: not compared there
            for seed, value in enumerate(values):
                rows.append(
                    dict(
                        study="port",
                        library="gym",
                        task="hopper",
                        algo="td3",
                        variant=variant,
                        epoch=epoch,
                        seed=seed,
                        **{"return": value + epoch, "length": 1000.0},
                        discounted_return=0.0,
                        value_estimate=0.0,
                        entropy=np.nan,
                    )
                )
    table = comparisons(pd.DataFrame(rows), ["default", "sb3"], alpha=0.05, power=0.8, last_k=1)
    final = table[(table["kind"] == "arms") & (table["window"] == "final")]
    assert list(final["metric"]) == ["return"]  # the same constant length, and J all 0, are left out
    row = final.iloc[0]
    test = stats.ttest_ind(per_seed["default"] + 1, per_seed["sb3"] + 1, equal_var=False)
    expected = test.confidence_interval(0.95)
    assert row["epochs"] == "1" and (row["a"], row["b"]) == ("td3 (default)", "td3 (sb3)")
    assert (row["ci_low"], row["ci_high"]) == pytest.approx((expected.low, expected.high))
    assert row["p"] == pytest.approx(test.pvalue) and row["difference"] == pytest.approx(per_seed["default"].mean() - per_seed["sb3"].mean())


def nonfinite_episodes():
    """td3 (no entropy) and sac, 3 seeds, epochs 0 and 1, value estimate and return by hand:
    at epoch 1, td3 seed 0's value estimates are 1 and inf, its seed 1's returns 4 and NaN; sac
    seed 2's entropy is NaN in one episode. Everything at epoch 0 is finite."""
    values = {0: [1.0, 1.0], 1: [2.0, 2.0], 2: [3.0]}
    rows = []
    for algo in ("td3", "sac"):
        for epoch in (0, 1):
            for seed, seed_values in values.items():
                for episode, value in enumerate(seed_values):
                    row = dict(
                        study="s",
                        library="gym",
                        task="hopper",
                        algo=algo,
                        variant="default",
                        seed=seed,
                        epoch=epoch,
                        timesteps=epoch * 10,
                        episode=episode,
                        **{"return": value + 3},
                        discounted_return=value,
                        length=5,
                        value_estimate=value,
                        entropy=None if algo == "td3" else 0.5,
                    )
                    if epoch == 1 and algo == "td3" and seed == 0 and episode == 1:
                        row["value_estimate"] = np.inf
                    if epoch == 1 and algo == "td3" and seed == 1 and episode == 1:
                        row["return"] = np.nan
                    if epoch == 1 and algo == "sac" and seed == 2:
                        row["entropy"] = np.nan
                    rows.append(row)
    return pd.DataFrame(rows).astype({"entropy": "Float64"})


def test_nonfinite_values_are_kept_and_counted():
    table = aggregate(nonfinite_episodes()).set_index(["algo", "epoch", "metric"])
    value = table.loc[("td3", 1, "value_estimate")]
    assert (value["n"], value["mean"], value["nonfinite_seeds"], value["nonfinite_episodes"]) == (3, np.inf, 1, 1)
    assert np.isnan(value["std"]) and np.isnan(value["ci_low"]) and np.isnan(value["ci_high"])
    returns = table.loc[("td3", 1, "return")]
    assert returns["n"] == 3 and np.isnan(returns["mean"]) and (returns["nonfinite_seeds"], returns["nonfinite_episodes"]) == (1, 1)
    entropy = table.loc[("sac", 1, "entropy")]
    assert entropy["n"] == 3 and np.isnan(entropy["mean"]) and (entropy["nonfinite_seeds"], entropy["nonfinite_episodes"]) == (1, 1)
    assert ("td3", 1, "entropy") not in table.index  # td3 has none: absent, not non-finite
    finite = table.loc[("td3", 0, "value_estimate")]
    assert (finite["mean"], finite["nonfinite_episodes"]) == (pytest.approx(2.0), 0)
    assert table.loc[("td3", 1, "discounted_return"), "mean"] == pytest.approx(2.0)
    assert table["nonfinite_episodes"].sum() == 3


def test_aggregate_of_many_groups_equals_t_interval_per_group():
    """aggregate_seeds works on all groups at once; each row must be t_interval of its group's
    per-seed values (and scipy's t interval), non-finite values and absent metrics included."""
    from drlbench.analysis.aggregation import aggregate_seeds

    rng = np.random.default_rng(3)
    rows = []
    for algo in ("sac", "td3"):
        for epoch in range(4):
            for seed in range(3 + epoch % 2):
                values = {
                    "return": rng.normal(100, 30),
                    "discounted_return": rng.normal(10, 3),
                    "length": 1000.0,
                    "value_estimate": rng.normal(5, 1),
                    "entropy": rng.normal(0, 1) if algo == "sac" else np.nan,
                }
                rows.append(
                    dict(
                        study="general",
                        library="gym",
                        task="hopper",
                        algo=algo,
                        variant="default",
                        epoch=epoch,
                        seed=seed,
                        timesteps=epoch * 10,
                        episodes=2,
                        **values,
                        **{f"{m}_nonfinite": 0 for m in values},
                    )
                )
    per_seed = pd.DataFrame(rows)
    per_seed.loc[5, ["value_estimate", "value_estimate_nonfinite"]] = [np.inf, 1]  # sac, epoch 1
    per_seed.loc[6, ["return", "return_nonfinite"]] = [np.nan, 2]
    table = aggregate_seeds(per_seed).set_index(["algo", "epoch", "metric"])
    assert ("td3", 0, "entropy") not in table.index  # a metric the policy lacks gets no row
    for (algo, epoch), group in per_seed.groupby(["algo", "epoch"]):
        for metric in ("return", "value_estimate", "entropy"):
            if algo == "td3" and metric == "entropy":
                continue
            n, mean, std, low, high = t_interval(group[metric].to_numpy())
            row = table.loc[(algo, epoch, metric)]
            assert row["n"] == n == len(group)
            assert row[["mean", "std", "ci_low", "ci_high"]].to_numpy(float) == pytest.approx([mean, std, low, high], rel=1e-12, nan_ok=True)
            if np.isfinite(group[metric]).all():
                expected = stats.t.interval(0.95, n - 1, loc=group[metric].mean(), scale=stats.sem(group[metric]))
                assert (row["ci_low"], row["ci_high"]) == pytest.approx(expected, rel=1e-12)
            assert row["nonfinite_seeds"] == int((~np.isfinite(group[metric])).sum())
    assert table.loc[("sac", 1, "value_estimate"), "mean"] == np.inf and np.isnan(table.loc[("sac", 1, "value_estimate"), "ci_low"])
    assert np.isnan(table.loc[("sac", 1, "return"), "mean"]) and table.loc[("sac", 1, "return"), "nonfinite_episodes"] == 2


def test_report_numbers_say_what_an_infinity_is():
    """An infinite t (two different constants) prints as inf; only seeds needed beyond the search
    print as '> 10000'."""
    from drlbench.report.format import number, seeds
    from drlbench.stats.hypothesis import MOST_SEEDS

    assert (number(float("inf")), number(float("-inf")), number(float("nan")), number(2.34567)) == ("inf", "-inf", "–", "2.35")
    assert (seeds(float("inf")), seeds(17.0), seeds(float("nan"))) == (f"> {MOST_SEEDS}", "17", "–")
