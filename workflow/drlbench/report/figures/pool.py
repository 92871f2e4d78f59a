"""A study's figures, drawn across processes: study_drawings lists the figures rule's figures,
draw draws and saves them in processes forked once the tables are read."""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Mapping, Sequence
from functools import partial
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd

from drlbench.report.figures.cost import cost_figure
from drlbench.report.figures.curves import bias_figure, study_figure
from drlbench.report.figures.png import save

#: Where a figure goes, and what draws it.
Drawing = tuple[Path, Callable[[], plt.Figure]]

#: The drawings of the pool in progress, set before it forks: its processes inherit them, and the
#: tables they hold, rather than receive them pickled.
_DRAWINGS: list[Drawing] = []


def study_drawings(
    tables: Mapping[str, pd.DataFrame],
    out: Mapping[str, str | Path],
    *,
    figures: Sequence[Mapping[str, Any]],
    tasks: Sequence[str],
    algorithms: Sequence[str],
    fixed_horizon: Mapping[str, bool],
    epoch_steps: int,
    bands: Sequence[str],
    run_percentiles: Sequence[float],
) -> list[Drawing]:
    """The figures rule's figures: per task its cost_figure (out["cost"]/task.png) and
    bias_figure (out["bias"]/task.png), and each figure of the study (out["figures"]/task/name.png),
    the slowest (cost) first, so that no process is left drawing one alone at the end.
    tables: the study's aggregate, index, seeds and timing; the rest as study_figure takes them."""
    # Each table split by task once: a figure filters only its task's rows (a study's seeds are a
    # million rows at thesis size, and every figure of each task would filter them again).
    of_task = {name: _by_task(tables[name], {*tasks, *(figure["task"] for figure in figures)}) for name in ("aggregate", "index", "seeds", "timing")}
    aggregate, index, seeds, timing = (of_task[name] for name in ("aggregate", "index", "seeds", "timing"))
    drawings = [(Path(out["cost"]) / f"{task}.png", partial(cost_figure, seeds[task], timing[task], index[task], task, algorithms)) for task in tasks]
    drawings += [
        (Path(out["bias"]) / f"{task}.png", partial(bias_figure, seeds[task], index[task], task, algorithms, epoch_steps=epoch_steps)) for task in tasks
    ]
    study = partial(
        study_figure, algorithms=algorithms, fixed_horizon=fixed_horizon, epoch_steps=epoch_steps, bands=tuple(bands), run_percentiles=tuple(run_percentiles)
    )
    return drawings + [
        (
            Path(out["figures"]) / figure["task"] / f"{figure['name']}.png",
            partial(study, aggregate[figure["task"]], index[figure["task"]], figure=figure, seeds=seeds[figure["task"]]),
        )
        for figure in figures
    ]


def _by_task(table: pd.DataFrame, tasks: Iterable[str]) -> dict[str, pd.DataFrame]:
    """Per task, the table's rows of it (none: an empty table of its columns)."""
    groups = dict(tuple(table.groupby("task", sort=False, observed=True)))
    return {task: groups.get(task, table.iloc[:0]) for task in tasks}


def _draw(number: int) -> None:
    path, make = _DRAWINGS[number]
    save(make(), path)


def draw(drawings: Sequence[Drawing], processes: int = 1) -> None:
    """Draw and save each drawing; with processes > 1, in that many processes forked once the
    tables are read, each taking the next figure as it frees up. Each figure is drawn alone from
    the same tables and written to its own file, so the files do not depend on `processes`."""
    global _DRAWINGS
    processes = min(processes, len(drawings))
    if processes <= 1:
        for path, make in drawings:
            save(make(), path)
        return
    _DRAWINGS = list(drawings)
    try:
        with multiprocessing.get_context("fork").Pool(processes) as pool:
            for _ in pool.imap_unordered(_draw, range(len(drawings))):
                pass
    finally:
        _DRAWINGS = []
