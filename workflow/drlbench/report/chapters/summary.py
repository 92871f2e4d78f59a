"""Summary: what was found. The claims' verdicts, then per study the best arm per environment and
the rankings."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from drlbench.analysis.comparisons import arm_names
from drlbench.plan.thesis_claims import TESTED, VERDICTS
from drlbench.report.blocks import chapter, section, table, text
from drlbench.report.format import cell, claims_table
from drlbench.report.inputs import Inputs
from drlbench.report.scale import AT_THIS_SCALE, below_thesis_scale, scaled_verdict


def best_table(aggregate: pd.DataFrame, comparisons: pd.DataFrame, metric: str = "return") -> pd.DataFrame:
    """Per environment: the arm with the highest mean `metric` at the environment's final epoch,
    its mean ± 95% CI, and the arms whose Holm-corrected Welch test against it (final epoch) is not
    significant, i.e. that these seeds cannot tell from the best."""
    if aggregate.empty:
        return pd.DataFrame(columns=["environment", "epoch", "best", f"{metric}: mean ± 95% CI", "not distinguishable from the best"])
    names = arm_names(aggregate)
    data = aggregate[aggregate["metric"] == metric]
    final = data[data["epoch"] == data.groupby(["library", "task"])["epoch"].transform("max")]
    rows = []
    for (library, task), group in final.groupby(["library", "task"], sort=False):
        best = group.loc[group["mean"].idxmax()] if group["mean"].notna().any() else group.iloc[0]
        name = names[(best["algo"], best["variant"])]
        tested = comparisons[
            (comparisons["library"] == library)
            & (comparisons["task"] == task)
            & (comparisons["metric"] == metric)
            & (comparisons["window"] == "final")
            & ((comparisons["a"] == name) | (comparisons["b"] == name))
        ]
        ties = [b if a == name else a for a, b in zip(tested.loc[~tested["significant"], "a"], tested.loc[~tested["significant"], "b"])]
        rows.append(
            {
                "environment": f"{library}/{task}",
                "epoch": int(best["epoch"]),
                "best": name,
                f"{metric}: mean ± 95% CI": cell(best["mean"], best["ci_low"], best["ci_high"], int(best["n"])),
                "not distinguishable from the best": ", ".join(ties) if ties else ("none" if len(tested) else "not tested"),
            }
        )
    return pd.DataFrame(rows)


def verdict_counts(claims: pd.DataFrame, config: Mapping[str, Any]) -> pd.DataFrame:
    """Claims per verdict, per thesis section and in all; a tested verdict's column says 'at
    this scale' where a study reached one below the thesis's scale (below_thesis_scale)."""
    counts = claims.groupby(["section", "verdict"]).size().unstack(fill_value=0)
    counts = counts.reindex(columns=list(VERDICTS), fill_value=0)
    thesis_scale = not below_thesis_scale(config, claims)
    counts = counts.rename(columns={v: scaled_verdict(v, thesis_scale) for v in VERDICTS})
    counts.loc["all"] = counts.sum()
    counts["claims"] = counts.sum(axis=1)
    counts.columns.name = None
    return counts.reset_index().rename(columns={"section": "thesis section"})


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config, stats = inputs.config, inputs.stats
    claims = stats["claims"]
    evaluated = claims[claims["verdict"].isin(TESTED)]
    counts = claims["verdict"].value_counts()
    sections = []
    for name, study in config["studies"].items():
        best = best_table(inputs.aggregate[name], inputs.of_study(name, "comparisons"))
        rankings = inputs.of_study(name, "rankings").drop(columns="study").dropna(axis=1, how="all").round(2)
        sections.append(
            section(
                study["title"],
                table(
                    best,
                    f"{study['title']}: per environment, the arm with the highest mean undiscounted return R at the "
                    "final epoch, its 95% Student-t interval over seeds, and the arms that Welch's test (Holm-corrected within "
                    "the environment's pairs) cannot tell from it at these seeds.",
                )
                if len(best)
                else None,
                table(
                    rankings,
                    "Rank per environment by the mean final R (1 = highest), the mean rank per library side by side and "
                    "over all environments: the thesis's central finding is that rankings change between libraries.",
                )
                if len(rankings) and rankings.shape[1] > 3
                else None,
            )
        )
    below = below_thesis_scale(config, claims)
    tested = ", ".join(f"{counts.get(v, 0)} {v}" for v in TESTED)
    untested = ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICTS if v not in TESTED)
    intro = [
        text(
            f"{len(claims)} comparative claims of the thesis's Chapter 4 were tested on these results: "
            + (f"{AT_THIS_SCALE} (the note at the top), " if below else "")
            + f"{tested}; {untested} ({len(evaluated)} could be tested here; the others need environments or algorithms this "
            "configuration does not run, or epochs its runs have not reached yet). "
            + ("A verdict at this scale says what these runs show, not whether the thesis is right. " if below else "")
            + "Chapter 'The thesis's claims, tested' gives each one with its test."
        )
    ]
    decided = claims[claims["verdict"].isin(["confirmed", "contradicted"])]
    sections.insert(
        0,
        section(
            "The thesis's claims",
            table(
                verdict_counts(claims, config),
                "Claims per verdict and thesis section. Confirmed: significant in the claimed direction "
                "after Holm's correction; contradicted: significant the other way; not significant: "
                "neither, at these seeds" + (f"; '{AT_THIS_SCALE}': at this run's steps and seeds, not the thesis's." if below else "."),
            ),
            table(
                claims_table(decided, config)[["claim", "where", "the thesis", "environment", "comparison", "epochs", "verdict", "n", "p (Holm)"]],
                "The claims these results decide, confirmed or contradicted.",
            )
            if len(decided)
            else None,
        ),
    )
    return [chapter("summary", "Summary: what was found", intro, sections)]
