"""The statistics rule's tables, from the studies' per-seed and aggregate tables: comparisons,
the thesis's claims, normalized scores and their aggregates, and the published numbers."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from drlbench.analysis.aggregation import AGGREGATE_COLUMNS
from drlbench.analysis.claims import verdicts
from drlbench.analysis.comparisons import COMPARISON_COLUMNS, comparisons
from drlbench.analysis.published import load_published, published_table
from drlbench.analysis.scores import improvement, normalized_scores, profiles, rankings, score_intervals
from drlbench.plan.config import epoch_steps_of, last_k_of, seeds_of
from drlbench.plan.products import STATISTICS_TABLES
from drlbench.plan.thesis_claims import load_claims
from drlbench.store import outputs


def statistics_tables(
    config: Mapping[str, Any], seeds: Mapping[str, str], aggregates: Mapping[str, str], claims: str, published: str
) -> dict[str, pd.DataFrame]:
    """Every table of the statistics rule (products.STATISTICS_TABLES), from the studies' per-seed
    and aggregate tables ({study: path}), the claims file and the published numbers."""
    options = config["statistics"]
    alpha, power = options["alpha"], options["power"]
    resamples, seed = options["bootstrap"]["resamples"], options["bootstrap"]["seed"]
    per_seed = {name: outputs.read_table(seeds[name]) for name in config["studies"]}
    compared = [
        comparisons(
            table,
            config["studies"][name]["contrast"],
            alpha,
            power,
            last_k_of(config, config["studies"][name]),
            config["studies"][name]["contenders"],
        )
        for name, table in per_seed.items()
        if len(table)
    ]
    scores = [normalized_scores(table, options["reference_scores"]) for table in per_seed.values() if len(table)]
    scores = pd.concat(scores, ignore_index=True) if scores else normalized_scores(next(iter(per_seed.values())), {})
    by_study = [group for _, group in scores.groupby("study", sort=False)]

    def each(function, *args):
        frames = [function(group, *args) for group in by_study]
        return pd.concat(frames, ignore_index=True) if frames else function(scores, *args)

    tables = {
        "comparisons": pd.concat(compared, ignore_index=True) if compared else pd.DataFrame(columns=COMPARISON_COLUMNS),
        "claims": verdicts(load_claims(claims), config, per_seed),
        "scores": scores,
        "score_intervals": each(score_intervals, resamples, seed),
        "profiles": each(profiles, resamples, seed),
        "improvement": each(improvement, resamples, seed),
        "rankings": each(rankings),
    }
    sources, results = load_published(published)
    name = config["statistics"]["published_study"]
    study = config["studies"].get(name)  # not among the selected studies: nothing to set beside them
    tables["published"] = published_table(
        outputs.read_table(aggregates[name]) if study else pd.DataFrame(columns=AGGREGATE_COLUMNS),
        results,
        sources,
        epoch_steps=epoch_steps_of(config, study) if study else 1,
        eval_steps=config["protocol"]["eval_steps"],
        seeds_expected=len(seeds_of(study)) if study else 0,
        our_versions={name: entry["id"] for name, entry in config["environments"].items()},
    )
    if tuple(tables) != STATISTICS_TABLES:
        raise RuntimeError(f"the statistics tables {list(tables)} are not products.STATISTICS_TABLES {list(STATISTICS_TABLES)}")
    return tables
