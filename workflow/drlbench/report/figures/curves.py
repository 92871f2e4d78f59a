"""Figures over epochs. study_figure: a study's metrics, optionally with a band of the individual
runs. bias_figure: the value estimate's bias V - J."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from drlbench.report.figures.layout import band, finish, grid, note_nonfinite, panel_title, placeholder
from drlbench.report.figures.lines import draw_lines, grouped, present, seed_interval, task_frames
from drlbench.report.figures.styles import Style, label_styles
from drlbench.report.labels import AXIS_LABELS, METRIC_LABELS

BANDS = ("confidence", "runs")
#: The band of the individual runs: thin dotted lines of the line's color at both percentiles.
RUN_LINE = {"linestyle": (0, (1, 1.5)), "linewidth": 1.0, "alpha": 0.9}


def _ordinal(p: float) -> str:
    if float(p) != int(p):
        return f"{p:g}th"
    p = int(p)
    return f"{p}{'th' if 10 <= p % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(p % 10, 'th')}"


def run_band(seeds: pd.DataFrame, metric: str, percentiles: tuple[float, float] = (10, 90)) -> pd.DataFrame:
    """Per (library, algo, variant, epoch): low and high, the two percentiles over seeds of the
    per-seed means of `metric` (np.percentile, linear), both NaN where any seed's mean is
    non-finite (never hidden by skipping it). seeds: drlbench.analysis.aggregation.seed_means's table."""
    rows = seeds[present(seeds, metric)]
    keys, blocks = grouped(rows, ["library", "algo", "variant", "epoch"])
    low, high = np.full(len(keys), np.nan), np.full(len(keys), np.nan)
    for which, at in blocks:
        values = rows[metric].to_numpy(float)[at]  # (groups, seeds)
        finite = np.isfinite(values).all(axis=1)
        if finite.any():
            low[which[finite]], high[which[finite]] = np.percentile(values[finite], percentiles, axis=1)
    return keys.assign(low=low, high=high)


def _draw_run_band(ax: plt.Axes, band: pd.DataFrame, style: Style) -> None:
    """Thin dotted lines of the line's color at both percentiles (gid 'runs-low', 'runs-high');
    an epoch without a band breaks them."""
    for key, line in band.groupby(["algo", "variant"], sort=False):
        line = line.sort_values("epoch")
        _, color, _ = style(key)
        for bound in ("low", "high"):
            ax.plot(line["epoch"], line[bound], color=color, gid=f"runs-{bound}", label=f"_runs {bound}", **RUN_LINE)


def _seed_count(data: pd.DataFrame, wanted: pd.DataFrame) -> str:
    finished = data.groupby(["library", "algo", "variant"])["n"].max()
    expected = int(wanted.groupby(["library", "algo", "variant"])["seed"].nunique().max()) if len(wanted) else 0
    if finished.empty:
        return f"0 of {expected}"
    low, high = int(finished.min()), int(finished.max())
    return f"{high if low == high else f'{low}-{high}'} of {expected}"


