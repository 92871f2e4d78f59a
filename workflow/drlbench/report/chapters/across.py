"""Aggregates across tasks: per study (but a contenders study, whose chapter has its own), the
normalized scores' aggregates, performance profiles and probability of improvement."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from drlbench.report.blocks import chapter, figure, macro, section, table
from drlbench.report.format import number, score_table
from drlbench.report.inputs import Inputs


def improvement_table(improvement: pd.DataFrame) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "scope": improvement["scope"],
            "X": improvement["x"],
            "Y": improvement["y"],
            "P(X > Y) [95% CI]": [
                f"{number(p)} [{number(lo)}, {number(hi)}]" for p, lo, hi in zip(improvement["probability"], improvement["low"], improvement["high"])
            ],
            "tasks": improvement["tasks"],
        }
    )


def reference_score_table(config: Mapping[str, Any]) -> pd.DataFrame:
    studied = {env for study in config["studies"].values() for env in study["environments"]}
    return pd.DataFrame(
        [
            {"environment": env, "score 1 (R1)": entry["score"], "source": entry["source"]}
            for env, entry in config["statistics"]["reference_scores"].items()
            if env in studied
        ]
    )


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config = inputs.config
    sections = []
    for name, study in config["studies"].items():
        files = {f["kind"]: f["file"] for f in inputs.analysis if f["study"] == name and f.get("task") is None}
        scores = inputs.of_study(name, "score_intervals")
        if not len(scores) or study["contenders"]:  # a contenders study's aggregates are its own chapter's
            continue
        title = study["title"]
        sections.append(
            section(
                title,
                figure(
                    files["scores"],
                    f"{title}: IQM, median, mean and optimality gap of the normalized final scores per algorithm, with 95% "
                    "stratified bootstrap intervals, per library and over all of them.",
                ),
                table(score_table(scores), f"{title}: the aggregates of the figure above as numbers."),
                figure(
                    files["profiles"],
                    f"{title}: performance profiles, the fraction of runs scoring above τ (mean over tasks), with 95% stratified bootstrap bands.",
                ),
                table(
                    improvement_table(inputs.of_study(name, "improvement")),
                    f"{title}: probability of improvement P(X > Y) that a run of X scores above a run of Y on the same task, "
                    "averaged over tasks, with its 95% stratified bootstrap interval.",
                    collapsed=True,
                ),
            )
        )
    intro = [
        macro("across_method", statistics=config["statistics"]),
        table(reference_score_table(config), "The reference scores R1 (normalized score 1) per environment."),
    ]
    return [chapter("across", "Aggregates across tasks", intro, sections)]
