"""Lines with their bands on a panel, and the per-seed intervals they draw: per group of a
per-seed table, the Student-t interval over its seeds (drlbench.stats.intervals.t_intervals)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from drlbench.plan.config import spans
from drlbench.report.figures.styles import Style, ordered_libraries
from drlbench.stats.intervals import t_intervals


def present(frame: pd.DataFrame, metric: str) -> pd.Series:
    """The per-seed rows that have the metric: a value, or a non-finite one (seed_means writes
    NaN with a count of 0 for a metric the policy lacks, e.g. entropy of TD3)."""
    counts = frame[f"{metric}_nonfinite"] if f"{metric}_nonfinite" in frame else pd.Series(0, index=frame.index)
    return frame[metric].notna() | counts.gt(0)


def grouped(frame: pd.DataFrame, by: list[str]) -> tuple[pd.DataFrame, list[tuple[np.ndarray, np.ndarray]]]:
    """The groups of `by` in groupby's sorted order: their keys, and per group size n the groups'
    positions and their rows' positions in `frame`, as a (groups, n) array in frame order. A
    column taken at those rows is one row per group, which numpy reduces exactly as the group
    alone (a loop over thousands of groups cost seconds a figure)."""
    groups = frame.groupby(by, sort=True)
    ids = groups.ngroup().to_numpy()
    order = np.argsort(ids, kind="stable")[np.count_nonzero(ids < 0) :]  # rows with a missing key are in no group
    sizes = groups.size()
    starts = np.cumsum(sizes.to_numpy()) - sizes.to_numpy()
    blocks = []
    for n in np.unique(sizes.to_numpy()):
        which = np.flatnonzero(sizes.to_numpy() == n)
        blocks.append((which, order[starts[which, None] + np.arange(n)]))
    return sizes.index.to_frame(index=False), blocks


def seed_interval(frame: pd.DataFrame, value: str, by: list[str], x: str | None = None) -> pd.DataFrame:
    """Per `by` group: n, mean, low, high of the Student-t interval over its rows' `value` (one
    per seed; a non-finite one makes the mean non-finite), and the plain mean of `x`."""
    keys, blocks = grouped(frame, by)
    values, xs = frame[value].to_numpy(float), frame[x].to_numpy(float) if x else None
    out = {column: np.full(len(keys), np.nan) for column in ["n", "mean", "low", "high", *([x] if x else [])]}
    for which, rows in blocks:
        seeds = values[rows]  # (groups, n)
        n = seeds.shape[1]
        with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
            mean = seeds.mean(axis=1)
            s = seeds.std(axis=1, ddof=1) if n > 1 else np.full_like(mean, np.nan)
            _, low, high = t_intervals(mean, s, n, np.isfinite(seeds).all(axis=1))
        out["n"][which], out["mean"][which], out["low"][which], out["high"][which] = n, mean, low, high
        if x is not None:
            out[x][which] = xs[rows].mean(axis=1)
    return keys.assign(**out).astype({"n": "int64"})


def task_frames(index: pd.DataFrame, task: str, algorithms: Sequence[str], *tables: pd.DataFrame) -> tuple[Any, ...]:
    """The index rows of the task and algorithms, its libraries (or [None] without any), and each
    table restricted to them."""
    wanted = index[(index["task"] == task) & index["algo"].isin(algorithms)]
    libraries = ordered_libraries(wanted["library"]) or [None]
    return (wanted, libraries, *(t[(t["task"] == task) & t["algo"].isin(algorithms)] for t in tables))


def _where(column: str, values: Sequence[float]) -> str:
    if column == "epoch":
        return "at epochs " + spans(sorted(int(v) for v in values))
    return f"at {column} = " + ", ".join(f"{v:g}" for v in values)


def _fit_to_lines(ax: plt.Axes, lines: pd.Series, bands: pd.Series) -> None:
    """With few seeds a 95% band can be many times wider than anything the runs did (t at 1 degree
    of freedom is 12.7): then the axis fits the lines (means and run percentiles) with a margin,
    the band is cut at the axis, and the panel says so."""
    lines, bands = (values[np.isfinite(values.to_numpy(float))] for values in (lines, bands))
    if lines.empty or bands.empty:
        return
    low, high = float(lines.min()), float(lines.max())
    margin = max(high - low, abs(high), 1e-9) * 0.15
    if bands.min() < low - 3 * margin or bands.max() > high + 3 * margin:
        ax.set_ylim(low - margin, high + margin)
        ax.text(0.99, 0.01, "95% band cut at the axis", ha="right", va="bottom", fontsize=7, color="0.35", transform=ax.transAxes)


def draw_lines(
    ax: plt.Axes, lines: pd.DataFrame, keys: list[str], style: Style, *, x: str, where: str = "epoch", band: bool = True, keep: Sequence[pd.Series] = ()
) -> list[str]:
    """A line per key of `lines` (keys..., x, where, mean, low, high: one row per point) in its
    style, with its band (low-high) filled unless not band, the axis fitted to the means and the
    values of `keep` where the band is far wider (_fit_to_lines); returns the non-finite points'
    names."""
    if band:
        _fit_to_lines(ax, pd.concat([lines["mean"], *keep]), lines[["low", "high"]].stack())
    flagged = []
    for key, line in lines.groupby(keys if len(keys) > 1 else keys[0], sort=False):
        line = line.sort_values(where)
        label, color, linestyle = style(key)
        xs, means = line[x].to_numpy(float), line["mean"].to_numpy(float)
        finite = np.isfinite(means) & np.isfinite(xs)
        xs = np.where(finite, xs, np.nan)
        ax.plot(xs, np.where(finite, means, np.nan), linestyle, color=color, label=label, linewidth=1.8)
        if band:
            ax.fill_between(xs, line["low"].to_numpy(float), line["high"].to_numpy(float), color=color, alpha=0.2, linewidth=0)
        if not finite.all():
            flagged.append(f"{label} {_where(where, line.loc[~finite, where].tolist())}")
    return flagged
