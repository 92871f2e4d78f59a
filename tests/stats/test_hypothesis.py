"""drlbench.stats against scipy and hand-worked numbers: Welch's and the one-sample t-test,
Holm's correction, effect size, power and seeds needed (Cohen 1988), IQM and the other score
aggregates, the stratified bootstrap, probability of improvement and performance profiles."""

import math

import numpy as np
import pytest
from scipy import stats

from drlbench.analysis.comparisons import compare
from drlbench.stats import hypothesis, scoring
from drlbench.stats.intervals import welch_interval

# Fixed samples of unequal size and spread (Welch's df is then not n_a + n_b - 2).
A = np.array([2.1, 3.4, 1.9, 5.0, 4.2])
B = np.array([1.0, 0.5, 2.2, 1.7])
C = np.array([10.3, -4.0, 7.7, 0.2, 12.9, 3.3, -1.5])


# --- Welch's test and the one-sample test ----------------------------------------------------


@pytest.mark.parametrize("a, b", [(A, B), (B, A), (A, C), (C, B)])
def test_welch_test_matches_scipy(a, b):
    expected = stats.ttest_ind(a, b, equal_var=False)
    t, df, p = hypothesis.welch_test(a, b)
    assert (t, df, p) == (pytest.approx(expected.statistic), pytest.approx(expected.df), pytest.approx(expected.pvalue))


def test_welch_test_by_hand():
    # t = (mean_a - mean_b) / sqrt(v_a + v_b), v = s^2 / n; Welch-Satterthwaite
    # df = (v_a + v_b)^2 / (v_a^2 / (n_a - 1) + v_b^2 / (n_b - 1)); p = 2 P(T_df > |t|).
    v_a, v_b = A.var(ddof=1) / len(A), B.var(ddof=1) / len(B)
    t = (A.mean() - B.mean()) / math.sqrt(v_a + v_b)
    df = (v_a + v_b) ** 2 / (v_a**2 / (len(A) - 1) + v_b**2 / (len(B) - 1))
    got_t, got_df, got_p = hypothesis.welch_test(A, B)
    assert got_t == pytest.approx(t) and got_df == pytest.approx(df)
    assert got_p == pytest.approx(2 * stats.t.sf(abs(t), df))
    assert len(A) + len(B) - 2 - got_df > 0.5  # unequal spreads: fewer df than the pooled test's 7


def test_welch_test_is_antisymmetric():
    t, df, p = hypothesis.welch_test(A, B)
    assert hypothesis.welch_test(B, A) == (pytest.approx(-t), pytest.approx(df), pytest.approx(p))


@pytest.mark.parametrize(
    "a, b",
    [([1.0], [1.0, 2.0]), ([1.0, 2.0], [3.0]), ([], [1.0, 2.0]), ([1.0, np.nan, 2.0], [1.0, 2.0]), ([1.0, 2.0], [np.inf, 2.0]), ([1.0, 1.0], [1.0, 1.0])],
)
@pytest.mark.filterwarnings("ignore:Precision loss:RuntimeWarning")  # scipy, on constant samples
def test_welch_test_undefined_is_nan(a, b):
    # n < 2 on a side, a non-finite value, or both samples the same constant (t = 0/0): no test.
    assert all(math.isnan(v) for v in (hypothesis.welch_test(a, b)[0], hypothesis.welch_test(a, b)[2]))


@pytest.mark.filterwarnings("ignore:Precision loss:RuntimeWarning")
def test_welch_test_of_two_different_constants():
    # No spread at all and different means: t = d / 0 is infinite and p = 0 (scipy's convention).
    t, _, p = hypothesis.welch_test([1.0, 1.0, 1.0], [2.0, 2.0])
    assert t == -math.inf and p == 0.0


@pytest.mark.parametrize("x", [A, B - 1.5, C, np.array([0.3, -0.1])])
def test_one_sample_test_matches_scipy_and_hand(x):
    expected = stats.ttest_1samp(x, 0.0)
    t, df, p = hypothesis.one_sample_test(x)
    assert (t, df, p) == (pytest.approx(expected.statistic), pytest.approx(expected.df), pytest.approx(expected.pvalue))
    # By hand: t = mean / (s / sqrt(n)), df = n - 1
    assert t == pytest.approx(x.mean() / (x.std(ddof=1) / math.sqrt(len(x)))) and df == len(x) - 1


