"""A study's tables, read off its runs: the per-seed means of the episodes at its epoch
boundaries, labelled through its index, their aggregate, and the timing per epoch. DuckDB reads
the runs' files and sums each run's episodes per evaluation point in one pass (millions of rows
at thesis scale, never held in memory); what is left per point is small and done in pandas."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from drlbench.analysis.cpu_kinds import kinds_table
from drlbench.plan import runs
from drlbench.plan.config import LABELS, METRICS, spans
from drlbench.stats.intervals import t_intervals
from drlbench.store import outputs

#: DuckDB's settings: one thread, so that each sum runs in the files' row order, the same from one
#: run to the next (two threads were about 1.3 times faster; the studies' aggregates run side by
#: side instead), and a memory limit past which it spills to disk rather than grow on a login node.
DUCKDB = {"threads": 1, "memory_limit": "512MB"}
#: A run's training.parquet after `run`: one row per evaluation point.
TIMING_COLUMNS = ["timesteps", "train_wall_s", "train_cpu_s", "eval_wall_s", "eval_cpu_s", "episodes"]


def sums_query(source: str, keys: Sequence[str], where: str = "") -> str:
    """DuckDB SQL: per group of `keys` over `source` (a table, or read_parquet of the run files),
    in key order: `episodes` (rows), and per metric m of METRICS, `m` its sum over the rows that
    are not null (Kahan-compensated, DuckDB's fsum, as pandas' groupby sum is; NaN and inf
    propagate: a sum is finite only where every value is) and `m_values` those rows."""
    columns = []
    for metric in METRICS:
        x = f'CAST("{metric}" AS DOUBLE)'
        columns += [f'fsum({x}) AS "{metric}"', f'count({x}) AS "{metric}_values"']
    by = ", ".join(f'"{key}"' for key in keys)
    return f"SELECT {by}, count(*) AS episodes, {', '.join(columns)} FROM {source} {where} GROUP BY {by} ORDER BY {by}"


def nonfinite_query(source: str, keys: Sequence[str], where: str = "") -> str:
    """DuckDB SQL: per group of `keys` over the rows of `source` with some metric NaN or +-inf:
    per metric m, `m_nan` and `m_inf`, its rows of each. Read only where a sum is not finite
    (`counted`): counting them in every group as well took half of sums_query's time."""
    nonfinite = " OR ".join(f'NOT isfinite(CAST("{metric}" AS DOUBLE))' for metric in METRICS)
    columns = []
    for metric in METRICS:
        x = f'CAST("{metric}" AS DOUBLE)'
        columns += [f'count(*) FILTER (isnan({x})) AS "{metric}_nan"', f'count(*) FILTER (isinf({x})) AS "{metric}_inf"']
    by = ", ".join(f'"{key}"' for key in keys)
    condition = f"{where} AND ({nonfinite})" if where else f"WHERE {nonfinite}"
    return f"SELECT {by}, {', '.join(columns)} FROM {source} {condition} GROUP BY {by}"


def counted(sums: pd.DataFrame, nonfinite: pd.DataFrame, keys: Sequence[str]) -> pd.DataFrame:
    """`sums_query`'s table with, per metric m, `m_nan`, its rows null or NaN, and `m_nonfinite`,
    those null, NaN or +-inf, from `nonfinite_query`'s table (groups absent there have none)."""
    table = sums.merge(nonfinite, on=list(keys), how="left", validate="one_to_one") if len(nonfinite) else sums.copy()
    for metric in METRICS:
        nulls = table["episodes"] - table[f"{metric}_values"]
        nan, inf = (table[f"{metric}_{kind}"].fillna(0) if f"{metric}_{kind}" in table else 0 for kind in ("nan", "inf"))
        table[f"{metric}_nan"] = (nulls + nan).astype("int64")
        table[f"{metric}_nonfinite"] = (nulls + nan + inf).astype("int64")
    return table.drop(columns=[f"{m}_{kind}" for m in METRICS for kind in ("values", "inf")], errors="ignore")


def owners_with_nonfinite_sums(sums: pd.DataFrame, owner: str) -> list[Any]:
    """The `owner`s (runs) with a metric's sum not finite: only they can have a NaN or inf value."""
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(sums[list(METRICS)].to_numpy(np.float64)) & sums[[f"{m}_values" for m in METRICS]].to_numpy().astype(bool)
    return sorted(set(sums.loc[bad.any(axis=1), owner]))


