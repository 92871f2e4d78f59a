"""The statistics rule's tables, from the studies' per-seed and aggregate tables: comparisons,
the thesis's claims, normalized scores and their aggregates, and the published numbers."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from drlbench.analysis.aggregation import AGGREGATE_COLUMNS
from drlbench.analysis.claims import evaluate
from drlbench.analysis.comparisons import COMPARISON_COLUMNS, comparisons
from drlbench.analysis.published import load_published, published_table
from drlbench.analysis.scores import improvement, normalized_scores, profiles, rankings, score_intervals
from drlbench.jobs import outputs
from drlbench.plan.claims import load_claims
from drlbench.plan.config import epoch_steps_of, seeds_of


def statistics_tables(config: Mapping[str, Any], seeds: Sequence[str], aggregates: Sequence[str], claims: str, published: str) -> dict[str, pd.DataFrame]:
    """Every table of the statistics rule, from the studies' per-seed and aggregate tables (paths,
    in the order of config['studies']), the claims file and the published numbers."""
    options = config["statistics"]
    alpha, power, last_k = options["alpha"], options["power"], options["last_epochs"]
    resamples, seed = options["bootstrap"]["resamples"], options["bootstrap"]["seed"]
    per_seed = {name: outputs.read_table(path) for name, path in zip(config["studies"], seeds)}
    compared = [comparisons(table, config["studies"][name].get("contrast"), alpha, power, last_k) for name, table in per_seed.items() if len(table)]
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
        outputs.read_table(dict(zip(config["studies"], aggregates))["general"]) if general else pd.DataFrame(columns=AGGREGATE_COLUMNS),
        results,
        sources,
        epoch_steps=epoch_steps_of(config, general) if general else 1,
        eval_steps=config["protocol"]["eval_steps"],
        seeds_expected=len(seeds_of(general)) if general else 0,
        our_versions={name: entry["id"] for name, entry in config["environments"].items()},
    )
    return tables
