"""Comparisons that hold up: per study, every test of J and R, pairs of algorithms and an
algorithm's arms, at the final epoch and over the later epochs."""

from __future__ import annotations

from typing import Any

from drlbench.plan.config import last_k_of
from drlbench.report.blocks import chapter, macro, section, table
from drlbench.report.format import comparison_table, later_epochs
from drlbench.report.inputs import Inputs


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config = inputs.config
    sections = []
    for name, study in config["studies"].items():
        k = last_k_of(config, study)
        rows = inputs.of_study(name, "comparisons")
        rows = rows[rows["metric"].isin(["discounted_return", "return"])]
        if len(rows):
            share = f"{int(rows['significant'].sum())} of {len(rows)} tests significant after Holm's correction"
            sections.append(
                section(
                    study["title"],
                    table(
                        comparison_table(rows),
                        (
                            f"{study['title']}, J and R: every pair of algorithms (kind 'algorithms') and every algorithm's arms "
                            f"(kind 'arms'), at the final epoch and over the last {k} epochs; {share}. Every metric is in "
                            "results/statistics/comparisons.parquet."
                        ),
                    ),
                )
            )
    intro = [macro("comparisons_method", later_epochs=later_epochs(config), statistics=config["statistics"])]
    return [chapter("comparisons", "Comparisons that hold up", intro, sections)]
