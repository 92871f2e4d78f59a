"""The thesis's claims, tested: every claim this configuration can evaluate, with its test and
verdict, and those on what it does not run."""

from __future__ import annotations

from typing import Any

from drlbench.report.blocks import chapter, macro, section, table, text
from drlbench.report.format import claims_table, later_epochs
from drlbench.report.inputs import Inputs
from drlbench.stats.hypothesis import MOST_SEEDS


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config, claims = inputs.config, inputs.stats["claims"]
    statistics = config["statistics"]
    intro = [
        macro("claims_method", later_epochs=later_epochs(config), statistics=statistics, most_seeds=MOST_SEEDS),
        text(f"Level α = {statistics['alpha']}; seeds needed for power {statistics['power']}."),
    ]
    evaluated = claims[claims["verdict"] != "not run here"]
    rest = claims[claims["verdict"] == "not run here"]
    sections = [
        section(
            "Evaluated here",
            table(
                claims_table(evaluated, config),
                "Every claim this configuration can evaluate: the thesis's "
                "words, how they were read, the test, the deciding p-value before and after Holm's "
                "correction, the verdict, and the seeds per arm a conclusive answer would need.",
            )
            if len(evaluated)
            else text("No claim can be evaluated on this configuration's finished runs."),
        ),
        section(
            "Not run here",
            table(
                claims_table(rest, config)[["claim", "where", "the thesis", "environment", "comparison", "test, Holm family"]],
                "Claims on what this configuration does not run.",
                collapsed=True,
            )
            if len(rest)
            else None,
        ),
    ]
    return [chapter("claims", "The thesis's claims, tested", intro, sections)]
