"""The aggregates of normalized scores across tasks (interquartile mean, median, mean, optimality
gap, performance profiles, probability of improvement) with stratified bootstrap intervals
(Agarwal et al. 2021, by scipy: rliable would bring arch, statsmodels and absl-py into every job;
the tests check its IQM against ours).

Small pure functions over arrays; "per-task samples" are one array of per-run values per task.
Many items (arms, pairs of arms) with the same task sizes share one bootstrap and its draws
(`stratified_intervals`), their statistics computed from the positions each resample draws."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np

# scipy.stats takes seconds to import: the functions that use it import it, so that the figure and
# report jobs, which import this module for its names, do not pay for it.

#: The aggregates of normalized scores, in the order `score_aggregates` returns them.
AGGREGATES = ("IQM", "median", "mean", "optimality gap")


def iqm(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Interquartile mean: the mean of the middle 50% (scipy.stats.trim_mean, 25% cut at each end)."""
    from scipy import stats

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
    from scipy import stats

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


def counts(positions: np.ndarray, n: int) -> np.ndarray:
    """How often each of a task's n runs was drawn: positions (..., n) in 0..n-1 -> (..., n)
    multiplicities (float64: the matrix products below stay exact, as they are small integers)."""
    rows = positions.reshape(-1, positions.shape[-1])
    flat = (rows + n * np.arange(len(rows))[:, None]).ravel()
    return np.bincount(flat, minlength=n * len(rows)).reshape(positions.shape[:-1] + (n,)).astype(np.float64)


#: Memory for the values one call of an `of_values` statistic draws at once (it splits its items to stay under it).
RESAMPLED_BYTES = 32 * 2**20


