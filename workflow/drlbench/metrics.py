"""Small pure functions over arrays for the protocol's metrics and intervals (Section 3.1)."""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd
from scipy import stats

from drlbench.config import LABELS, METRICS


def discounted_return(rewards: Sequence[float], gamma: float) -> float:
    """G = sum_t gamma^t r_t over one episode's rewards r_0..r_T (shape (T+1,))."""
    rewards = np.asarray(rewards, dtype=np.float64)
    return float(np.sum(rewards * gamma ** np.arange(len(rewards))))


def episodes_within_budget(lengths: Sequence[int], budget: int) -> int:
    """How many episodes count: the largest n with sum(lengths[:n]) <= budget.

    lengths: (N,) episode lengths in index order. The episodes that complete within the step
    budget count; the one cut off by it, and all after it, do not.
    """
    return int(np.searchsorted(np.cumsum(lengths), budget, side="right"))


def t_interval(values: Sequence[float], confidence: float = 0.95) -> tuple[int, float, float, float, float]:
    """(n, mean, s, low, high) of the Student-t interval x_bar -/+ t_{n-1} s / sqrt(n).

    values: (n,) one number per seed; NaN entries are left out. s is the sample standard
    deviation (ddof=1) and t_{n-1} the two-sided critical value with n-1 degrees of freedom.
    With n < 2 the spread and the bounds are NaN.
    """
    x = np.asarray(values, dtype=np.float64)
    x = x[~np.isnan(x)]
    n = len(x)
    if n == 0:
        return 0, float("nan"), float("nan"), float("nan"), float("nan")
    mean = float(x.mean())
    if n < 2:
        return n, mean, float("nan"), float("nan"), float("nan")
    s = float(x.std(ddof=1))
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1)) * s / np.sqrt(n)
    return n, mean, s, mean - half, mean + half


def welch_interval(n_a: int, mean_a: float, s_a: float, n_b: int, mean_b: float, s_b: float,
                   confidence: float = 0.95) -> tuple[float, float, float, float]:
    """(d, low, high, df): Welch's Student-t interval for the difference of two independent means,
    d = mean_a - mean_b -/+ t_df sqrt(s_a^2 / n_a + s_b^2 / n_b), with the Welch-Satterthwaite
    degrees of freedom df = (v_a + v_b)^2 / (v_a^2 / (n_a - 1) + v_b^2 / (n_b - 1)), v = s^2 / n.

    From each group's seed count, mean and sample standard deviation (ddof=1), as `aggregate`
    rows hold them. With fewer than 2 seeds in a group the bounds are NaN."""
    d = mean_a - mean_b
    if n_a < 2 or n_b < 2:
        return d, float("nan"), float("nan"), float("nan")
    v_a, v_b = s_a**2 / n_a, s_b**2 / n_b
    if v_a + v_b == 0:
        return d, d, d, float("inf")
    df = (v_a + v_b) ** 2 / (v_a**2 / (n_a - 1) + v_b**2 / (n_b - 1))
    half = float(stats.t.ppf(0.5 + confidence / 2, df)) * np.sqrt(v_a + v_b)
    return d, d - half, d + half, float(df)


GROUP = [*(column for column in LABELS if column != "seed"), "epoch"]


def seed_means(episodes: pd.DataFrame) -> pd.DataFrame:
    """Per (run, epoch): the mean of each metric over the counted episodes. Columns: GROUP +
    seed + timesteps + episodes + METRICS. Entropy is NaN where the policy has none."""
    frame = episodes.astype({metric: "float64" for metric in METRICS})
    grouped = frame.groupby(GROUP + ["seed"], sort=True, observed=True)
    means = grouped[list(METRICS)].mean()
    means["timesteps"] = grouped["timesteps"].first()
    means["episodes"] = grouped.size()
    return means.reset_index()


def aggregate(episodes: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """One row per (study, library, task, algo, variant, epoch, metric): n (seeds), mean, std,
    ci_low, ci_high of the per-seed means. A metric a policy does not have (entropy of DDPG and
    TD3) gets no rows."""
    per_seed = seed_means(episodes)
    rows = []
    for key, group in per_seed.groupby(GROUP, sort=True, observed=True):
        for metric in METRICS:
            n, mean, std, low, high = t_interval(group[metric].to_numpy(), confidence)
            if n == 0:
                continue
            rows.append(dict(zip(GROUP, key)) | {
                "timesteps": int(group["timesteps"].iloc[0]),
                "metric": metric, "n": n, "mean": mean, "std": std, "ci_low": low, "ci_high": high,
            })
    return pd.DataFrame(rows, columns=[*GROUP, "timesteps", "metric", "n", "mean", "std", "ci_low", "ci_high"])