@pytest.mark.parametrize("x", [[1.0], [], [1.0, np.nan], [np.inf, 1.0], [0.0, 0.0]])
def test_one_sample_test_undefined_is_nan(x):
    assert math.isnan(hypothesis.one_sample_test(x)[2])


def test_effect_size_by_hand():
    # Cohen's d with the mean of the two variances: (mean_a - mean_b) / sqrt((s_a^2 + s_b^2) / 2)
    # A: mean 16.6 / 5 = 3.32, squared deviations 1.4884 + 0.0064 + 2.0164 + 2.8224 + 0.7744 = 7.108,
    # s^2 = 7.108 / 4 = 1.777; B: mean 1.35, squared deviations 2 (0.35^2 + 0.85^2) = 1.69, s^2 = 1.69 / 3
    assert A.mean() == pytest.approx(3.32) and A.var(ddof=1) == pytest.approx(1.777)
    assert B.mean() == pytest.approx(1.35) and B.var(ddof=1) == pytest.approx(1.69 / 3)
    assert hypothesis.effect_size(A, B) == pytest.approx((3.32 - 1.35) / math.sqrt((1.777 + 1.69 / 3) / 2))
    assert hypothesis.effect_size(B, A) == pytest.approx(-hypothesis.effect_size(A, B))
    assert math.isnan(hypothesis.effect_size([1.0], B))


def test_compare_interval_is_welchs():
    # analysis.compare: its interval is metrics.welch_interval's, which is scipy's Welch interval
    # of mean_a - mean_b, and it contains the difference; t, df, p are welch_test's.
    result = compare(A, B)
    d, low, high, _ = welch_interval(len(A), A.mean(), A.std(ddof=1), len(B), B.mean(), B.std(ddof=1))
    scipy_interval = stats.ttest_ind(A, B, equal_var=False).confidence_interval(0.95)
    assert result["difference"] == pytest.approx(A.mean() - B.mean()) == pytest.approx(d)
    assert (result["ci_low"], result["ci_high"]) == (pytest.approx(low), pytest.approx(high))
    assert (low, high) == (pytest.approx(scipy_interval.low), pytest.approx(scipy_interval.high))
    assert result["ci_low"] < result["difference"] < result["ci_high"]
    assert (result["t"], result["df"], result["p"]) == tuple(pytest.approx(v) for v in hypothesis.welch_test(A, B))
    assert (result["n_a"], result["n_b"], result["s_a"]) == (5, 4, pytest.approx(math.sqrt(1.777)))
    assert result["effect_size"] == pytest.approx(hypothesis.effect_size(A, B))


def test_compare_with_one_seed_has_no_interval():
    result = compare(np.array([1.0]), B)
    assert result["difference"] == pytest.approx(1.0 - 1.35)
    assert all(math.isnan(result[k]) for k in ("ci_low", "ci_high", "t", "p"))


# --- Holm's correction -----------------------------------------------------------------------


def test_holm_hand_worked():
    # sorted 0.005, 0.01, 0.03, 0.04, times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04; the running
    # maximum makes the last 0.06 (a larger p never gets a smaller adjusted value); mapped back
    # to the input order.
    assert hypothesis.holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_holm_running_maximum_and_clipping():
    # 0.02 * 2 = 0.04 > 0.021 * 1: the second becomes 0.04, not 0.021
    assert hypothesis.holm([0.021, 0.02]) == pytest.approx([0.04, 0.04])
    # 0.3 * 3 = 0.9; 0.6 * 2 = 1.2 -> 1; 0.7 * 1 = 0.7 -> running max 1
    assert hypothesis.holm([0.6, 0.7, 0.3]) == pytest.approx([1.0, 1.0, 0.9])
    assert hypothesis.holm([0.9, 0.8]).max() == 1.0


def test_holm_ignores_nan():
    # m = 2, not 3: NaN (a test that could not be made) does not count and stays NaN
    adjusted = hypothesis.holm([0.01, np.nan, 0.04])
    assert math.isnan(adjusted[1]) and adjusted[[0, 2]] == pytest.approx([0.02, 0.04])
    assert np.isnan(hypothesis.holm([np.nan, np.nan])).all()
    assert hypothesis.holm([]).shape == (0,)
    assert hypothesis.holm([0.03]) == pytest.approx([0.03])  # a family of one: unchanged


