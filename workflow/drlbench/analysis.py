"""The report's analyses beyond the thesis's intervals, over a study's per-seed table
(`metrics.seed_means`: one row per run and epoch): Welch comparisons of every pair of algorithms
and of a study's arms with Holm's correction and the seeds each needs, normalized scores and their
aggregates across tasks with stratified bootstrap intervals, performance profiles, probability of
improvement, and rankings per library. Pure functions of tables; the arithmetic is in
drlbench.statistics."""

from __future__ import annotations

from itertools import combinations
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from drlbench import statistics
from drlbench.config import METRICS, epoch_steps_of, seeds_of
from drlbench.metrics import AGGREGATE_COLUMNS, welch_intervals

ENV = ["library", "task"]
ARM = ["algo", "variant"]
#: The scope of the aggregates over every library's tasks.
ALL_LIBRARIES = "all libraries"

COMPARISON_COLUMNS = [
    "study", "library", "task", "metric", "window", "epochs", "kind", "family", "family_size", "a", "b",
    "n_a", "n_b", "mean_a", "mean_b", "difference", "ci_low", "ci_high", "t", "df", "p", "p_holm", "significant",
    "effect_size", "seeds_needed",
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
    (n_a, mean_a, s_a), (n_b, mean_b, s_b) = statistics.sample_summary(a), statistics.sample_summary(b)
    return {"n_a": n_a, "n_b": n_b, "mean_a": mean_a, "mean_b": mean_b, "s_a": s_a, "s_b": s_b}


def welch_columns(summaries: pd.DataFrame) -> dict[str, np.ndarray]:
    """From `summary` columns, every row at once: Welch's test (statistics.welch_from_summaries),
    the 95% interval of the difference (metrics.welch_intervals) and the effect size."""
    columns = [summaries[c].to_numpy(np.float64) for c in ("n_a", "mean_a", "s_a", "n_b", "mean_b", "s_b")]
    t, df, p = statistics.welch_from_summaries(*columns)
    difference, low, high, _ = welch_intervals(*columns)
    return {"difference": difference, "ci_low": low, "ci_high": high, "t": t, "df": df, "p": p, "effect_size": statistics.effect_sizes(*columns)}


def compare(a: np.ndarray, b: np.ndarray) -> dict[str, Any]:
    """Welch's test of two arms' per-seed values, with its 95% interval of the difference and
    effect size (a table's rows are computed at once: `welch_columns`; the seeds needed, too:
    statistics.seeds_needed)."""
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
                    rows.append({
                        "study": study, "library": library, "task": task, "metric": metric, "window": window,
                        "epochs": f"{epochs[0]}-{epochs[-1]}" if len(epochs) > 1 else str(epochs[0]),
                        "kind": kind, "family": family, "a": names[first], "b": names[second],
                    } | summary(a, b))
    table = pd.DataFrame(rows, columns=[*COMPARISON_COLUMNS[:COMPARISON_COLUMNS.index("difference")], "s_a", "s_b"])
    for name, values in welch_columns(table).items():
        table[name] = values
    table["seeds_needed"] = statistics.seeds_needed(*(table[c].to_numpy(np.float64) for c in ("difference", "s_a", "s_b")), alpha, power)
    table["p_holm"] = table.groupby("family")["p"].transform(lambda p: statistics.holm(p.to_numpy()))
    table["family_size"] = table.groupby("family")["p"].transform(lambda p: int(np.isfinite(p).sum())).astype("int64")
    table["significant"] = table["p_holm"] < alpha
    return table[COMPARISON_COLUMNS]


def normalized_scores(seeds: pd.DataFrame, reference: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """Per run at its environment's final epoch (the last one any run of the study has there):
    score = (R - R0) / (R1 - R0), R its return, R0 the mean return at epoch 0 of all the study's
    runs on that environment (its untrained policies), R1 = reference[env]['score']. Runs lacking
    that epoch are left out. Columns: study, library, task, algo, variant, arm, seed, epoch,
    return, r0, r1, score."""
    names = arm_names(seeds)
    frames = []
    for (_, library, task), env_rows in seeds.groupby(["study", *ENV], sort=False):
        final = env_rows[env_rows["epoch"] == env_rows["epoch"].max()]
        frames.append(final[["study", *ENV, *ARM, "seed", "epoch", "return"]].assign(
            r0=float(env_rows.loc[env_rows["epoch"] == 0, "return"].mean()), r1=float(reference[f"{library}/{task}"]["score"])))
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


def per_task(scores: pd.DataFrame, arm: str) -> list[np.ndarray]:
    """One arm's per-task samples of scores, tasks in (library, task) order."""
    rows = scores[scores["arm"] == arm]
    return [group["score"].to_numpy() for _, group in rows.groupby(ENV, sort=True)]


def score_intervals(scores: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per scope and arm: IQM, median, mean and optimality gap of the normalized scores with
    their 95% stratified bootstrap interval (statistics.stratified_interval). Columns: study,
    scope, arm, statistic, value, low, high, tasks, runs."""
    rows = []
    for scope, rows_of_scope in scopes(scores).items():
        for arm in dict.fromkeys(rows_of_scope["arm"]):
            samples = per_task(rows_of_scope, arm)
            value, low, high = statistics.stratified_interval(statistics.score_aggregates, samples, resamples, seed)
            for i, name in enumerate(statistics.AGGREGATES):
                rows.append({"study": rows_of_scope["study"].iloc[0], "scope": scope, "arm": arm, "statistic": name,
                             "value": float(value[i]), "low": float(low[i]), "high": float(high[i]),
                             "tasks": len(samples), "runs": int(sum(map(len, samples)))})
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
    statistic = statistics.performance_profile(taus)
    frames = []
    for scope, rows_of_scope in scopes(scores).items():
        for arm in dict.fromkeys(rows_of_scope["arm"]):
            value, low, high = statistics.stratified_interval(statistic, per_task(rows_of_scope, arm), resamples, seed)
            frames.append(pd.DataFrame({"study": rows_of_scope["study"].iloc[0], "scope": scope, "arm": arm, "tau": taus,
                                        "fraction": value, "low": low, "high": high}))
    columns = ["study", "scope", "arm", "tau", "fraction", "low", "high"]
    return pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame(columns=columns)


def improvement(scores: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per scope and pair of arms (x before y in the table's order) on the tasks both have run:
    P(X > Y), the probability that a run of x scores above a run of y, averaged over tasks, with
    its 95% stratified bootstrap interval. Columns: study, scope, x, y, probability, low, high, tasks."""
    rows = []
    for scope, rows_of_scope in scopes(scores).items():
        arms = list(dict.fromkeys(rows_of_scope["arm"]))
        for x, y in combinations(arms, 2):
            tasks = (set(map(tuple, rows_of_scope.loc[rows_of_scope["arm"] == x, ENV].to_numpy()))
                     & set(map(tuple, rows_of_scope.loc[rows_of_scope["arm"] == y, ENV].to_numpy())))
            if not tasks:  # partial results: nothing to compare them on
                continue
            shared = rows_of_scope[[tuple(k) in tasks for k in rows_of_scope[ENV].to_numpy()]]
            samples = per_task(shared, x) + per_task(shared, y)
            value, low, high = statistics.stratified_interval(statistics.probability_of_improvement, samples, resamples, seed)
            rows.append({"study": rows_of_scope["study"].iloc[0], "scope": scope, "x": x, "y": y,
                         "probability": float(value), "low": float(low), "high": float(high), "tasks": len(tasks)})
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
    parts += [means[means["library"] == library].groupby(keys, sort=False)["rank"].mean().rename(f"mean rank: {library}")
              for library in dict.fromkeys(means["library"])]
    parts.append(means.groupby(keys, sort=False)["rank"].mean().rename("mean rank: all"))
    table = pd.concat(parts, axis=1).reset_index()
    table.columns.name = None
    return table.sort_values(["study", "mean rank: all"], kind="stable").reset_index(drop=True)


def statistics_tables(config: Mapping[str, Any], seeds: Sequence[str], aggregates: Sequence[str], claims: str,
                      published: str) -> dict[str, pd.DataFrame]:
    """Every table of the statistics rule, from the studies' per-seed and aggregate tables (paths,
    in the order of config['studies']), the claims file and the published numbers."""
    from drlbench import io
    from drlbench.claims import evaluate, load_claims
    from drlbench.report.published import load_published, published_table

    options = config["statistics"]
    alpha, power, last_k = options["alpha"], options["power"], options["last_epochs"]
    resamples, seed = options["bootstrap"]["resamples"], options["bootstrap"]["seed"]
    per_seed = {name: io.read_table(path) for name, path in zip(config["studies"], seeds)}
    compared = [comparisons(table, config["studies"][name].get("contrast"), alpha, power, last_k)
                for name, table in per_seed.items() if len(table)]
    scores = [normalized_scores(table, options["reference_scores"]) for table in per_seed.values() if len(table)]
    scores = pd.concat(scores, ignore_index=True) if scores else normalized_scores(next(iter(per_seed.values())), {})
    by_study = [group for _, group in scores.groupby("study", sort=False)]

    def each(function, *args):
        frames = [function(group, *args) for group in by_study]
        return pd.concat(frames, ignore_index=True) if frames else function(scores, *args)

    tables = {
        "comparisons": pd.concat(compared, ignore_index=True) if compared else pd.DataFrame(columns=COMPARISON_COLUMNS),
        "claims": evaluate(load_claims(claims), config, per_seed),
        "scores": scores,
        "score_intervals": each(score_intervals, resamples, seed),
        "profiles": each(profiles, resamples, seed),
        "improvement": each(improvement, resamples, seed),
        "rankings": each(rankings),
    }
    sources, results = load_published(published)
    general = config["studies"].get("general")  # the study whose settings are each task's best (Section 4.1)
    tables["published"] = published_table(
        io.read_table(dict(zip(config["studies"], aggregates))["general"]) if general else pd.DataFrame(columns=AGGREGATE_COLUMNS),
        results, sources, epoch_steps=epoch_steps_of(config, general) if general else 1,
        eval_steps=config["protocol"]["eval_steps"], seeds_expected=len(seeds_of(general)) if general else 0,
        our_versions={name: entry["id"] for name, entry in config["environments"].items()},
    )
    return tables
