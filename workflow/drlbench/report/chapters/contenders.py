"""Where the contenders stand: per study with contenders, their ranks, their tests against the
study's other algorithms and against each other, the IQM, performance profiles and probability
of improvement, at the seeds and scale they ran at, and their values against their papers'."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pandas as pd

from drlbench.plan.config import epoch_steps_of, seeds_of
from drlbench.plan.thesis import THESIS_PROTOCOL, THESIS_STUDIES
from drlbench.report.blocks import chapter, figure, macro, section, table, text
from drlbench.report.deviations import deviation_blocks
from drlbench.report.format import comparison_table, number, score_table
from drlbench.report.inputs import Inputs
from drlbench.report.labels import METRIC_LABELS, arm_rank


def contender_ranks(rankings: pd.DataFrame, contenders: Sequence[str]) -> pd.DataFrame:
    """Per contender (rows): its rank on each environment among the study's algorithms by the mean
    final return (1 = highest, ties share the mean rank), written 'r of N', and its mean ranks."""
    rankings = rankings.dropna(axis=1, how="all")  # the rankings table has every study's environments
    arms = len(rankings)
    rows = rankings[rankings["arm"].isin(contenders)].drop(columns="study").rename(columns={"arm": "contender"})
    for column in rows.columns[1:]:
        rows[column] = [f"{number(r)} of {arms}" if not column.startswith("mean rank") else number(r) for r in rows[column]]
    return rows.reset_index(drop=True)


def contender_tests(comparisons: pd.DataFrame, metric: str, order: Sequence[str], window: str = "final") -> pd.DataFrame:
    """Per contender and environment (rows), against each other algorithm (columns, in `order`,
    the study's): ▲ above it, ▼ below, · no significant difference, with the Holm-corrected p-value
    of Welch's test (family: one contender, environment, metric and window)."""
    c = comparisons[(comparisons["kind"] == "contender") & (comparisons["metric"] == metric) & (comparisons["window"] == window)]
    cells: dict[tuple[str, str], dict[str, str]] = {}
    for row in c.itertuples(index=False):
        symbol = ("▲" if row.difference > 0 else "▼") if row.significant else "·"
        cells.setdefault((row.a, f"{row.library}/{row.task}"), {})[row.b] = f"{symbol} {number(row.p_holm)}"
    rank = arm_rank(order)
    others = sorted(set(c["b"]), key=rank)
    rows = sorted(cells.items(), key=lambda item: rank(item[0][0]))  # stable: environments as compared
    return pd.DataFrame([{"contender": a, "environment": env} | {b: found.get(b, "") for b in others} for (a, env), found in rows])


def contender_improvement(improvement: pd.DataFrame, contenders: Sequence[str], order: Sequence[str]) -> pd.DataFrame:
    """P(contender > other) per scope against every non-contender (rows by scope, then contender
    and other in `order`, the study's), from the improvement table's pairs in either order: with
    ties counted half, P(Y > X) = 1 - P(X > Y), and so is every bootstrap resample's, which turns
    the interval [low, high] into [1 - high, 1 - low]."""
    rows = []
    for row in improvement.itertuples(index=False):
        if (row.x in contenders) == (row.y in contenders):
            continue
        flip = row.y in contenders
        p, low, high = (1 - row.probability, 1 - row.high, 1 - row.low) if flip else (row.probability, row.low, row.high)
        rows.append(
            {
                "scope": row.scope,
                "contender": row.y if flip else row.x,
                "against": row.x if flip else row.y,
                "P(contender > against) [95% CI]": f"{number(p)} [{number(low)}, {number(high)}]",
                "tasks": row.tasks,
            }
        )
    rank, scopes = arm_rank(order), list(dict.fromkeys(row["scope"] for row in rows))
    rows.sort(key=lambda row: (scopes.index(row["scope"]), rank(row["contender"]), rank(row["against"])))
    return pd.DataFrame(rows, columns=["scope", "contender", "against", "P(contender > against) [95% CI]", "tasks"])


def contender_pairs(comparisons: pd.DataFrame, contenders: Sequence[str], window: str = "final") -> pd.DataFrame:
    """The contenders against each other (the study's algorithm pairs, kind 'algorithms', both
    arms contenders), per environment, for R and J: means, difference with Welch's 95% interval,
    the Holm-corrected p (family: the study's algorithm pairs of one environment, metric and
    window) and ▲ a above b, ▼ below, · no significant difference."""
    c = comparisons[
        (comparisons["kind"] == "algorithms")
        & comparisons["a"].isin(contenders)
        & comparisons["b"].isin(contenders)
        & comparisons["metric"].isin(["return", "discounted_return"])
        & (comparisons["window"] == window)
    ]
    table = comparison_table(c)
    table["a against b"] = [("▲" if d > 0 else "▼") if sig else "·" for d, sig in zip(c["difference"], c["significant"])]
    columns = ["environment", "metric", "a", "b", "mean a", "mean b", "a − b [95% CI]", "n", "p (Holm)", "a against b"]
    return table[columns].reset_index(drop=True)


def iqm_table(score_intervals: pd.DataFrame) -> pd.DataFrame:
    """The IQM of the normalized final scores per arm (rows, highest first in the last scope)
    and scope (columns), as 'value [low, high]' (95% stratified bootstrap)."""
    iqm = score_intervals[score_intervals["statistic"] == "IQM"]
    last = iqm[iqm["scope"] == iqm["scope"].iloc[-1]].sort_values("value", ascending=False, kind="stable") if len(iqm) else iqm
    text = iqm.assign(cell=[f"{number(v)} [{number(lo)}, {number(hi)}]" for v, lo, hi in zip(iqm["value"], iqm["low"], iqm["high"])])
    table = text.pivot_table(index="arm", columns="scope", values="cell", aggfunc="first", sort=False).reindex(list(last["arm"]))
    table.columns.name = None
    return table.reset_index().rename(columns={"arm": "algorithm"})


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config = inputs.config
    sections = []
    for name, study in config["studies"].items():
        contenders = study["contenders"]
        if not contenders:
            continue
        title = study["title"]
        steps = study["epochs"] * epoch_steps_of(config, study)
        caveat = (
            f"{title}: {len(seeds_of(study))} seeds per algorithm and task, {study['epochs']} epochs of {epoch_steps_of(config, study)} "
            f"steps ({steps:,} training steps per run; the thesis's general study: {THESIS_STUDIES['general']['epochs'] * THESIS_PROTOCOL['epoch_steps']:,}). "
            "Each algorithm runs at one setting for every task (the contenders at sb3-contrib's defaults, which differ from their papers' "
            "and their authors' code's as the tables at the end of this section show; the seven at Table 3.1's), "
            "so this places defaults, not tuned algorithms; the contenders bootstrap at time limits (Stable-Baselines3's behaviour), "
            "the seven treat them as terminal (Stable Baselines 2's)."
        )
        if config["scaling"]["enabled"]:
            caveat += " This is a miniature: its runs are far too short to say which algorithm is better; it shows what the chapter holds at scale."
        files = {f["kind"]: f["file"] for f in inputs.analysis if f["study"] == name and f.get("task") is None}
        compared = inputs.of_study(name, "comparisons")
        scores = inputs.of_study(name, "score_intervals")
        ranks = inputs.of_study(name, "rankings")
        blocks = [text(caveat, note=True)]
        if len(ranks):
            blocks.append(table(contender_ranks(ranks, contenders), f"{title}: each contender's rank among the study's algorithms by the mean final return R."))
        for metric in ("return", "discounted_return"):
            tests = contender_tests(compared, metric, study["algorithms"])
            if len(tests):
                blocks.append(
                    table(
                        tests,
                        f"{title}, {METRIC_LABELS[metric]}, final epoch: each contender against each other algorithm, ▲ significantly above, ▼ below, "
                        "· no significant difference, with the p-value of Welch's two-sided t-test Holm-corrected within the family of one "
                        "contender, environment, metric and window. Every test (and the last epochs' window) is in the comparisons chapter.",
                    )
                )
        pairs = contender_pairs(compared, contenders)
        if len(pairs):
            blocks.append(
                table(
                    pairs,
                    f"{title}, final epoch: the contenders against each other, Welch's two-sided t-test over the seeds, difference a − b with "
                    "its 95% interval, p Holm-corrected within the family of the study's algorithm pairs of one environment, metric and "
                    "window; ▲ a significantly above b, ▼ below, · no significant difference.",
                )
            )
        if len(scores):
            blocks.append(
                table(iqm_table(scores), f"{title}: IQM of the normalized final scores, 95% stratified bootstrap interval, per library and over all.")
            )
            blocks.append(
                figure(
                    files["scores"],
                    f"{title}: IQM, median, mean and optimality gap of the normalized final scores per algorithm, with 95% stratified bootstrap "
                    "intervals, per library and over all of them.",
                )
            )
            blocks.append(table(score_table(scores), f"{title}: every aggregate of the figure above as numbers.", collapsed=True))
        if "profiles" in files:
            blocks.append(
                figure(
                    files["profiles"], f"{title}: performance profiles, the fraction of runs scoring above τ (mean over tasks), 95% stratified bootstrap bands."
                )
            )
        improvement = contender_improvement(inputs.of_study(name, "improvement"), contenders, study["algorithms"])
        if len(improvement):
            blocks.append(
                table(
                    improvement,
                    f"{title}: probability of improvement P(contender > other), that a run of the contender scores above a run of the other on the "
                    "same task, averaged over tasks, with its 95% stratified bootstrap interval (ties count half, so it is 1 − P(other > contender)).",
                )
            )
        blocks += deviation_blocks(config, contenders, study["variants"][0], inputs.models_of)
        sections.append(section(title, *blocks))
    if not sections:
        return []
    return [chapter("contenders", "Where the contenders stand", [macro("across_method", statistics=config["statistics"])], sections)]
