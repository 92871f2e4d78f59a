"""The aggregates of normalized scores across tasks (interquartile mean, median, mean, optimality
gap, performance profiles, probability of improvement) with stratified bootstrap intervals
(Agarwal et al. 2021, without rliable: its `arch<8` pin does not install beside pandas 3).

Small pure functions over arrays; "per-task samples" are one array of per-run values per task."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy import stats

#: The aggregates of normalized scores, in the order `score_aggregates` returns them.
AGGREGATES = ("IQM", "median", "mean", "optimality gap")


def iqm(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Interquartile mean: the mean of the middle 50% (scipy.stats.trim_mean, 25% cut at each end)."""
    return stats.trim_mean(x, 0.25, axis=axis)


def optimality_gap(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """mean(max(0, 1 - x)): how far the normalized scores fall short of 1 (lower is better)."""
    return np.mean(np.maximum(0.0, 1.0 - x), axis=axis)


def _pooled(samples: Sequence[np.ndarray]) -> np.ndarray:
    return np.concatenate(samples, axis=-1)


def score_aggregates(*samples: np.ndarray, axis: int = -1) -> np.ndarray:
    """IQM, median, mean and optimality gap of the pooled per-task samples (each (..., n_task));
    -> (4, ...). Every run counts once, as in rliable's aggregate functions over a runs x tasks
    matrix."""
    x = _pooled(samples)
    return np.stack([iqm(x), np.median(x, axis=-1), np.mean(x, axis=-1), optimality_gap(x)])


def performance_profile(taus: np.ndarray) -> Callable[..., np.ndarray]:
    """A statistic of per-task samples: for each tau, the mean over tasks of the fraction of that
    task's runs with a score above tau (the score distribution of Agarwal et al., each task
    weighted equally); -> (len(taus), ...)."""
    taus = np.asarray(taus, dtype=np.float64)

    def statistic(*samples: np.ndarray, axis: int = -1) -> np.ndarray:
        shape = (-1,) + (1,) * samples[0].ndim
        return np.mean([np.mean(s[None] > taus.reshape(shape), axis=-1) for s in samples], axis=0)

    return statistic


def probability_of_improvement(*samples: np.ndarray, axis: int = -1) -> np.ndarray:
    """P(X > Y), averaged over tasks: samples are T per-task samples of X then T of Y, and per task
    P = (#{x > y} + #{x = y} / 2) / (n_x n_y) over all pairs of runs (the Mann-Whitney U statistic
    over n_x n_y)."""
    tasks = len(samples) // 2
    per_task = []
    for x, y in zip(samples[:tasks], samples[tasks:]):
        # Mann-Whitney's U by ranks, O(n log n) per resample instead of all n_x n_y pairs: the
        # ranks of x among both (ties averaged) sum to U + n_x (n_x + 1) / 2. Exact: halves and
        # integers in float64.
        n_x, n_y = x.shape[-1], y.shape[-1]
        lead = np.broadcast_shapes(x.shape[:-1], y.shape[:-1])
        both = np.concatenate([np.broadcast_to(x, lead + (n_x,)), np.broadcast_to(y, lead + (n_y,))], axis=-1)
        u = stats.rankdata(both, axis=-1)[..., :n_x].sum(axis=-1) - n_x * (n_x + 1) / 2
        per_task.append(u / (n_x * n_y))
    return np.mean(per_task, axis=0)


def stratified_interval(
    statistic: Callable[..., np.ndarray], samples: Sequence[np.ndarray], resamples: int, seed: int, confidence: float = 0.95
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(value, low, high) of `statistic` over per-task samples, with the percentile interval of
    the stratified bootstrap: scipy.stats.bootstrap resamples each task's runs on its own
    (several samples, paired=False), from numpy.random.default_rng(seed). The interval is NaN
    where a task has fewer than 2 runs (nothing to resample)."""
    samples = [np.asarray(s, dtype=np.float64) for s in samples]
    value = np.asarray(statistic(*samples))
    if min(len(s) for s in samples) < 2 or not all(np.isfinite(s).all() for s in samples):
        nan = np.full_like(value, np.nan, dtype=np.float64)
        return value, nan, nan.copy()
    result = stats.bootstrap(
        samples,
        statistic,
        n_resamples=resamples,
        vectorized=True,
        paired=False,
        confidence_level=confidence,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return value, np.asarray(result.confidence_interval.low), np.asarray(result.confidence_interval.high)
