"""A study's tables, read off its runs: the rows at its epoch boundaries, labelled through its
index, their aggregate, and the timing per epoch."""

from __future__ import annotations

from typing import Any

import pandas as pd

from drlbench import io, runs
from drlbench.config import LABELS
from drlbench.evaluation import EPISODE_COLUMNS
from drlbench.metrics import aggregate

#: A run's training.parquet after `run`: one row per evaluation point.
TIMING_COLUMNS = ["timesteps", "train_wall_s", "train_cpu_s", "eval_wall_s", "eval_cpu_s", "episodes"]


def study_rows(index: pd.DataFrame, rows: pd.DataFrame, epoch_steps: int, epochs: int) -> pd.DataFrame:
    """A study's view of its runs' evaluation rows: the rows at its epoch boundaries
    (timesteps = epoch x epoch_steps, epoch 0..epochs), labelled through its index.

    index: (labels..., run); rows: (run, timesteps, ...). Returns labels, run, epoch, timesteps,
    then the rows' other columns; labels whose run has no rows are absent."""
    at_boundary = (rows["timesteps"] % epoch_steps == 0) & (rows["timesteps"] <= epochs * epoch_steps)
    rows = rows[at_boundary]
    labelled = index.merge(rows, on="run", how="inner", validate="many_to_many")
    labelled.insert(len(index.columns), "epoch", (labelled["timesteps"] // epoch_steps).astype("int64"))
    return labelled.sort_values([*LABELS, "epoch"], kind="stable").reset_index(drop=True)


def study_timing(index: pd.DataFrame, timing: pd.DataFrame, epoch_steps: int, epochs: int) -> pd.DataFrame:
    """Per label and epoch: the training time of the epoch (the sum over the run's evaluation
    intervals inside it; NaN at epoch 0) and that boundary's evaluation time.

    timing: (run, timesteps, train_wall_s, train_cpu_s, eval_wall_s, eval_cpu_s, episodes), one
    row per evaluation point of the run, train times for the interval since the previous point."""
    timing = timing[timing["timesteps"] <= epochs * epoch_steps].copy()
    timing["epoch"] = -(-timing["timesteps"] // epoch_steps)  # the epoch an interval ends in
    train = timing.groupby(["run", "epoch"])[["train_wall_s", "train_cpu_s"]].sum(min_count=1).reset_index()
    boundary = timing[timing["timesteps"] % epoch_steps == 0][["run", "epoch", "timesteps", "eval_wall_s", "eval_cpu_s", "episodes"]]
    per_run = boundary.merge(train, on=["run", "epoch"], how="left")
    labelled = index.merge(per_run, on="run", how="inner")
    return labelled[[*LABELS, "run", "epoch", *TIMING_COLUMNS]].sort_values([*LABELS, "epoch"], kind="stable").reset_index(drop=True)


def aggregate_study(index_records: list[dict[str, Any]], evaluation: list[str], epoch_steps: int, epochs: int) -> dict[str, pd.DataFrame]:
    """A study's tables from its runs' evaluation files (all of them, or the finished ones) and
    the timing tables their jobs wrote beside them: its index with a `finished` flag per label,
    its episodes, their aggregate, and the timing per epoch."""
    index = pd.DataFrame(index_records, columns=[*LABELS, "run"]).astype({"seed": "int64"})
    rows = io.read_tables(evaluation) if evaluation else pd.DataFrame(columns=["run", "timesteps", *EPISODE_COLUMNS])
    training = [runs.run_outputs(key)["training"] for key in dict.fromkeys(rows["run"])]
    timing = io.read_tables(training) if training else pd.DataFrame(columns=["run", *TIMING_COLUMNS])
    index["finished"] = index["run"].isin(set(rows["run"]))
    episodes = study_rows(index[[*LABELS, "run"]], rows.astype({"timesteps": "int64"}), epoch_steps, epochs)
    return {
        "index": index,
        "episodes": episodes,
        "aggregate": aggregate(episodes),
        "timing": study_timing(index[[*LABELS, "run"]], timing.astype({"timesteps": "int64"}), epoch_steps, epochs),
    }
