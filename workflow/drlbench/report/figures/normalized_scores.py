"""Figures of the normalized scores across tasks. profile_figure: performance profiles per
scope. score_interval_figure: IQM, median, mean and optimality gap with bootstrap intervals."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from drlbench.analysis.scores import ALL_LIBRARIES
from drlbench.report.figures.layout import band, finish, grid, note_nonfinite, panel_title, placeholder
from drlbench.report.figures.lines import draw_lines
from drlbench.report.figures.styles import Style, arm_styles, ordered_libraries, sort_arms
from drlbench.stats.scoring import AGGREGATES

HATCHES = {"-": None, "--": "//", ":": "..", "-.": "xx"}  # a variant's bars, after its line style


def _scopes(frame: pd.DataFrame) -> list[str]:
    """Libraries in LIBRARY_ORDER, then others, then 'all libraries'; [None] without any."""
    scopes = set(frame["scope"])
    return (ordered_libraries(scopes - {ALL_LIBRARIES}) + [ALL_LIBRARIES] * (ALL_LIBRARIES in scopes)) or [None]


def profile_figure(profiles: pd.DataFrame, algorithms: Sequence[str]) -> plt.Figure:
    """Performance profiles: a panel per scope ('all libraries' last), a line per arm, the
    fraction of runs with normalized score > tau against tau, with its 95% band.

    profiles: scope (a library, or 'all libraries'), arm (legend label; its first word is the
    algorithm, which fixes the color), tau, fraction, low, high. algorithms: the registry's
    algorithms, whose order fixes the colors."""
    scopes = _scopes(profiles)
    lines = profiles.rename(columns={"fraction": "mean"})
    style = arm_styles(sort_arms(profiles["arm"], algorithms), algorithms)
    fig, axes = grid(1, len(scopes), width=4.2, sharey=True)
    for ax, scope in zip(axes[0], scopes):
        ax.set_title(scope or "performance profile", fontsize=10)
        ax.set_xlabel("normalized score τ")
        ax.set_ylim(-0.02, 1.02)
        panel = lines[lines["scope"] == scope]
        if panel.empty:
            placeholder(ax)
        note_nonfinite(ax, draw_lines(ax, panel, ["arm"], style, x="tau", where="tau"), "fraction")
    axes[0][0].set_ylabel("fraction of runs with score > τ")
    return finish(fig, axes, algorithms, [band("band: 95% confidence band")], "performance profiles of the normalized scores")


def _statistics(frame: pd.DataFrame) -> list[str]:
    present = set(frame["statistic"])
    return [s for s in AGGREGATES if s in present] + sorted(present - set(AGGREGATES))


def _counts(panel: pd.DataFrame, column: str) -> str:
    values = sorted({int(v) for v in panel[column] if np.isfinite(v)})
    return "?" if not values else str(values[0]) if len(values) == 1 else f"{values[0]}-{values[-1]}"


def _draw_intervals(ax: plt.Axes, panel: pd.DataFrame, arms: list[str], style: Style) -> list[str]:
    """Per arm of the panel, a bar from low to high at its row (hatched for a variant) and a
    black tick at its value; returns the arms with a non-finite value or bound (not drawn)."""
    flagged = []
    for row in panel.itertuples(index=False):
        label, color, linestyle = style(row.arm)
        y = arms.index(row.arm)
        if np.isfinite(row.low) and np.isfinite(row.high):
            ax.barh(
                y,
                row.high - row.low,
                left=row.low,
                height=0.6,
                color=color,
                alpha=0.75,
                label=label,
                hatch=HATCHES.get(linestyle),
                edgecolor="white",
                linewidth=0,
            )
        if np.isfinite(row.value):
            ax.plot([row.value, row.value], [y - 0.3, y + 0.3], color="black", linewidth=2, gid="estimate")
        if not (np.isfinite(row.value) and np.isfinite(row.low) and np.isfinite(row.high)):
            flagged.append(label)
    return flagged


def score_interval_figure(score_intervals: pd.DataFrame, algorithms: Sequence[str]) -> plt.Figure:
    """Aggregate scores in the rliable style: a column per statistic (IQM, median, mean,
    optimality gap), a row per scope ('all libraries' last), per arm (in algorithm order, top to
    bottom) a bar over its 95% interval and a tick at its estimate.

    score_intervals: scope (a library, or 'all libraries'), arm (legend label; its first word is
    the algorithm, which fixes the color), statistic, value, low, high (95% stratified bootstrap
    interval), tasks, runs. algorithms: the registry's algorithms, whose order fixes the colors."""
    scopes, statistics = _scopes(score_intervals), _statistics(score_intervals) or ["IQM"]
    arms = sort_arms(score_intervals["arm"], algorithms)
    style = arm_styles(arms, algorithms)
    fig, axes = grid(len(scopes), len(statistics), width=3.3, height=0.3 * max(len(arms), 2) + 1.1, sharey=True, sharex="col")
    for row, scope in enumerate(scopes):
        for ax, statistic in zip(axes[row], statistics):
            ax.set_title(panel_title(scope, statistic), fontsize=10)
            panel = score_intervals[(score_intervals["scope"] == scope) & (score_intervals["statistic"] == statistic)]
            if panel.empty:
                placeholder(ax)
            note_nonfinite(ax, _draw_intervals(ax, panel, arms, style), "estimate or interval")
        here = score_intervals[score_intervals["scope"] == scope]
        axes[row][0].set_ylabel(f"{_counts(here, 'tasks')} tasks, {_counts(here, 'runs')} runs" if len(here) else "")
    for ax, statistic in zip(axes[-1], statistics):
        ax.set_xlabel("optimality gap (lower is better)" if statistic == "optimality gap" else "normalized score")
    for ax in axes.flat:
        ax.set_yticks(range(len(arms)), arms)
        ax.set_ylim(len(arms) - 0.5 if arms else 0.5, -0.5)  # the first arm on top
        ax.grid(axis="y", visible=False)
        ax.tick_params(labelbottom=True)  # every row its scale
    return finish(
        fig,
        axes,
        algorithms,
        [(Line2D([], [], color="black", linewidth=2), "tick: estimate;\nbar: 95% bootstrap interval")],
        "normalized scores: estimates with 95% stratified bootstrap intervals",
    )
