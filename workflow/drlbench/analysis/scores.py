"""Normalized scores and their aggregates across tasks, over a study's per-seed table: stratified
bootstrap intervals, performance profiles, probability of improvement and rankings per library.
Pure functions of tables; the arithmetic is in drlbench.stats.scoring."""

from __future__ import annotations

from collections.abc import Mapping
from itertools import combinations
from typing import Any

import numpy as np
import pandas as pd

from drlbench.analysis.comparisons import ARM, ENV, arm_names, arm_table
from drlbench.stats import scoring

#: The scope of the aggregates over every library's tasks.
ALL_LIBRARIES = "all libraries"


def normalized_scores(seeds: pd.DataFrame, reference: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """Per run at its environment's final epoch (the last one any run of the study has there):
    score = (R - R0) / (R1 - R0), R its return, R0 the mean return at epoch 0 of all the study's
    runs on that environment (its untrained policies), R1 = reference[env]['score']. Runs lacking
    that epoch are left out. Columns: study, library, task, algo, variant, arm, seed, epoch,
    return, r0, r1, score. Only the rows at epoch 0 and at their environment's final epoch are
    looked at, after one groupby (comparisons.arm_table)."""
    arms, arm_of_row = arm_table(seeds)
    names = arm_names(arms)
    env_keys = list(arms[["study", *ENV]].itertuples(index=False, name=None))
    environments = list(dict.fromkeys(env_keys))  # in the table's order
    position = {env: i for i, env in enumerate(environments)}
    env_of_arm = np.array([position[env] for env in env_keys], dtype=np.int64)
    final_of_env = arms.groupby(env_of_arm)["last"].max().to_numpy()
    env_of_row = env_of_arm[arm_of_row]
    epoch = seeds["epoch"].to_numpy()
    looked_at = (epoch == 0) | (epoch == final_of_env[env_of_row])
    rows, env_of_row, epoch = seeds[looked_at], env_of_row[looked_at], epoch[looked_at]
    frames = []
    for i, (_, library, task) in enumerate(environments):
        env_rows = env_of_row == i
        final = rows[env_rows & (epoch == final_of_env[i])]
        frames.append(
            final[["study", *ENV, *ARM, "seed", "epoch", "return"]].assign(
                r0=float(rows.loc[env_rows & (epoch == 0), "return"].mean()), r1=float(reference[f"{library}/{task}"]["score"])
            )
        )
    columns = ["study", *ENV, *ARM, "seed", "epoch", "return", "r0", "r1"]
    table = pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame(columns=columns)
    table = table.astype({"return": "float64", "r0": "float64", "r1": "float64"})  # also when empty (partial results)
    table.insert(5, "arm", [names[(a, v)] for a, v in zip(table["algo"], table["variant"])])
    with np.errstate(divide="ignore", invalid="ignore"):
        table["score"] = (table["return"] - table["r0"]) / (table["r1"] - table["r0"])
    return table.reset_index(drop=True)


def scopes(scores: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Each library on its own, then all of them ('all libraries') where there are several."""
    by_library = {library: group for library, group in scores.groupby("library", sort=False)}
    return by_library | ({ALL_LIBRARIES: scores} if len(by_library) > 1 else {})


def per_task(scores: pd.DataFrame) -> dict[str, dict[tuple[str, str], np.ndarray]]:
    """Each arm's per-task samples of scores: arm -> {(library, task): its runs' scores in table
    order}, tasks in (library, task) order. One groupby for every arm, split with numpy."""
    grouped = scores.groupby(["arm", *ENV], sort=True)
    order = np.argsort(grouped.ngroup().to_numpy(), kind="stable")  # by group, each group's rows in table order
    sizes = grouped.size()
    samples: dict[str, dict[tuple[str, str], np.ndarray]] = {}
    for (arm, library, task), values in zip(sizes.index, np.split(scores["score"].to_numpy()[order], np.cumsum(sizes.to_numpy())[:-1])):
        samples.setdefault(arm, {})[(library, task)] = values
    return samples


def score_intervals(scores: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per scope and arm: IQM, median, mean and optimality gap of the normalized scores with
    their 95% stratified bootstrap interval (scoring.stratified_intervals). Columns: study,
    scope, arm, statistic, value, low, high, tasks, runs."""
    rows = []
    for scope, rows_of_scope in scopes(scores).items():
        by_arm = per_task(rows_of_scope)
        arms = list(dict.fromkeys(rows_of_scope["arm"]))
        items = [list(by_arm[arm].values()) for arm in arms]
        for arm, samples, (value, low, high) in zip(
            arms, items, scoring.stratified_intervals(scoring.of_values(scoring.score_aggregates), items, resamples, seed)
        ):
            for i, name in enumerate(scoring.AGGREGATES):
                rows.append(
                    {
                        "study": rows_of_scope["study"].iloc[0],
                        "scope": scope,
                        "arm": arm,
                        "statistic": name,
                        "value": float(value[i]),
                        "low": float(low[i]),
                        "high": float(high[i]),
                        "tasks": len(samples),
                        "runs": int(sum(map(len, samples))),
                    }
                )
    return pd.DataFrame(rows, columns=["study", "scope", "arm", "statistic", "value", "low", "high", "tasks", "runs"])


def profile_taus(scores: pd.DataFrame, points: int = 41) -> np.ndarray:
    """The thresholds of a performance profile: from min(0, lowest score) to max(1, highest)."""
    finite = scores["score"][np.isfinite(scores["score"])]
    low = min(0.0, float(finite.min())) if len(finite) else 0.0
    high = max(1.0, float(finite.max())) if len(finite) else 1.0
    return np.linspace(low, high, points)


def profiles(scores: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per scope and arm, for each threshold tau: the mean over tasks of the fraction of runs
    scoring above tau, with its 95% stratified bootstrap band. Columns: study, scope, arm, tau,
    fraction, low, high."""
    taus = profile_taus(scores)
    frames = []
    for scope, rows_of_scope in scopes(scores).items():
        by_arm = per_task(rows_of_scope)
        arms = list(dict.fromkeys(rows_of_scope["arm"]))
        intervals = scoring.stratified_intervals(scoring.profile_of_positions(taus), [list(by_arm[arm].values()) for arm in arms], resamples, seed)
        for arm, (value, low, high) in zip(arms, intervals):
            frames.append(
                pd.DataFrame({"study": rows_of_scope["study"].iloc[0], "scope": scope, "arm": arm, "tau": taus, "fraction": value, "low": low, "high": high})
            )
    columns = ["study", "scope", "arm", "tau", "fraction", "low", "high"]
    return pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame(columns=columns)


def improvement(scores: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per scope and pair of arms (x before y in the table's order) on the tasks both have run:
    P(X > Y), the probability that a run of x scores above a run of y, averaged over tasks, with
    its 95% stratified bootstrap interval. Columns: study, scope, x, y, probability, low, high, tasks."""
    keys, items = [], []  # (scope's first row, scope, x, y, tasks), per-task samples of x then y
    for scope, rows_of_scope in scopes(scores).items():
        by_arm = per_task(rows_of_scope)
        for x, y in combinations(dict.fromkeys(rows_of_scope["arm"]), 2):
            tasks = [task for task in by_arm[x] if task in by_arm[y]]
            if not tasks:  # partial results: nothing to compare them on
                continue
            keys.append((rows_of_scope["study"].iloc[0], scope, x, y, len(tasks)))
            items.append([by_arm[x][task] for task in tasks] + [by_arm[y][task] for task in tasks])
    rows = [
        {"study": study, "scope": scope, "x": x, "y": y, "probability": float(value), "low": float(low), "high": float(high), "tasks": tasks}
        for (study, scope, x, y, tasks), (value, low, high) in zip(keys, scoring.stratified_intervals(scoring.improvement_of_positions, items, resamples, seed))
    ]
    return pd.DataFrame(rows, columns=["study", "scope", "x", "y", "probability", "low", "high", "tasks"])


def rankings(scores: pd.DataFrame) -> pd.DataFrame:
    """Per study and arm: its rank on each environment by the mean over runs of the final return
    (1 = highest; ties share the mean rank), the mean rank per library and over all environments.
    Columns: study, arm, then '<library>/<task>' ranks, 'mean rank: <library>', 'mean rank: all'."""
    means = scores.groupby(["study", *ENV, "arm"], sort=False)["return"].mean().reset_index()
    means["environment"] = means["library"] + "/" + means["task"]
    means["rank"] = means.groupby(["study", "environment"])["return"].rank(ascending=False, method="average")
    keys = ["study", "arm"]
    parts = [means.pivot_table(index=keys, columns="environment", values="rank", sort=False)]
    parts += [
        means[means["library"] == library].groupby(keys, sort=False)["rank"].mean().rename(f"mean rank: {library}")
        for library in dict.fromkeys(means["library"])
    ]
    parts.append(means.groupby(keys, sort=False)["rank"].mean().rename("mean rank: all"))
    table = pd.concat(parts, axis=1).reset_index()
    table.columns.name = None
    return table.sort_values(["study", "mean rank: all"], kind="stable").reset_index(drop=True)
