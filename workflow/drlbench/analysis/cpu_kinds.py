"""The kinds of CPU behind a study's runs (drlbench.plan.cpu_kind), read off their manifests: an
execution record stated beside the results, never a factor of the design (no comparison reads
it). A run whose training processes ran on two kinds has rows from both."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from drlbench.plan.config import LABELS
from drlbench.plan.cpu_kind import UNRECORDED, kinds_of

#: Between a run's kinds in its `cpu_kinds` cell (a kind's name has no comma: name_of).
SEPARATOR = ", "
#: The table's columns (results/{study}/cpu_kinds.parquet; the export's runs table has the last two).
COLUMNS = [*LABELS, "run", "cpu_kinds", "spans_kinds"]


def run_kinds(manifest: Mapping[str, Any]) -> list[str]:
    """The distinct kinds a run's training processes ran on, in the order it first ran on each
    (UNRECORDED for those its manifest does not record: one written before kinds were)."""
    return list(dict.fromkeys(kinds_of(manifest)))


def run_columns(manifest: Mapping[str, Any]) -> dict[str, Any]:
    """A run's `cpu_kinds` (run_kinds joined by SEPARATOR) and `spans_kinds` (more than one of
    them; UNRECORDED counts as one of its own)."""
    kinds = run_kinds(manifest)
    return {"cpu_kinds": SEPARATOR.join(kinds), "spans_kinds": len(kinds) > 1}


def kinds_table(index: pd.DataFrame, manifests: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """The COLUMNS table of a study: one row per label of `index` (labels and run) whose run has
    a manifest in `manifests` (run key -> manifest), in the index's order, with run_columns."""
    rows = [row | run_columns(manifests[row["run"]]) for row in index[[*LABELS, "run"]].to_dict("records") if row["run"] in manifests]
    types = {column: "string" for column in COLUMNS if column not in ("seed", "spans_kinds")}
    return pd.DataFrame(rows, columns=COLUMNS).astype(types | {"seed": "int64", "spans_kinds": "bool"})


def kinds_in(cell: str) -> list[str]:
    """The kinds of one `cpu_kinds` cell, in its order."""
    return cell.split(SEPARATOR)


def kind_counts(table: pd.DataFrame) -> dict[str, int]:
    """Kind -> how many distinct runs of `table` (cpu_kinds per run) ran on it, a run of two
    kinds counted under each; the most runs first, UNRECORDED after the recorded kinds."""
    per_run = table.drop_duplicates("run")
    counts: dict[str, int] = {}
    for cell in per_run["cpu_kinds"]:
        for kind in kinds_in(cell):
            counts[kind] = counts.get(kind, 0) + 1
    return dict(sorted(counts.items(), key=lambda item: (item[0] == UNRECORDED, -item[1], item[0])))


def spanning_runs(table: pd.DataFrame) -> list[str]:
    """The runs of `table` that ran on more than one kind, in its order."""
    return list(dict.fromkeys(table.loc[table["spans_kinds"].astype(bool), "run"]))
