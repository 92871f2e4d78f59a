"""A study's tables, read off its runs: the rows at its epoch boundaries, labelled through its
index, their aggregate, and the timing per epoch."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from drlbench import io, runs
from drlbench.config import LABELS
from drlbench.evaluation import EPISODE_COLUMNS
from drlbench.metrics import aggregate_seeds, seed_means, spans

#: A run's training.parquet after `run`: one row per evaluation point.
TIMING_COLUMNS = ["timesteps", "train_wall_s", "train_cpu_s", "eval_wall_s", "eval_cpu_s", "episodes"]


def study_rows(index: pd.DataFrame, rows: pd.DataFrame, epoch_steps: int, epochs: int) -> pd.DataFrame:
    """A study's view of its runs' evaluation rows: the rows at its epoch boundaries
    (timesteps = epoch x epoch_steps, epoch 0..epochs), labelled through its index.

    index: (labels..., run); rows: (run, timesteps, ...). Returns labels, run, epoch, timesteps,
    then the rows' other columns, labels and run categorical; labels whose run has no rows are absent."""
    at_boundary = (rows["timesteps"] % epoch_steps == 0) & (rows["timesteps"] <= epochs * epoch_steps)
    rows = rows[at_boundary]
    # Millions of rows: a label or run key costs each one a code, not a copy of the string (the
    # categories sort as the strings do, so the order below is theirs).
    rows = rows.astype({"run": "category"})
    index = index.astype({column: "category" for column in index.columns if column != "seed"})
    # The order is (labels, epoch), stable: each label's rank in label order and the epoch are
    # integers, whose lexsort is many times faster than sorting millions of rows by six columns.
    rank = np.empty(len(index), dtype=np.int64)
    rank[np.lexsort([index[column].to_numpy() for column in reversed(LABELS)])] = np.arange(len(index))
    # The index in label order first: the merge keeps it, so the rows usually come out in order.
    labelled = index.assign(_rank=rank).sort_values("_rank").merge(rows, on="run", how="inner", validate="many_to_many")
    labelled.insert(len(index.columns), "epoch", (labelled["timesteps"] // epoch_steps).astype("int64"))
    order = np.lexsort([labelled["epoch"].to_numpy(), labelled.pop("_rank").to_numpy()])
    if (order == np.arange(len(order))).all():  # already in order: spare a copy of millions of rows
        return labelled.reset_index(drop=True)
    return labelled.take(order).reset_index(drop=True)


def plain(frame: pd.DataFrame) -> pd.DataFrame:
    """Categorical columns back to strings: the tables the other steps read keep their dtypes."""
    return frame.astype({column: "str" for column in frame.columns if isinstance(frame[column].dtype, pd.CategoricalDtype)})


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


def epochs_done(index: pd.DataFrame, episodes: pd.DataFrame, epochs: int, partial: bool) -> pd.Series:
    """Per index row: how many of the study's epochs 0..epochs its run has rows at (0 without
    rows). Unless partial, a run lacking any of them raises ValueError naming the run, its labels
    and the epochs it lacks: its rows would otherwise silently leave the later epochs' means."""
    have = episodes.groupby("run")["epoch"].unique().map(set)
    done = index["run"].map(lambda run: len(have.get(run, set())))
    lacking = index[done < epochs + 1].drop_duplicates("run")
    if partial or lacking.empty:
        return done
    lines = [
        f"{row.run} ({row.study}, {row.library}/{row.task}, {row.algo}, {row.variant}, seed {row.seed}): "
        f"no rows at epochs {spans(sorted(set(range(epochs + 1)) - have.get(row.run, set())))} of 0-{epochs}"
        for row in lacking.itertuples()
    ]
    more = f"\n  and {len(lines) - 10} more" if len(lines) > 10 else ""
    raise ValueError(
        f"{len(lines)} runs lack evaluation rows at some of the study's epoch boundaries:\n  " + "\n  ".join(lines[:10]) + more
        + "\nDelete each one's results/runs/<run>/ and rerun snakemake (it trains those runs again), or look at the "
        "rest with --config partial=True."
    )


def aggregate_study(index_records: list[dict[str, Any]], evaluation: list[str], epoch_steps: int, epochs: int,
                    partial: bool = False) -> dict[str, pd.DataFrame]:
    """A study's tables from its runs' evaluation files (all of them, or with partial the finished
    ones) and the timing tables their jobs wrote beside them: its index with `epochs_done` (of the
    study's epochs 0..epochs, those its run has rows at) and `finished` (all of them) per label,
    its episodes, their per-seed means (metrics.seed_means), their aggregate, and the timing per
    epoch. Unless partial, a run lacking any of
    the study's epochs fails it (epochs_done); with partial, its rows count at the epochs it has."""
    index = pd.DataFrame(index_records, columns=[*LABELS, "run"]).astype({"seed": "int64"})
    rows = io.read_run_tables([runs.key_of_output(path) for path in evaluation], evaluation, ["timesteps", *EPISODE_COLUMNS])
    training = [runs.run_outputs(key)["training"] for key in rows["run"].unique()]  # in order of appearance
    timing = io.read_tables(training) if training else pd.DataFrame(columns=["run", *TIMING_COLUMNS])
    episodes = study_rows(index[[*LABELS, "run"]], rows.astype({"timesteps": "int64"}), epoch_steps, epochs)
    del rows  # millions of rows: free them before the per-seed means
    index["epochs_done"] = epochs_done(index, episodes, epochs, partial).astype("int64")
    index["finished"] = index["epochs_done"] == epochs + 1
    seeds = plain(seed_means(episodes))
    return {
        "index": index,
        "episodes": episodes,
        "seeds": seeds,
        "aggregate": aggregate_seeds(seeds),
        "timing": study_timing(index[[*LABELS, "run"]], timing.astype({"timesteps": "int64"}), epoch_steps, epochs),
    }