def test_holm_bounds():
    # Holm is between the raw p-values and Bonferroni's m p (clipped at 1)
    p = np.array([0.001, 0.2, 0.013, 0.04, 0.5, 0.011])
    adjusted = hypothesis.holm(p)
    assert (adjusted >= p).all() and (adjusted <= np.minimum(1, len(p) * p) + 1e-15).all()
    assert adjusted[np.argmin(p)] == pytest.approx(len(p) * p.min())  # the smallest: Bonferroni


# --- power and seeds needed ------------------------------------------------------------------


@pytest.mark.parametrize("d, n", [(0.5, 64), (0.8, 26), (1.0, 17)])
def test_seeds_needed_cohens_table(d, n):
    # Cohen (1988), Table 2.4.1 (G*Power agrees): two-sided alpha 0.05, power 0.8, equal
    # variances: n per group. With s_a = s_b = 1 the difference is d.
    assert hypothesis.seeds_needed(d, 1.0, 1.0, 0.05, 0.8) == n
    # the same in other units: only the standardized difference matters
    assert hypothesis.seeds_needed(10 * d, 10.0, 10.0, 0.05, 0.8) == n
    assert hypothesis.seeds_needed(-d, 1.0, 1.0, 0.05, 0.8) == n  # two-sided: the sign does not matter
    power_at = hypothesis.power(d, 1.0, 1.0, np.array([n - 1, n]), 0.05)
    assert power_at[1] >= 0.8 > power_at[0]
    # the normal approximation is a lower bound: the t test needs at least 2 (z_0.975 + z_0.8)^2 / d^2
    z = stats.norm.ppf(0.975) + stats.norm.ppf(0.8)
    assert n >= math.ceil(2 * z**2 / d**2)


def test_seeds_needed_one_sample():
    # G*Power, one-sample t test, d = 0.5, two-sided alpha 0.05, power 0.8: n = 34
    assert hypothesis.seeds_needed(0.5, 1.0, None, 0.05, 0.8) == 34
    power_at = hypothesis.power(0.5, 1.0, None, np.array([33, 34]), 0.05)
    assert power_at[1] >= 0.8 > power_at[0]
    z = stats.norm.ppf(0.975) + stats.norm.ppf(0.8)
    assert 34 >= math.ceil(z**2 / 0.5**2)


@pytest.mark.parametrize("difference, s_a, s_b", [(1.0, 0.5, 3.0), (2.0, 1.0, 1.5), (0.3, 0.2, 0.1)])
def test_seeds_needed_is_the_fewest_with_enough_power(difference, s_a, s_b):
    n = int(hypothesis.seeds_needed(difference, s_a, s_b, 0.01, 0.9))
    power_at = hypothesis.power(difference, s_a, s_b, np.array([n - 1, n]), 0.01)
    assert power_at[1] >= 0.9 and (n == 2 or power_at[0] < 0.9)


@pytest.mark.parametrize("difference, s_a, s_b, n", [(5.0, 1.0, 10.0, 4), (3.0, 1.0, 4.0, 6), (2.0, 1.0, 3.0, 8)])
def test_power_with_unequal_spreads_matches_simulated_welch_tests(difference, s_a, s_b, n):
    # Unequal spreads and few seeds, where Welch's df is far below the pooled test's 2n - 2: the
    # noncentral-t power is within 0.012 of the rejection rate of scipy's Welch test on 40000
    # simulated pairs of samples (fixed generator; standard error about 0.0025). With df = 2n - 2
    # it would be 0.02-0.04 too high.
    rng = np.random.default_rng(0)
    a, b = rng.normal(difference, s_a, size=(40000, n)), rng.normal(0.0, s_b, size=(40000, n))
    simulated = np.mean(stats.ttest_ind(a, b, axis=1, equal_var=False).pvalue < 0.05)
    assert hypothesis.power(difference, s_a, s_b, np.array([n]), 0.05)[0] == pytest.approx(simulated, abs=0.012)


def test_power_grows_with_seeds_and_starts_at_alpha():
    power = hypothesis.power(1.0, 1.0, 2.0, np.arange(2, 60), 0.05)
    assert (np.diff(power) > 0).all()
    # no difference: the test rejects at its level
    assert hypothesis.power(0.0, 1.0, 2.0, np.array([10]), 0.05) == pytest.approx([0.05])


