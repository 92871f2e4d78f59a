"""What the report says of the kinds of CPU behind each study's runs (the aggregate's cpu_kinds
tables, drlbench.analysis.cpu_kinds): the method chapter's tables, and the one sentence beside a
study's results where its runs came from more than one kind."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from drlbench.analysis.cpu_kinds import kind_counts, kinds_in, spanning_runs
from drlbench.plan.cpu_kind import UNRECORDED

#: What two kinds' rows do (README, "Reproducible"): the sentence beside a study's results says it.
DRIFT = "rows of different kinds agree at first and drift apart with training"
#: The method chapter's words on the kinds, before its tables.
INTRO = (
    "The kinds of CPU each study's runs were trained on, as their manifests record them for each training process "
    "(drlbench.plan.cpu_kind: the vendor, family, model and stepping, the CPU's flags and the code paths torch and numpy "
    f"take there). On one kind a run rebuilt has identical rows; {DRIFT}. A kind is not a factor of the design: every "
    f"comparison pools the runs of all kinds. '{UNRECORDED}': a run whose manifest was written before kinds were recorded."
)


def plural(count: int, word: str) -> str:
    """'1 run', '2 runs'."""
    return f"{count} {word}{'' if count == 1 else 's'}"


def kinds_per_study(tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per study and kind (kind_counts' order): the distinct runs that ran on it, and of them
    those that ran on another kind as well."""
    rows = []
    for study, table in tables.items():
        spanning = set(spanning_runs(table))
        per_run = table.drop_duplicates("run")
        for kind, runs in kind_counts(table).items():
            on_it = per_run[[kind in kinds_in(cell) for cell in per_run["cpu_kinds"]]]
            rows.append({"study": study, "CPU kind": kind, "runs": runs, "of them also on another kind": int(on_it["run"].isin(spanning).sum())})
    return pd.DataFrame(rows, columns=["study", "CPU kind", "runs", "of them also on another kind"])


def spanning_table(tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per study, each run that ran on more than one kind, and its kinds in the order it ran on them."""
    rows = [
        {"study": study, "run": run, "CPU kinds, in order": kinds}
        for study, table in tables.items()
        for run, kinds in table.drop_duplicates("run").loc[lambda t: t["spans_kinds"], ["run", "cpu_kinds"]].itertuples(index=False)
    ]
    return pd.DataFrame(rows, columns=["study", "run", "CPU kinds, in order"])


def mixed_sentence(table: pd.DataFrame | None) -> str | None:
    """The sentence beside a study's results where its runs (its cpu_kinds table) came from more
    than one kind, a kind not recorded beside recorded ones included; else None."""
    if table is None or len(counts := kind_counts(table)) < 2:
        return None
    unrecorded = counts.pop(UNRECORDED, 0)
    spanning = len(spanning_runs(table))
    kinds = plural(len(counts), "recorded kind" if unrecorded else "kind")
    extras = []
    if spanning:
        extras.append(f"{plural(spanning, 'run')} on more than one")
    if unrecorded:
        extras.append(f"{plural(unrecorded, 'run')} of a kind not recorded")
    with_extras = f", with {' and '.join(extras)}" if extras else ""
    return f"Its runs came from {kinds} of CPU{with_extras} (see the method chapter): {DRIFT}."