def means(sums: pd.DataFrame, owner: Sequence[str]) -> pd.DataFrame:
    """Per-seed means from `counted`'s table: per metric, its sum over `episodes` (NaN where
    any value is null or NaN), and `<metric>_nonfinite`, how many values are inf or NaN, counted
    only where the metric is present in some row of the same `owner` (the run): a metric that is
    null in every row of a run is one its policy does not have (entropy of DDPG and TD3): its
    mean is NaN with a count of 0, and `aggregate` leaves it out."""
    table = sums.copy()
    for metric in METRICS:
        present = table["episodes"] - table[f"{metric}_nan"]  # neither null nor NaN
        has = present.groupby([table[key] for key in owner], sort=False, observed=True).transform("sum") > 0
        with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
            table[metric] = (table[metric].astype("float64") / table["episodes"]).mask(table[f"{metric}_nan"] > 0)
        table[f"{metric}_nonfinite"] = table[f"{metric}_nonfinite"].where(has, 0).astype("int64")
    return table.drop(columns=[f"{m}_nan" for m in METRICS]).astype({"episodes": "int64"})


def decategorized(frame: pd.DataFrame) -> pd.DataFrame:
    """Categorical columns back to strings: the tables the other steps read keep their dtypes.
    Taken by their codes (astype would make a Python string per row: a second per column of a
    study's million rows)."""
    return frame.assign(
        **{
            column: pd.Series(pd.array(values.cat.categories.astype("str")).take(values.cat.codes.to_numpy(), allow_fill=True), index=frame.index)
            for column, values in frame.items()
            if isinstance(values.dtype, pd.CategoricalDtype)
        }
    )


def run_point_sums(paths: Sequence[str | Path], epoch_steps: int, epochs: int, partial: bool = False) -> pd.DataFrame:
    """`sums_query` per (run, timesteps) over the runs' evaluation files, at the study's epoch
    boundaries (timesteps = epoch x epoch_steps, epoch 0..epochs) only, `counted` with
    `nonfinite_query` over the runs whose sums are not finite (none, mostly); millions of episode
    rows are read by DuckDB in one pass and never held. A file that is missing or cannot be read
    raises CorruptOutput naming it, or with partial its run is left out (counted missing)."""
    import duckdb

    keys = ["run", "timesteps"]
    where = f"WHERE timesteps % {int(epoch_steps)} = 0 AND timesteps <= {int(epochs) * int(epoch_steps)}"
    connection = duckdb.connect(config=DUCKDB)

    def read(paths: list[str]) -> pd.DataFrame:
        if not paths:
            return pd.DataFrame(columns=[*keys, "episodes"])
        sums = connection.execute(sums_query("read_parquet(?)", keys, where), [paths]).df()
        bad = owners_with_nonfinite_sums(sums, "run")
        nonfinite = pd.DataFrame()
        if bad:  # a file holds one run: DuckDB skips the others' row groups by their statistics
            only = f"{where} AND run IN ({', '.join('?' for _ in bad)})"
            nonfinite = connection.execute(nonfinite_query("read_parquet(?)", keys, only), [paths, *bad]).df()
        return counted(sums, nonfinite, keys)

    return _readable(read, paths, partial)


def _readable(read: Callable[[list[str]], pd.DataFrame], paths: Sequence[str | Path], partial: bool = False) -> pd.DataFrame:
    """read(paths), DuckDB over the run files; where it fails on one, that file (outputs.unreadable
    reads each footer): CorruptOutput naming it, or with partial the read again without it."""
    import duckdb

    paths = [str(path) for path in paths]
    while True:
        try:
            return read(paths)
        except duckdb.Error as error:
            broken = outputs.unreadable(paths)
            if not broken:
                raise
            if not partial:
                raise outputs.corrupt_output(*broken[0]) from error
            paths = [path for path in paths if path not in dict(broken)]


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


def read_manifests(manifests: Sequence[str | Path]) -> dict[str, dict[str, Any]]:
    """Run key -> its manifest, read once (CorruptOutput naming one that cannot be read)."""
    return {runs.key_of_output(path): outputs.read_manifest(path) for path in manifests}


