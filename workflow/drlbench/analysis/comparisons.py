"""The report's analyses beyond the thesis's intervals, over a study's per-seed table
(`metrics.seed_means`: one row per run and epoch): Welch comparisons of every pair of algorithms
and of a study's arms with Holm's correction and the seeds each needs, normalized scores and their
aggregates across tasks with stratified bootstrap intervals, performance profiles, probability of
improvement, and rankings per library. Pure functions of tables; the arithmetic is in
drlbench.statistics."""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations
from typing import Any

import numpy as np
import pandas as pd

from drlbench.plan.config import METRICS
from drlbench.stats import hypothesis
from drlbench.stats.intervals import welch_intervals

ENV = ["library", "task"]
ARM = ["algo", "variant"]

COMPARISON_COLUMNS = [
    "study",
    "library",
    "task",
    "metric",
    "window",
    "epochs",
    "kind",
    "family",
    "family_size",
    "a",
    "b",
    "n_a",
    "n_b",
    "mean_a",
    "mean_b",
    "difference",
    "ci_low",
    "ci_high",
    "t",
    "df",
    "p",
    "p_holm",
    "significant",
    "effect_size",
    "seeds_needed",
]


def arm_names(seeds: pd.DataFrame) -> dict[tuple[str, str], str]:
    """(algo, variant) -> the arm's name, in tables and legends: the algorithm alone where no
    environment has two variants of one algorithm (the general study), else 'algo (variant)'.
    seeds: any table with library, task, algo and variant."""
    several = seeds.groupby([*ENV, "algo"])["variant"].nunique().gt(1).any()
    pairs = seeds[ARM].drop_duplicates().itertuples(index=False)
    return {(a, v): f"{a} ({v})" if several else a for a, v in pairs}


def window_values(seeds: pd.DataFrame, metric: str, epochs: Sequence[int]) -> pd.DataFrame:
    """Per run (study, library, task, algo, variant, seed): the mean of its per-seed `metric` over
    `epochs`, for the runs that have every one of them (a run lacking one is left out, not
    averaged over fewer). Columns: labels + value."""
    epochs = list(epochs)
    rows = seeds[seeds["epoch"].isin(epochs)]
    keys = ["study", *ENV, *ARM, "seed"]
    grouped = rows.groupby(keys, sort=True, observed=True)[metric]
    table = grouped.agg(value="mean", count="size").reset_index()
    return table[table["count"] == len(epochs)].drop(columns="count").reset_index(drop=True)


def last_epoch(seeds: pd.DataFrame) -> pd.Series:
    """Per (library, task, algo, variant): the last epoch any of its runs has reached."""
    return seeds.groupby([*ENV, *ARM])["epoch"].max()


def windows(epoch: int, last_k: int) -> dict[str, list[int]]:
    """The two windows of a comparison ending at `epoch`: the epoch itself, and the last k epochs
    of training up to it (epoch 0, before training, never counts)."""
    return {"final": [epoch], f"last {last_k}": list(range(max(1, epoch - last_k + 1), epoch + 1))}


def summary(a: np.ndarray, b: np.ndarray) -> dict[str, Any]:
    """Each arm's seed count, mean and standard deviation (ddof=1; NaN with one seed)."""
    (n_a, mean_a, s_a), (n_b, mean_b, s_b) = hypothesis.sample_summary(a), hypothesis.sample_summary(b)
    return {"n_a": n_a, "n_b": n_b, "mean_a": mean_a, "mean_b": mean_b, "s_a": s_a, "s_b": s_b}


def welch_columns(summaries: pd.DataFrame) -> dict[str, np.ndarray]:
    """From `summary` columns, every row at once: Welch's test (hypothesis.welch_from_summaries),
    the 95% interval of the difference (metrics.welch_intervals) and the effect size."""
    columns = [summaries[c].to_numpy(np.float64) for c in ("n_a", "mean_a", "s_a", "n_b", "mean_b", "s_b")]
    t, df, p = hypothesis.welch_from_summaries(*columns)
    difference, low, high, _ = welch_intervals(*columns)
    return {"difference": difference, "ci_low": low, "ci_high": high, "t": t, "df": df, "p": p, "effect_size": hypothesis.effect_sizes(*columns)}


