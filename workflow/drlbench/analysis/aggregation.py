"""A study's tables, read off its runs: the rows at its epoch boundaries, labelled through its
index, their aggregate, and the timing per epoch."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from drlbench.jobs import outputs
from drlbench.plan import runs
from drlbench.plan.config import LABELS, METRICS, spans
from drlbench.protocol.evaluation import EPISODE_COLUMNS
from drlbench.stats.intervals import t_half_width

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
        f"{len(lines)} runs lack evaluation rows at some of the study's epoch boundaries:\n  "
        + "\n  ".join(lines[:10])
        + more
        + "\nDelete each one's results/runs/<run>/ and rerun snakemake (it trains those runs again), or look at the "
        "rest with --config partial=True."
    )


def protocol_versions(manifests: Sequence[str | Path]) -> dict[str, int]:
    """Run key -> the protocol version its manifest records (1 where it records none)."""
    return {runs.key_of_output(path): runs.protocol_version_of(outputs.read_manifest(path)) for path in manifests}


def check_protocol_versions(versions: Mapping[str, int], shown: int = 5) -> None:
    """ValueError naming every version and which runs have it, if the runs are of more than one:
    their rows were made by different code (drlbench.plan.runs.PROTOCOL_VERSION), and one table
    would mix them."""
    by_version: dict[int, list[str]] = {}
    for key, version in sorted(versions.items()):
        by_version.setdefault(version, []).append(key)
    if len(by_version) < 2:
        return
    lines = []
    for version, keys in sorted(by_version.items()):
        more = f" and {len(keys) - shown} more" if len(keys) > shown else ""
        lines.append(f"version {version}: {len(keys)} run{'s' if len(keys) > 1 else ''}: {', '.join(keys[:shown])}{more}")
    raise ValueError(
        f"the runs are of {len(by_version)} protocol versions ({', '.join(map(str, sorted(by_version)))}), whose rows were made by "
        "different code and must not stand in one table:\n  "
        + "\n  ".join(lines)
        + f"\nThis code is version {runs.PROTOCOL_VERSION}: delete the results/runs/<run>/ of the runs of any other version and "
        "rerun snakemake, which trains them with this code."
    )


def aggregate_study(
    index_records: list[dict[str, Any]],
    evaluation: list[str],
    epoch_steps: int,
    epochs: int,
    partial: bool = False,
    manifests: Sequence[str | Path] | None = None,
) -> dict[str, pd.DataFrame]:
    """A study's tables from its runs' evaluation files (all of them, or with partial the finished
    ones) and the timing tables their jobs wrote beside them: its index with `epochs_done` (of the
    study's epochs 0..epochs, those its run has rows at) and `finished` (all of them) per label,
    its episodes, their per-seed means (metrics.seed_means), their aggregate, and the timing per
    epoch. Unless partial, a run lacking any of
    the study's epochs fails it (epochs_done); with partial, its rows count at the epochs it has.

    manifests: the runs' manifests (the aggregate rule's input). Runs of more than one protocol
    version fail it (check_protocol_versions) before any rows are read. Without them, the
    manifests beside the evaluation files are read where they exist."""
    if manifests is None:
        manifests = [path for path in (runs.run_outputs(runs.key_of_output(file))["manifest"] for file in evaluation) if Path(path).exists()]
    check_protocol_versions(protocol_versions(manifests))
    index = pd.DataFrame(index_records, columns=[*LABELS, "run"]).astype({"seed": "int64"})
    rows = outputs.read_run_tables([runs.key_of_output(path) for path in evaluation], evaluation, ["timesteps", *EPISODE_COLUMNS])
    training = [runs.run_outputs(key)["training"] for key in rows["run"].unique()]  # in order of appearance
    timing = outputs.read_tables(training) if training else pd.DataFrame(columns=["run", *TIMING_COLUMNS])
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


GROUP = [*(column for column in LABELS if column != "seed"), "epoch"]


def seed_means(episodes: pd.DataFrame) -> pd.DataFrame:
    """Per (run, epoch): the mean of each metric over the counted episodes, and in
    `<metric>_nonfinite` how many of those episodes' values are inf or NaN. Columns: GROUP + seed +
    timesteps + episodes + METRICS + their `_nonfinite` counts.

    Non-finite values propagate: one makes its seed's mean inf, -inf or NaN. A metric that is NaN
    (null) in every row of a run is one its policy does not have (entropy of DDPG and TD3): its
    mean is NaN with a count of 0, and `aggregate` leaves it out."""
    metrics = list(METRICS)
    frame = episodes.astype({metric: "float64" for metric in metrics})
    keys = GROUP + ["seed"]
    has = frame[metrics].notna().groupby([frame[k] for k in keys if k != "epoch"], observed=True).transform("any")
    flags = pd.concat([frame[metrics].isna().add_suffix("_nan"), (~np.isfinite(frame[metrics]) & has).add_suffix("_nonfinite")], axis=1)
    grouped = frame.join(flags).groupby(keys, sort=True, observed=True)
    size = grouped.size()
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        means = grouped[metrics].sum().div(size, axis=0)  # sum skips NaN: masked below
    means = means.mask(grouped[[f"{m}_nan" for m in metrics]].sum().set_axis(metrics, axis=1).gt(0))
    means["timesteps"] = grouped["timesteps"].first()
    means["episodes"] = size
    return means.join(grouped[[f"{m}_nonfinite" for m in metrics]].sum()).reset_index()


#: The aggregate table's columns.
AGGREGATE_COLUMNS = [*GROUP, "timesteps", "metric", "n", "mean", "std", "ci_low", "ci_high", "nonfinite_seeds", "nonfinite_episodes"]


def aggregate(episodes: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """One row per (study, library, task, algo, variant, epoch, metric): n (seeds), mean, std,
    ci_low, ci_high of the per-seed means (t_interval), and how many of those means
    (nonfinite_seeds) and of the episodes' values (nonfinite_episodes) are inf or NaN. A
    non-finite value is kept: it makes its seed's mean, and so the row's mean, non-finite, and
    the interval NaN. A metric a policy does not have (entropy of DDPG and TD3) gets no rows."""
    return aggregate_seeds(seed_means(episodes), confidence)


def aggregate_seeds(per_seed: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """`aggregate` from the per-seed table (seed_means), t_interval's arithmetic done per
    column over all groups at once: per group and metric, the seeds where the metric is present
    (a value, or a non-finite one) count; mean over them (NaN if any is NaN, inf if one is), std
    with ddof=1 and the t bounds where n >= 2 and all are finite, else NaN."""
    timesteps = per_seed.groupby(GROUP, sort=True, observed=True)["timesteps"].first()
    frames = []
    for order, metric in enumerate(METRICS):
        values = per_seed[metric].astype("float64")
        counts = per_seed[f"{metric}_nonfinite"]
        present = values.notna() | counts.gt(0)
        x = values[present]
        rows = per_seed.loc[present, GROUP].assign(value=x, nonfinite=~np.isfinite(x), nan=x.isna(), episodes=counts[present])
        grouped = rows.groupby(GROUP, sort=True, observed=True)
        table = grouped.agg(
            n=("value", "size"),
            mean=("value", "mean"),
            std=("value", "std"),
            nonfinite_seeds=("nonfinite", "sum"),
            nans=("nan", "sum"),
            nonfinite_episodes=("episodes", "sum"),
        )
        with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
            table["mean"] = table["mean"].mask(table["nans"] > 0)
        defined = (table["n"] >= 2) & (table["nonfinite_seeds"] == 0)
        table["std"] = table["std"].where(defined)
        half = t_half_width(table["std"], table["n"].clip(lower=2), confidence)  # std is NaN where n < 2
        table["ci_low"], table["ci_high"] = table["mean"] - half, table["mean"] + half
        table["metric"], table["order"] = metric, order
        frames.append(table.join(timesteps).reset_index())
    table = pd.concat(frames, ignore_index=True).sort_values([*GROUP, "order"], kind="stable")
    table = table.astype({"n": "int64", "nonfinite_seeds": "int64", "nonfinite_episodes": "int64", "timesteps": "int64"})
    return table[AGGREGATE_COLUMNS].reset_index(drop=True)