def test_seeds_needed_edge_cases():
    assert hypothesis.seeds_needed(0.0, 1.0, 1.0, 0.05, 0.8) == math.inf  # no difference: never
    assert hypothesis.seeds_needed(0.01, 1.0, 1.0, 0.05, 0.8, most=100) == math.inf  # not within `most`
    assert math.isnan(hypothesis.seeds_needed(1.0, 0.0, 0.0, 0.05, 0.8))  # no spread
    assert math.isnan(hypothesis.seeds_needed(1.0, 0.0, None, 0.05, 0.8))
    assert math.isnan(hypothesis.seeds_needed(np.nan, 1.0, 1.0, 0.05, 0.8))
    assert math.isnan(hypothesis.seeds_needed(1.0, 1.0, np.inf, 0.05, 0.8))
    assert hypothesis.seeds_needed(100.0, 1.0, 1.0, 0.05, 0.8) == 2  # at least 2 seeds


def _scalar_search(difference, s_a, s_b, alpha, target, most=hypothesis.MOST_SEEDS):
    """The smallest n in [2, most] with power >= target, by a plain scan (inf if none): the
    reference the vectorized search must equal."""
    for n in range(2, most + 1):
        if hypothesis.power(difference, s_a, s_b, np.array([n]), alpha)[0] >= target:
            return float(n)
    return math.inf


def test_power_has_no_nan_where_scipys_lower_tail_has():
    # nct.cdf(-c, df, nc) is NaN at these (n = 16); the power is then all but 1, and the seeds
    # needed are 9 (a plain scan), not the 58 that a NaN-blind search found.
    args = (-2.3179678804715795, 1.3029965313705383, 0.34527107763455045)
    power = hypothesis.power(*args, np.arange(2, 65), 0.01)
    assert np.isfinite(power).all() and (np.diff(power) >= 0).all()
    assert hypothesis.seeds_needed(*args, 0.01, 0.9) == _scalar_search(*args, 0.01, 0.9, most=64) == 9


def test_seeds_needed_of_an_array_is_each_rows_own():
    rng = np.random.default_rng(3)
    difference = np.concatenate([rng.uniform(-3, 3, 40), [0.0, np.nan, 1.0, 1.0, 0.02]])
    s_a = np.concatenate([rng.uniform(0.2, 3, 40), [1.0, 1.0, 0.0, 1.0, 1.0]])
    s_b = np.concatenate([rng.uniform(0.2, 3, 40), [1.0, 1.0, 0.0, np.inf, 1.0]])
    vector = hypothesis.seeds_needed(difference, s_a, s_b, 0.01, 0.9, most=500)
    assert vector.shape == difference.shape
    rows = [hypothesis.seeds_needed(d, a, b, 0.01, 0.9, most=500) for d, a, b in zip(difference, s_a, s_b)]
    np.testing.assert_array_equal(vector, rows)
    assert vector[40] == math.inf and np.isnan(vector[41:44]).all() and vector[44] == math.inf  # 0.02 needs > 500
    for d, a, b, n in list(zip(difference, s_a, s_b, vector))[:12]:
        assert n == _scalar_search(d, a, b, 0.01, 0.9, most=500)
    one_sample = hypothesis.seeds_needed(difference[:12], s_a[:12], None, 0.05, 0.8)
    np.testing.assert_array_equal(one_sample, [hypothesis.seeds_needed(d, a, None, 0.05, 0.8) for d, a in zip(difference[:12], s_a[:12])])


def test_seeds_needed_takes_a_level_per_row():
    # the claims' sections each have their own level alpha / m: one search, each row at its own
    difference, s_a, s_b = np.array([0.8, -1.5, 2.0, 0.3]), np.array([1.0, 2.0, 0.5, 1.0]), np.array([1.5, 1.0, 0.5, 2.0])
    levels = np.array([0.05, 0.01, 0.0125, 0.05 / 7])
    rows = [hypothesis.seeds_needed(d, a, b, level, 0.8) for d, a, b, level in zip(difference, s_a, s_b, levels)]
    np.testing.assert_array_equal(hypothesis.seeds_needed(difference, s_a, s_b, levels, 0.8), rows)
    np.testing.assert_array_equal(
        hypothesis.seeds_needed(difference, s_a, None, levels, 0.8), [hypothesis.seeds_needed(d, a, None, lv, 0.8) for d, a, lv in zip(difference, s_a, levels)]
    )
    assert len(set(rows)) > 1