def compare(a: np.ndarray, b: np.ndarray) -> dict[str, Any]:
    """Welch's test of two arms' per-seed values, with its 95% interval of the difference and
    effect size (a table's rows are computed at once: `welch_columns`; the seeds needed, too:
    hypothesis.seeds_needed)."""
    row = summary(a, b)
    return row | {name: float(values[0]) for name, values in welch_columns(pd.DataFrame([row])).items()}


def _constant_and_equal(a: np.ndarray, b: np.ndarray) -> bool:
    """Both arms the same constant (a fixed horizon's episode length): nothing to compare."""
    return bool(len(a) and len(b) and np.all(a == a[0]) and np.all(b == a[0]))


def comparisons(seeds: pd.DataFrame, contrast: Sequence[str] | None, alpha: float, power: float, last_k: int) -> pd.DataFrame:
    """Every pair of algorithms (kind 'algorithms': within one variant where the study runs
    several) and, per algorithm, its arms (kind 'arms': contrast[0] against contrast[1], or every
    pair of its variants), per environment, metric and window (`windows`), at the last epoch both
    sides have reached. Holm's correction runs within each family: one environment, metric,
    window and kind (and variant, for algorithm pairs). Columns: COMPARISON_COLUMNS; `a` and `b`
    are arm names (arm_names); difference = mean_a - mean_b."""
    names = arm_names(seeds)
    last = last_epoch(seeds)
    rows = []
    for (study, library, task), env_rows in seeds.groupby(["study", *ENV], sort=False):
        arms = list(dict.fromkeys(map(tuple, env_rows[ARM].to_numpy())))
        pairs = []  # (kind, variant of an algorithm pair, arm a, arm b)
        several = max(sum(x == a for x, _ in arms) for a, _ in arms) > 1  # variants of one algorithm side by side
        for first, second in combinations(arms, 2):
            if first[0] != second[0] and (not several or first[1] == second[1]):
                pairs.append(("algorithms", first[1] if several else "", first, second))
        for algo in dict.fromkeys(a for a, _ in arms):
            variants = [v for a, v in arms if a == algo]
            if contrast and set(contrast) <= set(variants):
                pairs.append(("arms", "", (algo, contrast[0]), (algo, contrast[1])))
            elif not contrast:
                pairs += [("arms", "", (algo, x), (algo, y)) for x, y in combinations(variants, 2)]
        for metric in METRICS:
            by_window: dict[tuple[int, ...], dict[tuple[str, str], np.ndarray]] = {}
            for kind, group, first, second in pairs:
                epoch = int(min(last[(library, task, *first)], last[(library, task, *second)]))
                for window, epochs in windows(epoch, last_k).items():
                    if tuple(epochs) not in by_window:
                        values = window_values(env_rows, metric, epochs)
                        by_window[tuple(epochs)] = {arm: g["value"].to_numpy() for arm, g in values.groupby(ARM, sort=False)}
                    values_of = by_window[tuple(epochs)]
                    a, b = values_of.get(first, np.array([])), values_of.get(second, np.array([]))
                    a, b = (x[:0] if np.isnan(x).all() else x for x in (a, b))  # a metric the policy lacks (entropy)
                    if len(a) == 0 or len(b) == 0 or _constant_and_equal(a, b):
                        continue
                    family = f"{study}: {kind}{f' ({group})' if group else ''}, {library}/{task}, {metric}, {window}"
                    rows.append(
                        {
                            "study": study,
                            "library": library,
                            "task": task,
                            "metric": metric,
                            "window": window,
                            "epochs": f"{epochs[0]}-{epochs[-1]}" if len(epochs) > 1 else str(epochs[0]),
                            "kind": kind,
                            "family": family,
                            "a": names[first],
                            "b": names[second],
                        }
                        | summary(a, b)
                    )
    table = pd.DataFrame(rows, columns=[*COMPARISON_COLUMNS[: COMPARISON_COLUMNS.index("difference")], "s_a", "s_b"])
    for name, values in welch_columns(table).items():
        table[name] = values
    table["seeds_needed"] = hypothesis.seeds_needed(*(table[c].to_numpy(np.float64) for c in ("difference", "s_a", "s_b")), alpha, power)
    table["p_holm"] = table.groupby("family")["p"].transform(lambda p: hypothesis.holm(p.to_numpy()))
    table["family_size"] = table.groupby("family")["p"].transform(lambda p: int(np.isfinite(p).sum())).astype("int64")
    table["significant"] = table["p_holm"] < alpha
    return table[COMPARISON_COLUMNS]
