"""cost_figure: the return against the cumulative training time (wall-clock and CPU hours)."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from drlbench.report.figures.layout import band, finish, grid, note_nonfinite, panel_title, placeholder
from drlbench.report.figures.lines import draw_lines, grouped, present, seed_interval, task_frames
from drlbench.report.figures.styles import label_styles
from drlbench.report.labels import AXIS_LABELS

KEYS = ["study", "library", "task", "algo", "variant", "seed", "epoch"]
COST_ROWS = {"train_wall_s": "cumulative training time\n(wall-clock hours)", "train_cpu_s": "cumulative training time\n(CPU-hours)"}


def cumulative_hours(timing: pd.DataFrame) -> pd.DataFrame:
    """timing (aggregation.study_timing) with train_wall_s and train_cpu_s replaced by the hours
    of training up to each epoch, per label (epoch 0 at 0; a missing epoch time makes the later
    ones NaN)."""
    timing = timing.sort_values(KEYS, kind="stable")
    hours = timing[list(COST_ROWS)].to_numpy(float) / 3600.0
    hours[timing["epoch"].eq(0).to_numpy()] = 0.0
    cumulative = np.full_like(hours, np.nan)
    for _, rows in grouped(timing, [k for k in KEYS if k != "epoch"])[1]:
        cumulative[rows] = np.cumsum(hours[rows], axis=1)  # rows in epoch order: sorted above
    return timing.assign(**{clock: cumulative[:, i] for i, clock in enumerate(COST_ROWS)})


def cost_figure(seeds: pd.DataFrame, timing: pd.DataFrame, index: pd.DataFrame, task: str, algorithms: Sequence[str]) -> plt.Figure:
    """The return R against the cumulative training time: a row per clock (wall-clock hours,
    CPU-hours), a panel per library, a line per label with a point per epoch: x the mean over
    seeds of the training time up to that epoch, y the mean over seeds of the per-seed return
    with its 95% Student-t band. seeds and timing join on (study, library, task, algo, variant,
    seed, epoch).

    seeds: drlbench.analysis.aggregation.seed_means's table (study, library, task, algo, variant, epoch, seed,
    timesteps, episodes, the metrics and their `_nonfinite` counts). timing:
    aggregation.study_timing's table (study, library, task, algo, variant, seed, run, epoch,
    timesteps, train_wall_s, train_cpu_s, eval_wall_s, eval_cpu_s, episodes; train_* the epoch's
    training seconds, NaN at epoch 0). index: the study's index (study, library, task, algo,
    variant, seed, run, epochs_done, finished). algorithms: the registry's algorithms, whose
    order fixes the colors; labels of others are not drawn."""
    wanted, libraries, seeds, timing = task_frames(index, task, algorithms, seeds, timing)
    joined = seeds[present(seeds, "return")][[*KEYS, "return"]].merge(cumulative_hours(timing)[[*KEYS, *COST_ROWS]], on=KEYS)
    style = label_styles(wanted, algorithms)
    fig, axes = grid(len(COST_ROWS), len(libraries))
    for row, (clock, xlabel) in enumerate(COST_ROWS.items()):
        lines = seed_interval(joined, "return", ["library", "algo", "variant", "epoch"], x=clock)
        for ax, library in zip(axes[row], libraries):
            ax.set_title(panel_title(library, "R against training time"), fontsize=10)
            ax.set_xlabel(xlabel)
            panel = lines[lines["library"] == library]
            if panel.empty:
                placeholder(ax)
            note_nonfinite(ax, draw_lines(ax, panel, ["algo", "variant"], style, x=clock), "mean or time")
        axes[row][0].set_ylabel(AXIS_LABELS["return"])
    return finish(fig, axes, algorithms, [band()], f"{task}: return against training time, a point per epoch, means over seeds")
