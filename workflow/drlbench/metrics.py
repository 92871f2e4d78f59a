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

    values: (n,) one number per seed, every one counted: a non-finite value (inf or NaN, e.g. an
    exploding value estimate) is never dropped, so the mean is then inf, -inf or NaN and s and
    the bounds NaN. s is the sample standard deviation (ddof=1) and t_{n-1} the two-sided
    critical value with n-1 degrees of freedom. With n < 2 the spread and the bounds are NaN.
    """
    x = np.asarray(values, dtype=np.float64)
    n = len(x)
    if n == 0:
        return 0, float("nan"), float("nan"), float("nan"), float("nan")
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        mean = float(x.mean())
        if n < 2 or not np.isfinite(x).all():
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
    rows hold them. With fewer than 2 seeds in a group the bounds are NaN; with no spread in
    either, both bounds are d (df inf)."""
    return tuple(float(x[0]) for x in welch_intervals(*([x] for x in (n_a, mean_a, s_a, n_b, mean_b, s_b)), confidence))


def welch_intervals(n_a, mean_a, s_a, n_b, mean_b, s_b, confidence: float = 0.95) -> tuple[np.ndarray, ...]:
    """`welch_interval` of many pairs at once: each argument (k,) -> (d, low, high, df), each (k,)."""
    n_a, mean_a, s_a, n_b, mean_b, s_b = (np.asarray(x, dtype=np.float64) for x in (n_a, mean_a, s_a, n_b, mean_b, s_b))
    d = mean_a - mean_b
    with np.errstate(divide="ignore", invalid="ignore"):
        v_a, v_b = s_a**2 / n_a, s_b**2 / n_b
        df = (v_a + v_b) ** 2 / (v_a**2 / (n_a - 1) + v_b**2 / (n_b - 1))
        df = np.where(v_a + v_b == 0, np.inf, df)
        half = np.where(v_a + v_b == 0, 0.0, stats.t.ppf(0.5 + confidence / 2, df) * np.sqrt(v_a + v_b))
    enough = (n_a >= 2) & (n_b >= 2)
    return d, np.where(enough, d - half, np.nan), np.where(enough, d + half, np.nan), np.where(enough, df, np.nan)


def spans(numbers: Sequence[int]) -> str:
    """Sorted integers as ranges, for messages and captions: [0, 1, 2, 5] -> '0-2, 5'."""
    runs: list[list[int]] = []
    for n in numbers:
        if runs and n == runs[-1][1] + 1:
            runs[-1][1] = n
        else:
            runs.append([n, n])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in runs)


GROUP = [*(column for column in LABELS if column != "seed"), "epoch"]


def seed_means(episodes: pd.DataFrame) -> pd.DataFrame:
    """Per (run, epoch): the mean of each metric over the counted episodes, and in
    `<metric>_nonfinite` how many of those episodes' values are inf or NaN. Columns: GROUP + seed +
    timesteps + episodes + METRICS + their `_nonfinite` counts.

    Non-finite values propagate: one makes its seed's mean inf, -inf or NaN. A metric that is NaN
    (null) in every row of a run is one its policy does not have (entropy of DDPG and TD3): its
    mean is NaN with a count of 0, and `aggregate` leaves it out."""
    metrics = list(METRICS)
    frame = episodes.astype({metric: "float64" for metric in metrics})
    keys = GROUP + ["seed"]
    has = frame[metrics].notna().groupby([frame[k] for k in keys if k != "epoch"], observed=True).transform("any")
    flags = pd.concat([frame[metrics].isna().add_suffix("_nan"), (~np.isfinite(frame[metrics]) & has).add_suffix("_nonfinite")], axis=1)
    grouped = frame.join(flags).groupby(keys, sort=True, observed=True)
    size = grouped.size()
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        means = grouped[metrics].sum().div(size, axis=0)  # sum skips NaN: masked below
    means = means.mask(grouped[[f"{m}_nan" for m in metrics]].sum().set_axis(metrics, axis=1).gt(0))
    means["timesteps"] = grouped["timesteps"].first()
    means["episodes"] = size
    return means.join(grouped[[f"{m}_nonfinite" for m in metrics]].sum()).reset_index()


#: The aggregate table's columns.
AGGREGATE_COLUMNS = [*GROUP, "timesteps", "metric", "n", "mean", "std", "ci_low", "ci_high", "nonfinite_seeds", "nonfinite_episodes"]


def aggregate(episodes: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """One row per (study, library, task, algo, variant, epoch, metric): n (seeds), mean, std,
    ci_low, ci_high of the per-seed means (t_interval), and how many of those means
    (nonfinite_seeds) and of the episodes' values (nonfinite_episodes) are inf or NaN. A
    non-finite value is kept: it makes its seed's mean, and so the row's mean, non-finite, and
    the interval NaN. A metric a policy does not have (entropy of DDPG and TD3) gets no rows."""
    return aggregate_seeds(seed_means(episodes), confidence)


def aggregate_seeds(per_seed: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """`aggregate` from the per-seed table (seed_means), t_interval's arithmetic done per
    column over all groups at once: per group and metric, the seeds where the metric is present
    (a value, or a non-finite one) count; mean over them (NaN if any is NaN, inf if one is), std
    with ddof=1 and the t bounds where n >= 2 and all are finite, else NaN."""
    timesteps = per_seed.groupby(GROUP, sort=True, observed=True)["timesteps"].first()
    frames = []
    for order, metric in enumerate(METRICS):
        values = per_seed[metric].astype("float64")
        counts = per_seed[f"{metric}_nonfinite"]
        present = values.notna() | counts.gt(0)
        x = values[present]
        rows = per_seed.loc[present, GROUP].assign(value=x, nonfinite=~np.isfinite(x), nan=x.isna(), episodes=counts[present])
        grouped = rows.groupby(GROUP, sort=True, observed=True)
        table = grouped.agg(n=("value", "size"), mean=("value", "mean"), std=("value", "std"), nonfinite_seeds=("nonfinite", "sum"),
                            nans=("nan", "sum"), nonfinite_episodes=("episodes", "sum"))
        with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
            table["mean"] = table["mean"].mask(table["nans"] > 0)
        defined = (table["n"] >= 2) & (table["nonfinite_seeds"] == 0)
        table["std"] = table["std"].where(defined)
        half = stats.t.ppf(0.5 + confidence / 2, (table["n"] - 1).clip(lower=1)) * table["std"] / np.sqrt(table["n"])
        table["ci_low"], table["ci_high"] = table["mean"] - half, table["mean"] + half
        table["metric"], table["order"] = metric, order
        frames.append(table.join(timesteps).reset_index())
    table = pd.concat(frames, ignore_index=True).sort_values([*GROUP, "order"], kind="stable")
    table = table.astype({"n": "int64", "nonfinite_seeds": "int64", "nonfinite_episodes": "int64", "timesteps": "int64"})
    return table[AGGREGATE_COLUMNS].reset_index(drop=True)
