"""Small pure functions over arrays for comparisons that hold up: Welch's test, Holm's correction,
effect size and the seeds a comparison needs, and the aggregates of normalized scores across tasks
(interquartile mean, median, mean, optimality gap, performance profiles, probability of
improvement) with stratified bootstrap intervals (Agarwal et al. 2021, by scipy: rliable would bring
arch, statsmodels and absl-py into every job; the tests check its IQM against ours).

A "sample" is one value per seed (run) of one arm; "per-task samples" are one such array per task."""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from drlbench.stats.intervals import welch_df

# scipy.stats takes seconds to import: the functions that use it import it, so that the figure and
# report jobs, which import this module for its names, do not pay for it.


def sample_summary(x: Sequence[float]) -> tuple[int, float, float]:
    """(n, mean, standard deviation with ddof=1); NaN where undefined."""
    x = np.asarray(x, dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the mean or deviation of an empty or one-value sample
        return len(x), float(np.mean(x)) if len(x) else float("nan"), float(np.std(x, ddof=1)) if len(x) > 1 else float("nan")


def welch_test(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    """(t, df, p) of Welch's two-sided t-test of mean(a) = mean(b), as scipy.stats.ttest_ind with
    equal_var=False: t = (mean_a - mean_b) / sqrt(s_a^2/n_a + s_b^2/n_b), df by
    Welch-Satterthwaite. a: (n_a,), b: (n_b,), each n >= 2. NaN where undefined (n < 2, a
    non-finite value, or both samples the same constant); two different constants give
    t = +-inf and p = 0 (scipy's convention, with df 1). `welch_from_summaries` for one pair."""
    return tuple(float(x[0]) for x in welch_from_summaries(*([v] for v in (*sample_summary(a), *sample_summary(b)))))


def welch_from_summaries(n_a, mean_a, s_a, n_b, mean_b, s_b) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`welch_test` of many pairs at once from each sample's size, mean and standard deviation
    (ddof=1), all (k,) -> (t, df, p), each (k,): scipy's own formulas (ttest_ind_from_stats, whose
    df is NaN -> 1 where both variances are 0), with p = 2 t.sf(|t|, df). NaN where n < 2 or a
    mean or deviation is not finite (a non-finite value in the sample), as in `welch_test`."""
    from scipy import stats

    n_a, mean_a, s_a, n_b, mean_b, s_b = (np.asarray(x, dtype=np.float64) for x in (n_a, mean_a, s_a, n_b, mean_b, s_b))
    valid = (n_a >= 2) & (n_b >= 2) & np.isfinite(mean_a) & np.isfinite(mean_b) & np.isfinite(s_a) & np.isfinite(s_b)
    with np.errstate(divide="ignore", invalid="ignore"):
        v_a, v_b = s_a**2 / n_a, s_b**2 / n_b
        df = welch_df(v_a, n_a, v_b, n_b)
        t = (mean_a - mean_b) / np.sqrt(v_a + v_b)
        p = 2 * stats.t.sf(np.abs(t), df)
    nan = np.full(valid.shape, np.nan)
    return np.where(valid, t, nan), np.where(valid, df, nan), np.where(valid, p, nan)


def one_sample_test(x: Sequence[float]) -> tuple[float, float, float]:
    """(t, df, p) of the two-sided one-sample t-test of mean(x) = 0 (scipy.stats.ttest_1samp):
    t = mean / (s / sqrt(n)), df = n - 1. x: (n,), n >= 2."""
    from scipy import stats

    x = np.asarray(x, dtype=np.float64)
    if len(x) < 2 or not np.isfinite(x).all():
        return float("nan"), float("nan"), float("nan")
    with np.errstate(divide="ignore", invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        result = stats.ttest_1samp(x, 0.0)
    return float(result.statistic), float(result.df), float(result.pvalue)


def holm(p: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values of one family: with the m finite p-values sorted,
    p_(i) becomes max_{j <= i} min(1, (m - j + 1) p_(j)) (i, j = 1..m). Rejecting where the adjusted
    value is below alpha controls the family-wise error rate at alpha. NaN stays NaN and does not
    count in m. p: (m,) -> (m,)."""
    p = np.asarray(p, dtype=np.float64)
    adjusted = np.full_like(p, np.nan)
    finite = np.flatnonzero(np.isfinite(p))
    order = finite[np.argsort(p[finite], kind="stable")]
    m = len(order)
    scaled = np.minimum(1.0, (m - np.arange(m)) * p[order])
    adjusted[order] = np.maximum.accumulate(scaled) if m else scaled
    return adjusted


def holm_within(p: Sequence[float], groups: Sequence[int]) -> np.ndarray:
    """`holm` within each family at once: p (k,), groups (k,) each p's family as an integer ->
    (k,) adjusted p-values, each family's in its own order as `holm` of it alone."""
    p, groups = np.asarray(p, dtype=np.float64), np.asarray(groups)
    adjusted = np.full_like(p, np.nan)
    order = np.argsort(groups, kind="stable")
    for members in np.split(order, np.flatnonzero(np.diff(groups[order])) + 1):
        adjusted[members] = holm(p[members])
    return adjusted


def effect_sizes(n_a, mean_a, s_a, n_b, mean_b, s_b) -> np.ndarray:
    """`effect_size` from summaries, (k,) -> (k,): (mean_a - mean_b) / sqrt((s_a^2 + s_b^2) / 2),
    NaN where a sample has fewer than 2 values."""
    n_a, mean_a, s_a, n_b, mean_b, s_b = (np.asarray(x, dtype=np.float64) for x in (n_a, mean_a, s_a, n_b, mean_b, s_b))
    with np.errstate(divide="ignore", invalid="ignore"):
        d = (mean_a - mean_b) / np.sqrt((s_a**2 + s_b**2) / 2)
    return np.where((n_a >= 2) & (n_b >= 2), d, np.nan)


def effect_size(a: Sequence[float], b: Sequence[float]) -> float:
    """Cohen's d for unequal variances: (mean_a - mean_b) / sqrt((s_a^2 + s_b^2) / 2), s with
    ddof=1 (the effect size Colas et al. 2019 pair with Welch's test). `effect_sizes` for one pair."""
    return float(effect_sizes(*([v] for v in (*sample_summary(a), *sample_summary(b))))[0])


def power(difference: float, s_a: float, s_b: float | None, n: np.ndarray, alpha) -> np.ndarray:
    """Power of the two-sided t-test at level alpha with n seeds per arm, for a true difference
    `difference` and standard deviations s_a, s_b (s_b None: the one-sample test of a mean with
    standard deviation s_a). The statistic is noncentral t with noncentrality
    |difference| / sqrt(v / n), v = s_a^2 + s_b^2 (or s_a^2), and df = Welch-Satterthwaite's for
    equal n, (n - 1) v^2 / (s_a^4 + s_b^4) (or n - 1). n: (k,) -> (k,)."""
    from scipy import stats

    n = np.asarray(n, dtype=np.float64)
    variance = s_a**2 + (s_b**2 if s_b is not None else 0.0)
    df = welch_df(s_a**2 / n, n, s_b**2 / n, n) if s_b is not None else n - 1
    noncentrality = abs(difference) / np.sqrt(variance / n)
    critical = stats.t.ppf(1 - alpha / 2, df)
    # P(T > c) + P(T < -c); the lower tail as P(-T > c), -T ~ nct(df, -noncentrality): scipy's
    # nct.cdf far in the lower tail is NaN at some df (seeds_needed then searched past the answer).
    return stats.nct.sf(critical, df, noncentrality) + stats.nct.sf(critical, df, -noncentrality)


#: seeds_needed searches no further: inf means more than this.
MOST_SEEDS = 10000


def seeds_needed(difference, s_a, s_b, alpha, target: float, most: int = MOST_SEEDS):
    """The fewest seeds per arm (at least 2) at which the two-sided t-test at level alpha detects
    `difference` with power >= target, taking the observed standard deviations as the true ones
    (`power`). inf where no n up to `most` does (e.g. a zero difference), NaN where the inputs
    are not finite or both spreads are 0.

    difference, s_a, s_b: scalars or (k,) arrays (s_b None: the one-sample test), alpha a scalar
    or (k,) -> a float or (k,). All rows are searched at once, one vectorized power evaluation
    per step: power grows with n, so doubling and then bisecting finds each row's smallest n (a
    row's search is its own: its answer does not depend on the other rows)."""
    scalar = np.ndim(difference) == 0 and np.ndim(s_a) == 0 and np.ndim(s_b) == 0
    d, sa = np.broadcast_arrays(np.atleast_1d(np.asarray(difference, dtype=np.float64)), np.atleast_1d(np.asarray(s_a, dtype=np.float64)))
    sb = None if s_b is None else np.broadcast_to(np.asarray(s_b, dtype=np.float64), d.shape)
    level = np.broadcast_to(np.asarray(alpha, dtype=np.float64), d.shape)
    spread = sa**2 + (sb**2 if sb is not None else 0.0)
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(d) & np.isfinite(sa) & (np.isfinite(sb) if sb is not None else True) & (spread > 0)
    needed = np.where(valid & (d == 0), np.inf, np.nan)
    rows = np.flatnonzero(valid & (d != 0))
    if len(rows):
        d, sa, sb, level = d[rows], sa[rows], (sb[rows] if sb is not None else None), level[rows]

        def enough(n: np.ndarray, where: np.ndarray) -> np.ndarray:
            return power(d[where], sa[where], sb[where] if sb is not None else None, n, level[where]) >= target

        # Double n until it is enough (the scalar search's steps: scipy's nct is NaN far beyond
        # the n needed, so n is never taken larger than that), then bisect below it.
        high = np.full(len(rows), 2)
        met = enough(high, np.ones(len(rows), dtype=bool))
        growing = ~met & (high < most)
        while growing.any():
            high[growing] = np.minimum(2 * high[growing], most)
            met[growing] = enough(high[growing], growing)
            growing = ~met & (high < most)
        low = np.maximum(2, high // 2)
        at_low = met & enough(low, np.ones(len(rows), dtype=bool))
        searching = met & ~at_low  # invariant: power(low) < target <= power(high)
        while (searching & (high - low > 1)).any():
            where = searching & (high - low > 1)
            middle = (low[where] + high[where]) // 2
            fits = enough(middle, where)
            high[where], low[where] = np.where(fits, middle, high[where]), np.where(fits, low[where], middle)
        needed[rows] = np.where(at_low, low, np.where(met, high, np.inf))
    return float(needed[0]) if scalar else needed