def of_values(statistic: Callable[..., np.ndarray]) -> Callable[[Sequence[np.ndarray]], Callable[..., np.ndarray]]:
    """A statistic of per-task samples (`score_aggregates`) as one of resampled positions, for
    `stratified_intervals`: samples (B, n_t) per task -> statistic(*positions), positions (R, n_t)
    -> statistic of the values drawn, (B, R, n_t) per task, -> (..., B, R); so many items at a
    time that their values fit RESAMPLED_BYTES."""

    def over(samples: Sequence[np.ndarray]) -> Callable[..., np.ndarray]:
        def statistic_of_positions(*positions: np.ndarray, axis: int = -1) -> np.ndarray:
            chunk = max(1, RESAMPLED_BYTES // (8 * positions[0].shape[0] * sum(p.shape[-1] for p in positions)))
            # np.take: C order, as scipy's resamples are (numpy sums the rows of another layout in another order)
            parts = [
                statistic(*(np.take(s[start : start + chunk], p, axis=-1) for s, p in zip(samples, positions))) for start in range(0, len(samples[0]), chunk)
            ]
            return np.concatenate(parts, axis=-2)

        return statistic_of_positions

    return over


def profile_of_positions(taus: np.ndarray) -> Callable[[Sequence[np.ndarray]], Callable[..., np.ndarray]]:
    """`performance_profile(taus)` of resampled positions, for `stratified_intervals`: samples
    (B, n_t) per task -> statistic(*positions) -> (K, B, R), K = len(taus). A resample's fraction
    above tau on task t is [s > tau] @ c / n_t, c its (n_t, R) counts: the same integer over n_t."""
    taus = np.asarray(taus, dtype=np.float64)

    def over(samples: Sequence[np.ndarray]) -> Callable[..., np.ndarray]:
        above = [(taus[:, None, None] < s).reshape(-1, s.shape[-1]).astype(np.float64) for s in samples]  # (K B, n_t)

        def statistic(*positions: np.ndarray, axis: int = -1) -> np.ndarray:
            fractions = (np.divide(a @ counts(p, a.shape[-1]).T, a.shape[-1]) for a, p in zip(above, positions))  # (K B, R) per task
            return _mean_in_order(fractions).reshape(len(taus), -1, positions[0].shape[0])

        return statistic

    return over


def improvement_of_positions(samples: Sequence[np.ndarray]) -> Callable[..., np.ndarray]:
    """`probability_of_improvement` of resampled positions, for `stratified_intervals`: samples
    are T per-task samples of X then T of Y, each (B, n); -> statistic(*positions) -> (B, R).

    Per task, W[b, i, j] = [x_i > y_j] + [x_i = y_j] / 2 (NaN where a value of the item's task is
    NaN, as its ranks are), and a resample drawing run i c_x[i] times and run j c_y[j] times has
    U = sum_ij c_x[i] c_y[j] W[b, i, j]: every item's U at once is (c_x c_y^T) @ W, one matrix
    product of (R, n_x n_y) by (n_x n_y, B). A sum of halves below 2^52: exact in any order, so
    the same number as the ranks give."""
    tasks = len(samples) // 2
    wins = []
    for x, y in zip(samples[:tasks], samples[tasks:]):
        w = (x[:, :, None] > y[:, None, :]) + 0.5 * (x[:, :, None] == y[:, None, :])
        nan = np.isnan(x).any(axis=-1) | np.isnan(y).any(axis=-1)
        wins.append(np.where(nan[:, None, None], np.nan, w).reshape(len(w), -1).T)  # (n_x n_y, B)

    def statistic(*positions: np.ndarray, axis: int = -1) -> np.ndarray:
        per_task = []
        for w, p_x, p_y in zip(wins, positions[:tasks], positions[tasks:]):
            n_x, n_y = p_x.shape[-1], p_y.shape[-1]
            pairs = (counts(p_x, n_x)[:, :, None] * counts(p_y, n_y)[:, None, :]).reshape(len(p_x), -1)  # (R, n_x n_y)
            per_task.append((pairs @ w).T / (n_x * n_y))  # (B, R)
        return _mean_over_tasks(per_task)

    return statistic


def _mean_in_order(per_task: Iterable[np.ndarray]) -> np.ndarray:
    """The mean of T per-task arrays, added in task order: as numpy's mean over the leading axis
    of their stack adds them (`performance_profile`'s, and the resamples' of
    `probability_of_improvement`), without the stack (one task's array at a time)."""
    tasks = iter(per_task)
    total, count = np.array(next(tasks), dtype=np.float64), 1
    for x in tasks:
        total += x
        count += 1
    return total / count


def _mean_over_tasks(per_task: Sequence[np.ndarray]) -> np.ndarray:
    """The mean of T per-task arrays (B, R), added up as `probability_of_improvement` adds an
    item's: its resamples' (T, R) in task order (`_mean_in_order`), and its value's (T,)
    pairwise, as numpy sums a last axis: so the value (R = 1) is summed along a last axis of tasks."""
    if per_task[0].shape[-1] == 1:
        return np.mean(np.ascontiguousarray(np.moveaxis(np.stack(per_task), 0, -1)), axis=-1)
    return _mean_in_order(per_task)


def stratified_intervals(
    statistic_of: Callable[[Sequence[np.ndarray]], Callable[..., np.ndarray]],
    items: Sequence[Sequence[np.ndarray]],
    resamples: int,
    seed: int,
    confidence: float = 0.95,
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """`stratified_interval` of many items (arms, pairs of arms) at once: items[i] is item i's
    per-task samples; -> (value, low, high) per item.

    statistic_of(samples), samples (B, n_t) per task for B items with the same task sizes, is a
    statistic of resampled positions (`of_values`, `profile_of_positions`,
    `improvement_of_positions`): statistic(*positions), positions (R, n_t) in 0..n_t-1 -> (..., B, R).
    scipy.stats.bootstrap resamples np.arange(n_t) per task, from numpy.random.default_rng(seed):
    the draws depend only on the task sizes, so the items that share them share one call and
    every item gets the very draws, and so the interval, that `stratified_interval` gives it.
    The interval is NaN where a task has fewer than 2 runs or an item has a value not finite."""
    from scipy import stats

    results: list[tuple[np.ndarray, np.ndarray, np.ndarray] | None] = [None] * len(items)
    by_sizes: dict[tuple[int, ...], list[int]] = {}
    for i, samples in enumerate(items):
        by_sizes.setdefault(tuple(len(s) for s in samples), []).append(i)
    for sizes, members in by_sizes.items():
        samples = [np.stack([np.asarray(items[i][t], dtype=np.float64) for i in members]) for t in range(len(sizes))]
        positions = [np.arange(n) for n in sizes]
        value = statistic_of(samples)(*(p[None] for p in positions))[..., 0]
        low, high = np.full_like(value, np.nan), np.full_like(value, np.nan)
        finite = np.flatnonzero(np.logical_and.reduce([np.isfinite(s).all(axis=-1) for s in samples]))
        if min(sizes) >= 2 and len(finite):
            result = stats.bootstrap(
                positions,
                statistic_of([s[finite] for s in samples]),
                n_resamples=resamples,
                vectorized=True,
                paired=False,
                confidence_level=confidence,
                method="percentile",
                rng=np.random.default_rng(seed),
            )
            low[..., finite], high[..., finite] = result.confidence_interval.low, result.confidence_interval.high
        for k, i in enumerate(members):
            results[i] = (value[..., k], low[..., k], high[..., k])
    return results


def stratified_interval(
    statistic: Callable[..., np.ndarray], samples: Sequence[np.ndarray], resamples: int, seed: int, confidence: float = 0.95
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(value, low, high) of `statistic` over per-task samples, with the percentile interval of
    the stratified bootstrap: scipy.stats.bootstrap resamples each task's runs on its own
    (several samples, paired=False), from numpy.random.default_rng(seed). The interval is NaN
    where a task has fewer than 2 runs (nothing to resample) or a run is not finite. One item of
    `stratified_intervals`."""
    return stratified_intervals(of_values(statistic), [samples], resamples, seed, confidence)[0]
