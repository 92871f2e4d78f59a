"""The panels of a figure and the texts around them: the grid, each panel's title and notes, the
legend in the right margin and the suptitle, placed by measuring them in inches."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.legend import Legend
from matplotlib.patches import Patch
from matplotlib.text import Text
from matplotlib.transforms import Bbox

from drlbench.report.figures.png import DPI
from drlbench.report.figures.styles import sort_arms

#: seaborn's whitegrid theme in the notebook context (theme.mplstyle says why it is a file).
THEME = Path(__file__).parents[1] / "theme.mplstyle"
EMPTY = "no finished runs yet"
#: Inches between the panels' texts and what is next to them, and from the figure's edges.
PAD = 0.1


def grid(rows: int, columns: int, *, width: float = 4.6, height: float = 3.4, **share: Any) -> tuple[plt.Figure, np.ndarray]:
    """The whitegrid panels, with room on the right for the legend (placed by finish)."""
    plt.style.use(THEME)
    # Titles at the panels' top: matplotlib's automatic placement measures every tick label of
    # every panel again at each draw (the ticks are below, so it would put them there too).
    plt.rcParams["axes.titley"] = 1.0
    rows, columns = max(rows, 1), max(columns, 1)
    size = (max(width * columns + 1.6, 7.5), height * rows + 0.9)
    # At the saved DPI from the start: the texts _fit measures are then measured once (matplotlib
    # caches a text's extent per DPI).
    return plt.subplots(rows, columns, figsize=size, dpi=DPI, squeeze=False, **share)


def panel_title(library: str | None, what: str) -> str:
    return what if library is None else f"{library}: {what}"


def placeholder(ax: plt.Axes, text: str = EMPTY) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes)


def note_nonfinite(ax: plt.Axes, flagged: Sequence[str], what: str = "mean") -> None:
    """Names on the panel the points that are not drawn for being inf or NaN."""
    if flagged:
        ax.text(
            0.02,
            0.98,
            f"non-finite {what}, not drawn: " + "; ".join(flagged),
            ha="left",
            va="top",
            fontsize=7,
            color="firebrick",
            wrap=True,
            transform=ax.transAxes,
            zorder=5,
            bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none", "pad": 1},
        )


def band(label: str = "band: 95% CI of the mean") -> tuple[Patch, str]:
    """The legend's entry for the filled bands."""
    return Patch(facecolor="0.5", alpha=0.3, linewidth=0), label


def _legend(fig: plt.Figure, algorithms: Sequence[str], extra: Sequence[tuple[Any, str]] = ()) -> Legend | None:
    """One entry per label over all panels, in algorithm order, then `extra` (what the bands
    mean), right-aligned at the figure's right edge (_fit leaves it a margin)."""
    handles: dict[str, Any] = {}
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    labels = sort_arms(handles, algorithms)
    entries = [(handles[label], label) for label in labels] + list(extra)
    if not entries:
        return None
    return fig.legend(*zip(*entries), loc="center right", borderaxespad=0, frameon=False, fontsize=9)


def _overhang(ax: plt.Axes, renderer: Any) -> np.ndarray:
    """How far, in inches, the panel's title, tick labels and axis labels reach past it: left,
    bottom, right, top. Its lines and bands are not measured: they stay inside it."""
    parts = [ax.bbox, ax.title.get_window_extent(renderer)]
    parts += [box for box in (axis.get_tightbbox(renderer, for_layout_only=True) for axis in (ax.xaxis, ax.yaxis)) if box is not None]
    union = Bbox.union(parts)
    reach = [ax.bbox.x0 - union.x0, ax.bbox.y0 - union.y0, union.x1 - ax.bbox.x1, union.y1 - ax.bbox.y1]
    return np.array(reach) / ax.figure.dpi


def _place(fig: plt.Figure, reach: np.ndarray, legend_width: float, title_height: float) -> tuple[float, float]:
    """subplots_adjust with the margins and gaps `reach` (rows, columns, 4: _overhang of each
    panel) asks for, the legend's width on the right and the suptitle's height on top (inches);
    returns the panels' bottom and top (figure fractions)."""
    width, height = fig.get_size_inches()
    rows, columns, _ = reach.shape
    left, bottom = reach[:, 0, 0].max() + PAD, reach[-1, :, 1].max() + PAD
    right, top = reach[:, -1, 2].max() + legend_width + PAD, reach[0, :, 3].max() + title_height + PAD
    across = reach[:, 1:, 0].max(initial=0) + reach[:, :-1, 2].max(initial=0) + PAD
    down = reach[1:, :, 3].max(initial=0) + reach[:-1, :, 1].max(initial=0) + PAD
    panel_width = max((width - left - right - (columns - 1) * across) / columns, PAD)
    panel_height = max((height - top - bottom - (rows - 1) * down) / rows, PAD)
    fig.subplots_adjust(
        left=left / width, right=1 - right / width, bottom=bottom / height, top=1 - top / height, wspace=across / panel_width, hspace=down / panel_height
    )
    return bottom / height, 1 - top / height


def _ticks(axes: np.ndarray) -> list[tuple[tuple[float, ...], tuple[float, ...]]]:
    return [(tuple(ax.get_xticks()), tuple(ax.get_yticks())) for ax in axes.flat]


def _fit(fig: plt.Figure, axes: np.ndarray, title: Text, legend: Legend | None) -> None:
    """Place the grid of panels in the room the texts around them leave, measured in inches: the
    suptitle at the top, the legend in the right margin, and between and around the panels their
    titles, tick labels and axis labels. Constrained layout measures every line and band too,
    about 1 s a figure at thesis size. Again where the panels' new size moved their ticks: the
    tick labels' width follows them. A suptitle wider than the figure widens it."""
    renderer = fig.canvas.get_renderer()
    legend_width = legend.get_window_extent(renderer).width / fig.dpi + PAD if legend is not None else 0.0
    title_width, title_height = title.get_window_extent(renderer).size / fig.dpi + PAD
    fig.set_figwidth(max(fig.get_figwidth(), title_width + PAD))  # a one-column figure's suptitle can be wider than it
    ticks = _ticks(axes)
    for _ in range(3):
        bottom, top = _place(fig, np.array([[_overhang(ax, renderer) for ax in row] for row in axes]), legend_width, title_height)
        ticks, before = _ticks(axes), ticks
        if ticks == before:
            break
    title.set_y(1 - PAD / fig.get_figheight())
    if legend is not None:
        legend.set_bbox_to_anchor((1 - PAD / fig.get_figwidth(), (bottom + top) / 2), transform=fig.transFigure)


def finish(fig: plt.Figure, axes: np.ndarray, algorithms: Sequence[str], extra: Sequence[tuple[Any, str]], title: str) -> plt.Figure:
    """The figure's legend (_legend) and suptitle, and its panels placed around them (_fit)."""
    legend = _legend(fig, algorithms, extra)
    _fit(fig, axes, fig.suptitle(title, va="top"), legend)
    return fig