def study_figure(
    aggregate: pd.DataFrame,
    index: pd.DataFrame,
    figure: Mapping[str, Any],
    algorithms: Sequence[str],
    fixed_horizon: Mapping[str, bool],
    *,
    epoch_steps: int,
    seeds: pd.DataFrame | None = None,
    bands: Sequence[str] = BANDS,
    run_percentiles: tuple[float, float] = (10, 90),
) -> plt.Figure:
    """A row per metric of `figure`, a panel per library, a line per label: its mean over seeds.

    aggregate: drlbench.analysis.aggregation.aggregate's table (study, library, task, algo, variant, epoch, timesteps,
    metric, n, mean, std, ci_low, ci_high, nonfinite_seeds, nonfinite_episodes). index: the
    study's index (study, library, task, algo, variant, seed, run, epochs_done, finished; every
    label, finished or not). figure: drlbench.plan.products.Figure as data (task, metrics, algorithms).
    algorithms: the registry's order, which fixes the colors. fixed_horizon: per 'library/task',
    whether its episodes all have one length (then the length panel says so). epoch_steps: the
    training steps per epoch, for the x axis.

    bands: "confidence", the filled 95% confidence band of the mean (ci_low-ci_high); "runs",
    thin dotted lines at the run_percentiles over seeds of the per-seed means (run_band), which
    needs seeds (drlbench.analysis.aggregation.seed_means's table: study, library, task, algo, variant, epoch, seed,
    timesteps, episodes, the metrics and their `_nonfinite` counts) and is left out without it."""
    if set(bands) - set(BANDS):
        raise ValueError(f"bands must be among {BANDS}, not {sorted(set(bands) - set(BANDS))}")
    task, metrics = figure["task"], list(figure["metrics"])
    wanted, libraries, data = task_frames(index, task, figure["algorithms"], aggregate)
    data = data[data["metric"].isin(metrics)].rename(columns={"ci_low": "low", "ci_high": "high"})
    runs = "runs" in bands and seeds is not None
    if runs:
        seeds = seeds[(seeds["task"] == task) & seeds["algo"].isin(figure["algorithms"])]
    style = label_styles(wanted, algorithms)
    fig, axes = grid(len(metrics), len(libraries), sharex=True)
    for row, metric in enumerate(metrics):
        runs_band = run_band(seeds, metric, run_percentiles) if runs else None
        for ax, library in zip(axes[row], libraries):
            ax.set_title(panel_title(library, METRIC_LABELS[metric]), fontsize=10)
            ax.xaxis.get_major_locator().set_params(integer=True)
            if metric == "length" and fixed_horizon.get(f"{library}/{task}", False):
                placeholder(ax, "fixed horizon: not shown")
                continue
            panel = data[(data["library"] == library) & (data["metric"] == metric)]
            if panel.empty:
                placeholder(ax)
            runs_here = runs_band[runs_band["library"] == library] if runs else None
            keep = [runs_here["low"], runs_here["high"]] if runs else []
            note_nonfinite(ax, draw_lines(ax, panel, ["algo", "variant"], style, x="epoch", band="confidence" in bands, keep=keep))
            if runs:
                _draw_run_band(ax, runs_here, style)
        axes[row][0].set_ylabel(AXIS_LABELS[metric])
    for ax in axes[-1]:
        ax.set_xlabel(f"epoch (× {epoch_steps:,} training steps)")
    explained = []
    if "confidence" in bands:
        explained.append(band())
    if runs:
        low, high = (_ordinal(p) for p in run_percentiles)
        explained.append((Line2D([], [], color="0.3", **RUN_LINE), f"dotted: {low}-{high}\npercentile of runs"))
    bands_text = "; ".join(label.replace("\n", " ") for _, label in explained)
    return finish(fig, axes, algorithms, explained, f"{task}: mean of {_seed_count(data, wanted)} seeds per line" + (f"\n{bands_text}" if bands_text else ""))


def bias_figure(seeds: pd.DataFrame, index: pd.DataFrame, task: str, algorithms: Sequence[str], *, epoch_steps: int) -> plt.Figure:
    """The value estimate's bias V - J over epochs: a panel per library, a line per label, the
    mean over seeds of each seed's (value_estimate - discounted_return) with its 95% Student-t
    band (drlbench.stats.intervals.t_intervals), and a zero line (gid 'zero').

    seeds: drlbench.analysis.aggregation.seed_means's table (study, library, task, algo, variant, epoch, seed,
    timesteps, episodes, the metrics and their `_nonfinite` counts). index: the study's index
    (study, library, task, algo, variant, seed, run, epochs_done, finished). algorithms: the
    registry's algorithms, whose order fixes the colors; labels of others are not drawn."""
    wanted, libraries, seeds = task_frames(index, task, algorithms, seeds)
    seeds = seeds[present(seeds, "value_estimate") & present(seeds, "discounted_return")]
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        seeds = seeds.assign(bias=seeds["value_estimate"] - seeds["discounted_return"])
    lines = seed_interval(seeds, "bias", ["library", "algo", "variant", "epoch"])
    style = label_styles(wanted, algorithms)
    fig, axes = grid(1, len(libraries), sharex=True)
    for ax, library in zip(axes[0], libraries):
        ax.set_title(panel_title(library, "value-estimate bias V − J"), fontsize=10)
        ax.axhline(0.0, color="0.2", linewidth=0.8, gid="zero")
        ax.xaxis.get_major_locator().set_params(integer=True)
        ax.set_xlabel(f"epoch (× {epoch_steps:,} training steps)")
        panel = lines[lines["library"] == library]
        if panel.empty:
            placeholder(ax)
        note_nonfinite(ax, draw_lines(ax, panel, ["algo", "variant"], style, x="epoch"))
    axes[0][0].set_ylabel("V − J (value estimate\nminus discounted return)")
    return finish(fig, axes, algorithms, [band()], f"{task}: bias of the value estimate at the initial state, mean over seeds")
