"""How the report writes a value, and the tables more than one chapter shows: the comparisons,
the claims and the aggregate scores, one row per row of the pipeline's table."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from drlbench.plan.config import last_k_of
from drlbench.report.labels import METRIC_LABELS
from drlbench.report.scale import scaled_verdict, study_scale
from drlbench.stats.hypothesis import MOST_SEEDS


def number(value: float, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return "–"
    return f"{value:.{digits}g}"


def seeds(value: float) -> str:
    """Seeds needed: inf is more than statistics.seeds_needed searches."""
    return f"> {MOST_SEEDS}" if value == np.inf else number(value, 6)


def show(value: Any) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def cell(mean: float, low: float, high: float, n: int, epoch: int | None = None) -> str:
    """'mean ± half-width of the 95% CI (n=..., epoch ...)'."""
    return f"{mean:.2f} ± {(high - low) / 2:.2f} (n={n}" + (f", epoch {epoch})" if epoch is not None else ")")


def unmarked(quote: str) -> str:
    """A quote of the thesis's text without its markup: *emphasis* and $math$ as plain words."""
    quote = re.sub(r"\$\s*([^$]+?)\s*\$", r"\1", quote)
    return " ".join(re.sub(r"\*([^*]+)\*", r"\1", quote).split())


def later_epochs(config: Mapping[str, Any]) -> str:
    """Each study's window of the later epochs, for the method texts: '4 of 8 epochs (general), ...'."""
    return ", ".join(f"{last_k_of(config, study)} of {study['epochs']} epochs ({name})" for name, study in config["studies"].items())


def comparison_table(comparisons: pd.DataFrame) -> pd.DataFrame:
    """The comparisons of one study for the report: one row per test."""
    c = comparisons
    return pd.DataFrame(
        {
            "environment": c["library"] + "/" + c["task"],
            "metric": c["metric"].map(lambda m: METRIC_LABELS[m].split(" (")[0]),
            "window": c["window"] + " (epochs " + c["epochs"] + ")",
            "a": c["a"],
            "b": c["b"],
            "mean a": c["mean_a"].map(lambda v: number(v, 4)),
            "mean b": c["mean_b"].map(lambda v: number(v, 4)),
            "a − b [95% CI]": [f"{number(d, 3)} [{number(lo, 3)}, {number(hi, 3)}]" for d, lo, hi in zip(c["difference"], c["ci_low"], c["ci_high"])],
            "n": c["n_a"].astype(str) + " / " + c["n_b"].astype(str),
            "t": c["t"].map(number),
            "df": c["df"].map(number),
            "p": c["p"].map(number),
            "p (Holm)": c["p_holm"].map(number),
            "family size": c["family_size"],
            "significant": np.where(c["significant"], "yes", "no"),
            "effect size d": c["effect_size"].map(number),
            "seeds needed": c["seeds_needed"].map(seeds),
        }
    )


def claims_table(claims: pd.DataFrame, config: Mapping[str, Any]) -> pd.DataFrame:
    """Every claim with its reading, test and verdict, for the report; a verdict reached below
    the thesis's scale says so ('contradicted at this scale')."""
    thesis_scale = {name: study_scale(config, name)["thesis_scale"] for name in config["studies"]}

    def comparison(row) -> str:
        versus = f" than {row['versus']}" if row["versus"] else ""
        variant = f" ({row['variant']})" if isinstance(row["variant"], str) else ""
        return f"{row['algorithm']}{variant} {row['claim'].replace('_', ' ')}{versus}"

    return pd.DataFrame(
        {
            "claim": claims["id"],
            "where": [f"§{s}" + (f", Fig. {f}" if isinstance(f, str) else "") for s, f in zip(claims["section"], claims["figure"])],
            "the thesis": claims["quote"].map(unmarked),
            "environment": claims["environment"] + " (" + claims["study"] + ")",
            "metric": claims["metric"].map(lambda m: METRIC_LABELS[m].split(" (")[0]),
            "comparison": [comparison(row) for _, row in claims.iterrows()],
            "epochs": claims["window"].fillna("–"),
            "verdict": [scaled_verdict(v, thesis_scale.get(study, True)) for v, study in zip(claims["verdict"], claims["study"])],
            "n": claims["n"].map(lambda n: "–" if pd.isna(n) else str(int(n))),
            "difference": claims["difference"].map(lambda v: number(v, 3)),
            "p": claims["p"].map(number),
            "p (Holm)": claims["p_holm"].map(number),
            "seeds needed": claims["seeds_needed"].map(seeds),
            "test, Holm family": [
                f"{t.split(',')[0]}; {f}" if isinstance(t, str) else (r or "") for t, f, r in zip(claims["test"], claims["family"], claims["reason"])
            ],
        }
    )


def score_table(score_intervals: pd.DataFrame) -> pd.DataFrame:
    """Rows: scope and arm; columns: each aggregate as 'value [low, high]'."""
    frame = score_intervals.assign(
        text=[f"{number(v)} [{number(lo)}, {number(hi)}]" for v, lo, hi in zip(score_intervals["value"], score_intervals["low"], score_intervals["high"])]
    )
    table = frame.pivot_table(index=["scope", "arm", "tasks", "runs"], columns="statistic", values="text", aggfunc="first", sort=False)
    table.columns.name = None
    return table.reset_index()