def test_holm_within_families_is_holm_of_each():
    rng = np.random.default_rng(8)
    p = rng.uniform(0, 0.2, 60)
    p[[3, 17, 40]] = np.nan
    families = rng.integers(0, 9, 60)
    adjusted = hypothesis.holm_within(p, families)
    for family in np.unique(families):
        np.testing.assert_array_equal(adjusted[families == family], hypothesis.holm(p[families == family]))
    assert hypothesis.holm_within(np.array([]), np.array([], dtype=int)).shape == (0,)


# --- aggregates of normalized scores ---------------------------------------------------------


def test_iqm_by_hand_and_scipy():
    # [1..8]: the middle half is 3, 4, 5, 6 -> 4.5
    assert scoring.iqm(np.arange(1.0, 9.0)) == pytest.approx(4.5)
    x = np.array([0.3, 9.0, -2.0, 1.1, 0.7, 0.5, 4.0, 0.0, 2.2, 1.9, 0.4, 0.6])
    assert scoring.iqm(x) == pytest.approx(stats.trim_mean(x, 0.25))
    assert scoring.iqm(x) == pytest.approx(np.mean(np.sort(x)[3:9]))  # 12 values: drop 3 at each end
    rows = np.stack([x, 2 * x])
    assert scoring.iqm(rows) == pytest.approx([stats.trim_mean(x, 0.25), 2 * stats.trim_mean(x, 0.25)])


def test_optimality_gap_by_hand():
    # max(0, 1 - x): 1, 0.5, 0, 0 (scores above 1 do not make up for others) -> mean 0.375
    assert scoring.optimality_gap(np.array([0.0, 0.5, 1.0, 3.0])) == pytest.approx(0.375)
    assert scoring.optimality_gap(np.array([-1.0, 1.0])) == pytest.approx(1.0)


def test_score_aggregates_pool_the_tasks():
    # pooled and sorted: 0.0, 0.1, 0.4, 0.5, 0.6, 0.9, 1.2, 2.0
    # IQM: mean(0.4, 0.5, 0.6, 0.9) = 0.6; median (0.5 + 0.6) / 2 = 0.55; mean 5.7 / 8 = 0.7125;
    # gap: (0.9 + 0.1 + 0 + 0.6 + 1.0 + 0 + 0.4 + 0.5) / 8 = 0.4375 (in input order)
    first, second = np.array([0.1, 0.9, 1.2, 0.4]), np.array([0.0, 2.0, 0.6, 0.5])
    assert scoring.score_aggregates(first, second) == pytest.approx([0.6, 0.55, 0.7125, 0.4375])
    assert scoring.AGGREGATES == ("IQM", "median", "mean", "optimality gap")


def test_probability_of_improvement_is_mann_whitney():
    # per task U / (n_x n_y) (ties count 1/2), averaged over tasks with equal weight
    xs = [np.array([1.0, 2.0, 3.0]), np.array([0.1, 0.2])]
    ys = [np.array([2.0, 2.0, 0.5, 4.0]), np.array([0.3, 0.0, 0.2])]
    expected = np.mean([stats.mannwhitneyu(x, y).statistic / (len(x) * len(y)) for x, y in zip(xs, ys)])
    assert scoring.probability_of_improvement(*xs, *ys) == pytest.approx(expected)
    # by hand: task 1: x=1 beats 0.5 (1); x=2 beats 0.5, ties 2, 2 (2); x=3 beats 2, 2, 0.5 (3) -> 6/12;
    # task 2: 0.1 beats 0.0 (1); 0.2 beats 0.0, ties 0.2 (1.5) -> 2.5/6
    assert expected == pytest.approx((6 / 12 + 2.5 / 6) / 2)
    # P(X > Y) + P(Y > X) = 1
    assert scoring.probability_of_improvement(*ys, *xs) == pytest.approx(1 - expected)


def test_performance_profile_by_hand():
    # task 1 [0.2, 0.6, 1.0]: above 0, 0.5, 1: 3/3, 2/3, 0; task 2 [0.5, 1.5]: 1, 1/2 (0.5 is not
    # above 0.5), 1/2. Mean over tasks: 1, 7/12, 1/4.
    profile = scoring.performance_profile(np.array([0.0, 0.5, 1.0]))
    got = profile(np.array([0.2, 0.6, 1.0]), np.array([0.5, 1.5]))
    assert got == pytest.approx([1.0, 7 / 12, 0.25])
    # vectorized as the bootstrap calls it: a leading batch axis
    batched = profile(np.array([[0.2, 0.6, 1.0], [2.0, 2.0, 2.0]]), np.array([[0.5, 1.5], [0.5, 1.5]]))
    assert batched.shape == (3, 2) and batched[:, 1] == pytest.approx([1.0, 0.75, 0.75])