def protocol_versions(manifests: Mapping[str, Mapping[str, Any]]) -> dict[str, int]:
    """Run key -> the protocol version its manifest (read_manifests') records (1 where it records none)."""
    return {key: runs.protocol_version_of(manifest) for key, manifest in manifests.items()}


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
    the per-seed means of its episodes (seed_means), their aggregate, the timing per epoch, and
    the kinds of CPU its runs ran on (cpu_kinds.kinds_table, from their manifests). Unless
    partial, a run lacking any of the study's epochs fails it (epochs_done); with partial, its
    rows count at the epochs it has.

    manifests: the runs' manifests (the aggregate rule's input). Runs of more than one protocol
    version fail it (check_protocol_versions) before any rows are read. Without them, the
    manifests beside the evaluation files are read where they exist."""
    if manifests is None:
        manifests = [path for path in (runs.run_outputs(runs.key_of_output(file))["manifest"] for file in evaluation) if Path(path).exists()]
    read = read_manifests(manifests)
    check_protocol_versions(protocol_versions(read))
    index = pd.DataFrame(index_records, columns=[*LABELS, "run"]).astype({"seed": "int64"})
    points = run_point_sums(evaluation, epoch_steps, epochs, partial)
    points["epoch"] = points["timesteps"] // epoch_steps
    index["epochs_done"] = epochs_done(index, points, epochs, partial).astype("int64")
    index["finished"] = index["epochs_done"] == epochs + 1
    seeds = categorical_seeds(index[[*LABELS, "run"]], points)
    training = [runs.run_outputs(key)["training"] for key in points["run"].unique()]
    return {
        "index": index,
        "seeds": decategorized(seeds),
        "aggregate": decategorized(aggregate_seeds(seeds)),
        "timing": study_timing(index[[*LABELS, "run"]], read_timing(training), epoch_steps, epochs),
        "cpu_kinds": kinds_table(index, read),
    }


def read_timing(paths: Sequence[str | Path]) -> pd.DataFrame:
    """The runs' training.parquet tables, concatenated (CorruptOutput naming one that cannot be read)."""
    import duckdb

    connection = duckdb.connect(config=DUCKDB)

    def read(paths: list[str]) -> pd.DataFrame:
        if not paths:
            return pd.DataFrame(columns=["run", *TIMING_COLUMNS]).astype({"timesteps": "int64"})
        return connection.execute(f"SELECT run, {', '.join(TIMING_COLUMNS)} FROM read_parquet(?)", [paths]).df().astype({"timesteps": "int64"})

    return _readable(read, paths)


GROUP = [*(column for column in LABELS if column != "seed"), "epoch"]
#: The per-seed table's columns (seed_means, the seeds.parquet of every study).
SEED_COLUMNS = [*GROUP, "seed", *METRICS, "timesteps", "episodes", *(f"{metric}_nonfinite" for metric in METRICS)]


def study_seeds(index: pd.DataFrame, points: pd.DataFrame) -> pd.DataFrame:
    """The seeds table (SEED_COLUMNS) of a study: its index (labels, run) joined to the runs'
    per-point sums (run_point_sums, with `epoch`), the means taken (`means`, per run), in label
    and epoch order. Labels whose run has no rows are absent."""
    return decategorized(categorical_seeds(index, points))


def categorical_seeds(index: pd.DataFrame, points: pd.DataFrame) -> pd.DataFrame:
    """study_seeds with its label columns categorical (categories in sorted order, so that they
    sort as the strings do): pandas then groups and sorts a study's million rows by their codes,
    not by hashing the strings again at every step."""
    labels = index.astype({column: "category" for column in LABELS if column != "seed"})
    labelled = labels.merge(points, on="run", how="inner", validate="many_to_many")
    return means(labelled, ["run"]).sort_values([*GROUP, "seed"], kind="stable")[SEED_COLUMNS].reset_index(drop=True)


def seed_means(episodes: pd.DataFrame) -> pd.DataFrame:
    """Per (labels, epoch): the mean of each metric over the counted episodes, and in
    `<metric>_nonfinite` how many of those episodes' values are inf or NaN. Columns: SEED_COLUMNS.
    The same query and means as a study's runs get (sums_query, means), over an episodes table
    (labels, epoch, timesteps, the metrics).

    Non-finite values propagate: one makes its seed's mean inf, -inf or NaN. A metric that is NaN
    (null) in every row of a run is one its policy does not have (entropy of DDPG and TD3): its
    mean is NaN with a count of 0, and `aggregate` leaves it out."""
    import duckdb

    keys = [*GROUP, "seed", "timesteps"]
    connection = duckdb.connect(config=DUCKDB)
    connection.register("episodes", decategorized(episodes))  # DuckDB reads strings, not categoricals
    sums = counted(connection.execute(sums_query("episodes", keys)).df(), connection.execute(nonfinite_query("episodes", keys)).df(), keys)
    return decategorized(means(sums, [key for key in keys if key not in ("epoch", "timesteps")])[SEED_COLUMNS].astype({"seed": "int64", "timesteps": "int64"}))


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
        table["std"], table["ci_low"], table["ci_high"] = t_intervals(table["mean"], table["std"], table["n"], table["nonfinite_seeds"] == 0, confidence)
        table["metric"], table["order"] = metric, order
        frames.append(table.join(timesteps).reset_index())
    table = pd.concat(frames, ignore_index=True).sort_values([*GROUP, "order"], kind="stable")
    table = table.astype({"n": "int64", "nonfinite_seeds": "int64", "nonfinite_episodes": "int64", "timesteps": "int64"})
    return table[AGGREGATE_COLUMNS].reset_index(drop=True)
