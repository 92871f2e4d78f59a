"""What the report is built from, read once: every chapter takes these Inputs by name
(chapters.<chapter>.chapters(inputs))."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import pandas as pd

from drlbench.store import outputs


@dataclass(frozen=True)
class Inputs:
    """config: the config the report reads. index, aggregate, timing, cpu_kinds: {study: its
    table} (cpu_kinds: the kinds of CPU its runs ran on, drlbench.analysis.cpu_kinds). stats:
    the statistics rule's tables by name. figures: the studies' figures (products.Figure data
    with their `file`). analysis: the analysis figures as {study, task (None across tasks), kind,
    file}. manifests: the manifests of one run per configuration. environments: the measured
    environments table."""

    config: Mapping[str, Any]
    index: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    aggregate: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    timing: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    cpu_kinds: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    stats: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    figures: Sequence[Mapping[str, Any]] = ()
    analysis: Sequence[Mapping[str, Any]] = ()
    manifests: Sequence[Mapping[str, Any]] = ()
    environments: pd.DataFrame | None = None

    @classmethod
    def read(
        cls,
        config: Mapping[str, Any],
        environments: str,
        indexes: Mapping[str, str],
        aggregates: Mapping[str, str],
        timings: Mapping[str, str],
        figures: Sequence[Mapping[str, Any]],
        manifests: Sequence[str],
        statistics: Mapping[str, str],
        analysis: Sequence[Mapping[str, Any]],
        cpu_kinds: Mapping[str, str],
    ) -> Inputs:
        """From the pipeline's paths: indexes, aggregates, timings, cpu_kinds: {study: path};
        statistics: table name -> path; manifests: paths; figures and analysis as the fields take
        them."""
        studies = list(config["studies"])
        return cls(
            config=config,
            index={name: outputs.read_table(indexes[name]) for name in studies},
            aggregate={name: outputs.read_table(aggregates[name]) for name in studies},
            timing={name: outputs.read_table(timings[name]) for name in studies},
            cpu_kinds={name: outputs.read_table(cpu_kinds[name]) for name in studies},
            stats={name: outputs.read_table(path) for name, path in statistics.items()},
            figures=figures,
            analysis=analysis,
            manifests=[outputs.read_manifest(path) for path in manifests],
            environments=outputs.read_table(environments),
        )

    @cached_property
    def all_index(self) -> pd.DataFrame:
        """Every study's index, one after the other."""
        return pd.concat(self.index.values(), ignore_index=True)

    @cached_property
    def models_of(self) -> dict[tuple[str, str], list[dict[str, Any]]]:
        """(algo, variant) -> the models its finished runs recorded (their manifests' `model`)."""
        by_key = {m["key"]: m["model"] for m in self.manifests}
        models: dict[tuple[str, str], list[dict[str, Any]]] = {}
        if not by_key:
            return models
        for algo, variant, run in self.all_index[["algo", "variant", "run"]].drop_duplicates().itertuples(index=False):
            if run in by_key:
                models.setdefault((algo, variant), []).append(by_key[run])
        return models

    def of_study(self, name: str, table: str) -> pd.DataFrame:
        """A statistics table's rows of one study."""
        frame = self.stats[table]
        return frame[frame["study"] == name]