# --- the stratified bootstrap ----------------------------------------------------------------


def test_stratified_interval_hand_checked():
    # Tasks [0, 1] and [10, 10], statistic: the pooled mean. Each stratified resample draws two
    # runs from the first task (a1, a2 in {0, 1}) and two 10s, so its mean is (a1 + a2 + 20) / 4:
    # 5, 5.25 or 5.5 with probability 1/4, 1/2, 1/4. The 2.5% and 97.5% percentiles are 5 and
    # 5.5 exactly (each end holds ~25% of the resamples).
    samples = [np.array([0.0, 1.0]), np.array([10.0, 10.0])]
    value, low, high = scoring.stratified_interval(scoring.score_aggregates, samples, 2000, seed=0)
    assert value[2] == pytest.approx(5.25)
    assert (low[2], high[2]) == (pytest.approx(5.0), pytest.approx(5.5))
    # Pooling both tasks into one sample of 4 and bootstrapping that mixes the tasks: a resample
    # of four draws from {0, 1} alone has probability 1/16 > 2.5% (mean <= 1), and four 10s too
    # (mean 10), so that interval reaches at least from 1 to 10.
    pooled = stats.bootstrap((np.concatenate(samples),), np.mean, n_resamples=2000, method="percentile", rng=np.random.default_rng(0)).confidence_interval
    assert pooled.low <= 1.0 and pooled.high == pytest.approx(10.0)
    assert pooled.high - pooled.low > 10 * (high[2] - low[2])


def test_stratified_interval_is_deterministic():
    rng = np.random.default_rng(5)
    samples = [rng.normal(size=6), rng.normal(1.0, size=4), rng.normal(0.5, size=5)]
    first = scoring.stratified_interval(scoring.score_aggregates, samples, 500, seed=3)
    again = scoring.stratified_interval(scoring.score_aggregates, samples, 500, seed=3)
    for x, y in zip(first, again):
        np.testing.assert_array_equal(x, y)
    value, low, high = first
    assert value.shape == low.shape == high.shape == (4,)
    assert (low <= value).all() and (value <= high).all()
    other = scoring.stratified_interval(scoring.score_aggregates, samples, 500, seed=4)
    assert not np.array_equal(first[1], other[1])  # the seed is what fixes the resamples


def test_stratified_interval_needs_two_runs_per_task():
    # a task with 1 run: the value, but no interval
    value, low, high = scoring.stratified_interval(scoring.score_aggregates, [np.array([0.2, 0.4]), np.array([1.0])], 200, seed=0)
    # pooled 0.2, 0.4, 1.0: a 25% cut of 3 values drops none (IQM = mean 1.6 / 3), median 0.4,
    # gap (0.8 + 0.6 + 0) / 3
    assert value == pytest.approx([1.6 / 3, 0.4, 1.6 / 3, 1.4 / 3])
    assert np.isnan(low).all() and np.isnan(high).all()
    value, low, _ = scoring.stratified_interval(scoring.probability_of_improvement, [np.array([1.0, 2.0]), np.array([0.0, np.nan])], 200, seed=0)
    assert math.isnan(float(low))  # a non-finite run: no interval either


def test_stratified_interval_of_probability_of_improvement():
    x, y = np.array([1.0, 2.0, 3.0, 4.0]), np.array([0.0, 0.5, 2.5, 3.5])
    value, low, high = scoring.stratified_interval(scoring.probability_of_improvement, [x, y], 500, seed=0)
    assert float(value) == pytest.approx(stats.mannwhitneyu(x, y).statistic / 16)
    assert 0.0 <= float(low) <= float(value) <= float(high) <= 1.0


def test_welch_degrees_of_freedom_are_one_formula_for_the_test_and_the_interval():
    from drlbench.stats.intervals import welch_df, welch_intervals

    a, b = np.array([1.0, 2.0, 4.0]), np.array([2.0, 2.5, 3.5, 5.0])
    expected = stats.ttest_ind(a, b, equal_var=False).df
    summary = (3, a.mean(), a.std(ddof=1), 4, b.mean(), b.std(ddof=1))
    assert welch_df(a.var(ddof=1) / 3, 3, b.var(ddof=1) / 4, 4) == pytest.approx(expected)
    assert hypothesis.welch_from_summaries(*([x] for x in summary))[1][0] == pytest.approx(expected)
    assert welch_intervals(*([x] for x in summary))[3][0] == pytest.approx(expected)
    # Both spreads zero: 0/0, where the two used to answer inf (interval) and 1 (test); now both 1, as scipy's.
    constant = (3, 1.0, 0.0, 3, 2.0, 0.0)
    assert welch_intervals(*([x] for x in constant))[3][0] == hypothesis.welch_from_summaries(*([x] for x in constant))[1][0] == 1.0


# --- many items in one bootstrap ---------------------------------------------------------------


def _reference_interval(statistic, samples, resamples, seed):
    """One item as the stratified bootstrap over its values: scipy.stats.bootstrap, each task one
    sample (what stratified_intervals must give every item of a batch, to the last bit)."""
    samples = [np.asarray(s, dtype=np.float64) for s in samples]
    value = np.asarray(statistic(*samples))
    if min(map(len, samples)) < 2 or not all(np.isfinite(s).all() for s in samples):
        return value, np.full_like(value, np.nan), np.full_like(value, np.nan)
    interval = stats.bootstrap(
        samples, statistic, n_resamples=resamples, vectorized=True, paired=False, method="percentile", rng=np.random.default_rng(seed)
    ).confidence_interval
    return value, np.asarray(interval.low), np.asarray(interval.high)


def _items(rng, count, sizes, ties):
    """count items of per-task samples of these sizes: normal values of mixed scales, or (ties)
    rounded to one decimal, so that runs tie within and across items."""
    draw = (lambda n: np.round(rng.normal(0.5, 0.6, n), 1)) if ties else (lambda n: rng.normal(0.5, 0.6, n) * 10 ** rng.uniform(-2, 2))
    return [[draw(n) for n in sizes] for _ in range(count)]


@pytest.mark.parametrize("sizes", [(5,), (4, 6, 3), (5,) * 9])  # nine tasks: numpy adds 8 or more values pairwise, not in order
@pytest.mark.parametrize("ties", [False, True])
def test_stratified_intervals_are_each_items_own_bootstrap(sizes, ties):
    rng = np.random.default_rng(len(sizes) + ties)
    arms = _items(rng, 5, sizes, ties)
    arms[1] = arms[1][:-1] + [arms[1][-1][:-1]]  # another task size: another batch, the same draws as alone
    arms[2][0] = arms[2][0].copy()
    arms[2][0][1] = np.nan  # a value not finite: the value, no interval
    taus = np.linspace(-1.0, 2.0, 13)
    pairs = [arms[i] + arms[j] for i, j in [(0, 3), (3, 0), (0, 4), (2, 4), (3, 4)]]
    cases = [
        (scoring.of_values(scoring.score_aggregates), scoring.score_aggregates, arms),
        (scoring.profile_of_positions(taus), scoring.performance_profile(taus), arms),
        (scoring.improvement_of_positions, scoring.probability_of_improvement, pairs),
    ]
    for batched, statistic, items in cases:
        got = scoring.stratified_intervals(batched, items, 300, seed=2)
        for item, result in zip(items, got):
            for mine, reference in zip(result, _reference_interval(statistic, item, 300, 2)):
                np.testing.assert_array_equal(mine, reference)
    assert np.isnan(got[3][1]) and not np.isnan(got[0][1])  # arms[2] has a NaN run: no interval


def test_improvement_of_positions_counts_as_the_ranks_do():
    # U from the counts of a resample's draws against U from scipy's ranks of the values drawn
    rng = np.random.default_rng(4)
    x, y = np.round(rng.normal(size=(3, 7)), 1), np.round(rng.normal(size=(3, 5)), 1)
    positions = (rng.integers(0, 7, (50, 7)), rng.integers(0, 5, (50, 5)))
    got = scoring.improvement_of_positions([x, y])(*positions)
    for b in range(3):
        x_drawn, y_drawn = x[b][positions[0]], y[b][positions[1]]
        ranks = stats.rankdata(np.concatenate([x_drawn, y_drawn], axis=-1), axis=-1)[:, :7].sum(axis=-1)
        np.testing.assert_array_equal(got[b], (ranks - 7 * 8 / 2) / 35)
