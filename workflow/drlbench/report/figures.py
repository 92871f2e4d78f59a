"""Figures in the thesis's style: a panel per library (LIBRARY_ORDER), a line per algorithm and
variant (mean over seeds) with its 95% confidence band in a transparent version of its color.
Each algorithm keeps its color in every figure (algorithm_colors); variants differ by line
style. The legend stands outside the data on the right. A non-finite point (inf or NaN) is not
drawn: the line breaks there and the panel names it. A panel without data says so.

study_figure: a study's metrics over epochs, optionally with a band of the individual runs.
bias_figure: the value estimate's bias V - J over epochs.
cost_figure: the return against the cumulative training time (wall-clock and CPU hours).
profile_figure: performance profiles of normalized scores per scope.
score_interval_figure: IQM, median, mean and optimality gap with bootstrap intervals per scope.

study_drawings and draw: the figures rule's figures, drawn across processes."""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Mapping, Sequence
from functools import partial
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.text import Text
from matplotlib.transforms import Bbox
from PIL import Image

from drlbench.analysis.comparisons import arm_names
from drlbench.analysis.scores import ALL_LIBRARIES
from drlbench.plan.config import LIBRARY_ORDER, spans
from drlbench.plan.thesis import THESIS_ALGORITHMS
from drlbench.report.labels import AXIS_LABELS, METRIC_LABELS, arm_rank
from drlbench.stats.intervals import t_half_width
from drlbench.stats.scoring import AGGREGATES
from drlbench.store.outputs import atomic_path

LINE_STYLES = ["-", "--", ":", "-."]
EMPTY = "no finished runs yet"
BANDS = ("confidence", "runs")
KEYS = ["study", "library", "task", "algo", "variant", "seed", "epoch"]
#: The band of the individual runs: thin dotted lines of the line's color at both percentiles.
RUN_LINE = {"linestyle": (0, (1, 1.5)), "linewidth": 1.0, "alpha": 0.9}


#: seaborn's whitegrid theme in the notebook context (theme.mplstyle says why it is a file).
THEME = Path(__file__).with_name("theme.mplstyle")
DPI = 110
#: Colours of a saved figure: matplotlib's flat colours and their anti-aliasing fit a palette, at
#: about a quarter of the bytes of an RGBA PNG (the report embeds every figure: 35 MB of them at
#: thesis size otherwise), and encoding it takes less time than the RGBA PNG.
PALETTE = 256


def save(fig: plt.Figure, path: str | Path) -> None:
    """Write a figure as the pipeline's PNG (DPI, a PALETTE-colour palette: median 2 levels off the
    RGBA rendering, more on anti-aliased edges), atomically (never half a file under its name),
    and free it: one job draws a study's figures."""
    try:
        fig.set_dpi(DPI)  # drawn at it (_grid): _finish placed everything, "tight" would measure it all again
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        image = Image.frombuffer("RGBA", canvas.get_width_height(physical=True), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        # No dithering: it would speckle flat areas and compress worse.
        palette = image.quantize(PALETTE, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
        with atomic_path(path) as tmp:
            palette.save(tmp, format="PNG")
    finally:
        plt.close(fig)


def algorithm_order(algorithms: Sequence[str]) -> list[str]:
    """The thesis's rows in its order, then any other registered algorithm by name."""
    return [a for a in THESIS_ALGORITHMS if a in algorithms] + sorted(set(algorithms) - set(THESIS_ALGORITHMS))


def algorithm_colors(algorithms: Sequence[str]) -> dict[str, tuple[float, float, float]]:
    """A fixed color per algorithm of the registry, the same in every figure of every study."""
    order = list(THESIS_ALGORITHMS) + sorted(set(algorithms) - set(THESIS_ALGORITHMS))
    palette = [tuple(color) for color in matplotlib.colormaps["tab10"].colors]
    if len(order) > 10:
        import seaborn as sns  # only then: it imports scipy.stats, seconds a job

        palette += sns.color_palette("husl", n_colors=len(order) - 10)
    return {algo: palette[i] for i, algo in enumerate(order)}


def ordered_libraries(libraries: Iterable[str]) -> list[str]:
    """LIBRARY_ORDER first, then any other library by name."""
    libraries = set(libraries)
    return [lib for lib in LIBRARY_ORDER if lib in libraries] + sorted(libraries - set(LIBRARY_ORDER))


def libraries_of(index: pd.DataFrame, task: str) -> list[str]:
    return ordered_libraries(index.loc[index["task"] == task, "library"])


# -- shared pieces -------------------------------------------------------------------------------

Style = Callable[[Any], tuple[str, Any, str]]  # a line's key -> (legend label, color, line style)


def _label_styles(wanted: pd.DataFrame, algorithms: Sequence[str]) -> Style:
    """Per (algo, variant) of `wanted` (library, algo, variant): its label, its algorithm's color
    and, where variants are labelled, a line style per variant."""
    colors = algorithm_colors(algorithms)
    labels = arm_names(wanted)
    variants = list(dict.fromkeys(wanted["variant"]))
    by_variant = any(label != algo for (algo, _), label in labels.items())  # else one style for all

    def style(key: tuple[str, str]) -> tuple[str, Any, str]:
        algo, variant = key
        line = LINE_STYLES[variants.index(variant) % len(LINE_STYLES)] if by_variant and variant in variants else "-"
        return labels.get(key, f"{algo} ({variant})"), colors.get(algo, "0.4"), line

    return style


def _arm_styles(arms: Iterable[str], algorithms: Sequence[str]) -> Style:
    """Per arm ('sac', 'ppo2 (normalized)'): the arm, its first word's color, and a line style
    per suffix where arms have several."""
    colors = algorithm_colors(algorithms)
    suffixes = list(dict.fromkeys(arm.partition(" ")[2] for arm in arms))

    def style(arm: str) -> tuple[str, Any, str]:
        line = LINE_STYLES[suffixes.index(arm.partition(" ")[2]) % len(LINE_STYLES)] if len(suffixes) > 1 else "-"
        return arm, colors.get(arm.split(" ")[0], "0.4"), line

    return style


def _sort_arms(arms: Iterable[str], algorithms: Sequence[str]) -> list[str]:
    """Labels whose first word is an algorithm, in the algorithms' order, then by name."""
    return sorted(set(arms), key=arm_rank(algorithm_order(algorithms)))


def _grid(rows: int, columns: int, *, width: float = 4.6, height: float = 3.4, **share: Any) -> tuple[plt.Figure, np.ndarray]:
    """The whitegrid panels, with room on the right for the legend (placed by _finish)."""
    plt.style.use(THEME)
    # Titles at the panels' top: matplotlib's automatic placement measures every tick label of
    # every panel again at each draw (the ticks are below, so it would put them there too).
    plt.rcParams["axes.titley"] = 1.0
    rows, columns = max(rows, 1), max(columns, 1)
    size = (max(width * columns + 1.6, 7.5), height * rows + 0.9)
    # At the saved DPI from the start: the texts _fit measures are then measured once (matplotlib
    # caches a text's extent per DPI).
    return plt.subplots(rows, columns, figsize=size, dpi=DPI, squeeze=False, **share)


def _placeholder(ax: plt.Axes, text: str = EMPTY) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes)


def _note_nonfinite(ax: plt.Axes, flagged: Sequence[str], what: str = "mean") -> None:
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


def _draw_lines(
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


def _legend(fig: plt.Figure, algorithms: Sequence[str], extra: Sequence[tuple[Any, str]] = ()) -> Legend | None:
    """One entry per label over all panels, in algorithm order, then `extra` (what the bands
    mean), right-aligned at the figure's right edge (_fit leaves it a margin)."""
    handles: dict[str, Any] = {}
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    labels = _sort_arms(handles, algorithms)
    entries = [(handles[label], label) for label in labels] + list(extra)
    if not entries:
        return None
    return fig.legend(*zip(*entries), loc="center right", borderaxespad=0, frameon=False, fontsize=9)


def _band(label: str = "band: 95% CI of the mean") -> tuple[Patch, str]:
    """The legend's entry for the filled bands."""
    return Patch(facecolor="0.5", alpha=0.3, linewidth=0), label


#: Inches between the panels' texts and what is next to them, and from the figure's edges.
PAD = 0.1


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


def _finish(fig: plt.Figure, axes: np.ndarray, algorithms: Sequence[str], extra: Sequence[tuple[Any, str]], title: str) -> plt.Figure:
    """The figure's legend (_legend) and suptitle, and its panels placed around them (_fit)."""
    legend = _legend(fig, algorithms, extra)
    _fit(fig, axes, fig.suptitle(title, va="top"), legend)
    return fig


def _present(frame: pd.DataFrame, metric: str) -> pd.Series:
    """The per-seed rows that have the metric: a value, or a non-finite one (seed_means writes
    NaN with a count of 0 for a metric the policy lacks, e.g. entropy of TD3)."""
    counts = frame[f"{metric}_nonfinite"] if f"{metric}_nonfinite" in frame else pd.Series(0, index=frame.index)
    return frame[metric].notna() | counts.gt(0)


def _grouped(frame: pd.DataFrame, by: list[str]) -> tuple[pd.DataFrame, list[tuple[np.ndarray, np.ndarray]]]:
    """The groups of `by` in groupby's sorted order: their keys, and per group size n the groups'
    positions and their rows' positions in `frame`, as a (groups, n) array in frame order. A
    column taken at those rows is one row per group, which numpy reduces exactly as the group
    alone (a loop over thousands of groups cost seconds a figure)."""
    grouped = frame.groupby(by, sort=True)
    ids = grouped.ngroup().to_numpy()
    order = np.argsort(ids, kind="stable")[np.count_nonzero(ids < 0) :]  # rows with a missing key are in no group
    sizes = grouped.size()
    starts = np.cumsum(sizes.to_numpy()) - sizes.to_numpy()
    blocks = []
    for n in np.unique(sizes.to_numpy()):
        which = np.flatnonzero(sizes.to_numpy() == n)
        blocks.append((which, order[starts[which, None] + np.arange(n)]))
    return sizes.index.to_frame(index=False), blocks


def _t_rows(values: np.ndarray, confidence: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t_interval's mean, low and high of each row of `values` (groups, n), with its arithmetic."""
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        mean = values.mean(axis=1)
        if values.shape[1] < 2:
            return mean, np.full_like(mean, np.nan), np.full_like(mean, np.nan)
        half = t_half_width(values.std(axis=1, ddof=1), values.shape[1], confidence)
    finite = np.isfinite(values).all(axis=1)
    return mean, np.where(finite, mean - half, np.nan), np.where(finite, mean + half, np.nan)


def _seed_interval(frame: pd.DataFrame, value: str, by: list[str], x: str | None = None) -> pd.DataFrame:
    """Per `by` group: n, mean, low, high of the Student-t interval over its rows' `value` (one
    per seed; a non-finite one makes the mean non-finite), and the plain mean of `x`."""
    keys, blocks = _grouped(frame, by)
    values, xs = frame[value].to_numpy(float), frame[x].to_numpy(float) if x else None
    out = {column: np.full(len(keys), np.nan) for column in ["n", "mean", "low", "high", *([x] if x else [])]}
    for which, rows in blocks:
        out["n"][which] = rows.shape[1]
        out["mean"][which], out["low"][which], out["high"][which] = _t_rows(values[rows])
        if x is not None:
            out[x][which] = xs[rows].mean(axis=1)
    return keys.assign(**out).astype({"n": "int64"})


def _task_frames(index: pd.DataFrame, task: str, algorithms: Sequence[str], *tables: pd.DataFrame) -> tuple[Any, ...]:
    """The index rows of the task and algorithms, its libraries (or [None] without any), and each
    table restricted to them."""
    wanted = index[(index["task"] == task) & index["algo"].isin(algorithms)]
    libraries = libraries_of(wanted, task) or [None]
    return (wanted, libraries, *(t[(t["task"] == task) & t["algo"].isin(algorithms)] for t in tables))


def _title(library: str | None, what: str) -> str:
    return what if library is None else f"{library}: {what}"


def _ordinal(p: float) -> str:
    if float(p) != int(p):
        return f"{p:g}th"
    p = int(p)
    return f"{p}{'th' if 10 <= p % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(p % 10, 'th')}"


# -- study figure --------------------------------------------------------------------------------


def run_band(seeds: pd.DataFrame, metric: str, percentiles: tuple[float, float] = (10, 90)) -> pd.DataFrame:
    """Per (library, algo, variant, epoch): low and high, the two percentiles over seeds of the
    per-seed means of `metric` (np.percentile, linear), both NaN where any seed's mean is
    non-finite (never hidden by skipping it). seeds: drlbench.analysis.aggregation.seed_means's table."""
    present = seeds[_present(seeds, metric)]
    keys, blocks = _grouped(present, ["library", "algo", "variant", "epoch"])
    low, high = np.full(len(keys), np.nan), np.full(len(keys), np.nan)
    for which, rows in blocks:
        values = present[metric].to_numpy(float)[rows]  # (groups, seeds)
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
    wanted, libraries, data = _task_frames(index, task, figure["algorithms"], aggregate)
    data = data[data["metric"].isin(metrics)].rename(columns={"ci_low": "low", "ci_high": "high"})
    runs = "runs" in bands and seeds is not None
    if runs:
        seeds = seeds[(seeds["task"] == task) & seeds["algo"].isin(figure["algorithms"])]
    style = _label_styles(wanted, algorithms)
    fig, axes = _grid(len(metrics), len(libraries), sharex=True)
    for row, metric in enumerate(metrics):
        band = run_band(seeds, metric, run_percentiles) if runs else None
        for ax, library in zip(axes[row], libraries):
            ax.set_title(_title(library, METRIC_LABELS[metric]), fontsize=10)
            ax.xaxis.get_major_locator().set_params(integer=True)
            if metric == "length" and fixed_horizon.get(f"{library}/{task}", False):
                _placeholder(ax, "fixed horizon: not shown")
                continue
            panel = data[(data["library"] == library) & (data["metric"] == metric)]
            if panel.empty:
                _placeholder(ax)
            runs_here = band[band["library"] == library] if runs else None
            keep = [runs_here["low"], runs_here["high"]] if runs else []
            _note_nonfinite(ax, _draw_lines(ax, panel, ["algo", "variant"], style, x="epoch", band="confidence" in bands, keep=keep))
            if runs:
                _draw_run_band(ax, runs_here, style)
        axes[row][0].set_ylabel(AXIS_LABELS[metric])
    for ax in axes[-1]:
        ax.set_xlabel(f"epoch (× {epoch_steps:,} training steps)")
    explained = []
    if "confidence" in bands:
        explained.append(_band())
    if runs:
        low, high = (_ordinal(p) for p in run_percentiles)
        explained.append((Line2D([], [], color="0.3", **RUN_LINE), f"dotted: {low}-{high}\npercentile of runs"))
    bands_text = "; ".join(label.replace("\n", " ") for _, label in explained)
    return _finish(fig, axes, algorithms, explained, f"{task}: mean of {_seed_count(data, wanted)} seeds per line" + (f"\n{bands_text}" if bands_text else ""))


# -- value-estimate bias -------------------------------------------------------------------------


def bias_figure(seeds: pd.DataFrame, index: pd.DataFrame, task: str, algorithms: Sequence[str], *, epoch_steps: int) -> plt.Figure:
    """The value estimate's bias V - J over epochs: a panel per library, a line per label, the
    mean over seeds of each seed's (value_estimate - discounted_return) with its 95% Student-t
    band (drlbench.stats.intervals.t_interval), and a zero line (gid 'zero').

    seeds: drlbench.analysis.aggregation.seed_means's table (study, library, task, algo, variant, epoch, seed,
    timesteps, episodes, the metrics and their `_nonfinite` counts). index: the study's index
    (study, library, task, algo, variant, seed, run, epochs_done, finished). algorithms: the
    registry's algorithms, whose order fixes the colors; labels of others are not drawn."""
    wanted, libraries, seeds = _task_frames(index, task, algorithms, seeds)
    seeds = seeds[_present(seeds, "value_estimate") & _present(seeds, "discounted_return")]
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        seeds = seeds.assign(bias=seeds["value_estimate"] - seeds["discounted_return"])
    lines = _seed_interval(seeds, "bias", ["library", "algo", "variant", "epoch"])
    style = _label_styles(wanted, algorithms)
    fig, axes = _grid(1, len(libraries), sharex=True)
    for ax, library in zip(axes[0], libraries):
        ax.set_title(_title(library, "value-estimate bias V − J"), fontsize=10)
        ax.axhline(0.0, color="0.2", linewidth=0.8, gid="zero")
        ax.xaxis.get_major_locator().set_params(integer=True)
        ax.set_xlabel(f"epoch (× {epoch_steps:,} training steps)")
        panel = lines[lines["library"] == library]
        if panel.empty:
            _placeholder(ax)
        _note_nonfinite(ax, _draw_lines(ax, panel, ["algo", "variant"], style, x="epoch"))
    axes[0][0].set_ylabel("V − J (value estimate\nminus discounted return)")
    return _finish(fig, axes, algorithms, [_band()], f"{task}: bias of the value estimate at the initial state, mean over seeds")


# -- cost ----------------------------------------------------------------------------------------

COST_ROWS = {"train_wall_s": "cumulative training time\n(wall-clock hours)", "train_cpu_s": "cumulative training time\n(CPU-hours)"}


def cumulative_hours(timing: pd.DataFrame) -> pd.DataFrame:
    """timing (aggregation.study_timing) with train_wall_s and train_cpu_s replaced by the hours
    of training up to each epoch, per label (epoch 0 at 0; a missing epoch time makes the later
    ones NaN)."""
    timing = timing.sort_values(KEYS, kind="stable")
    hours = timing[list(COST_ROWS)].to_numpy(float) / 3600.0
    hours[timing["epoch"].eq(0).to_numpy()] = 0.0
    cumulative = np.full_like(hours, np.nan)
    for _, rows in _grouped(timing, [k for k in KEYS if k != "epoch"])[1]:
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
    wanted, libraries, seeds, timing = _task_frames(index, task, algorithms, seeds, timing)
    joined = seeds[_present(seeds, "return")][[*KEYS, "return"]].merge(cumulative_hours(timing)[[*KEYS, *COST_ROWS]], on=KEYS)
    style = _label_styles(wanted, algorithms)
    fig, axes = _grid(len(COST_ROWS), len(libraries))
    for row, (clock, xlabel) in enumerate(COST_ROWS.items()):
        lines = _seed_interval(joined, "return", ["library", "algo", "variant", "epoch"], x=clock)
        for ax, library in zip(axes[row], libraries):
            ax.set_title(_title(library, "R against training time"), fontsize=10)
            ax.set_xlabel(xlabel)
            panel = lines[lines["library"] == library]
            if panel.empty:
                _placeholder(ax)
            _note_nonfinite(ax, _draw_lines(ax, panel, ["algo", "variant"], style, x=clock), "mean or time")
        axes[row][0].set_ylabel(AXIS_LABELS["return"])
    return _finish(fig, axes, algorithms, [_band()], f"{task}: return against training time, a point per epoch, means over seeds")


# -- normalized scores ---------------------------------------------------------------------------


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
    style = _arm_styles(_sort_arms(profiles["arm"], algorithms), algorithms)
    fig, axes = _grid(1, len(scopes), width=4.2, sharey=True)
    for ax, scope in zip(axes[0], scopes):
        ax.set_title(scope or "performance profile", fontsize=10)
        ax.set_xlabel("normalized score τ")
        ax.set_ylim(-0.02, 1.02)
        panel = lines[lines["scope"] == scope]
        if panel.empty:
            _placeholder(ax)
        _note_nonfinite(ax, _draw_lines(ax, panel, ["arm"], style, x="tau", where="tau"), "fraction")
    axes[0][0].set_ylabel("fraction of runs with score > τ")
    return _finish(fig, axes, algorithms, [_band("band: 95% confidence band")], "performance profiles of the normalized scores")


def _statistics(frame: pd.DataFrame) -> list[str]:
    present = set(frame["statistic"])
    return [s for s in AGGREGATES if s in present] + sorted(present - set(AGGREGATES))


def _counts(panel: pd.DataFrame, column: str) -> str:
    values = sorted({int(v) for v in panel[column] if np.isfinite(v)})
    return "?" if not values else str(values[0]) if len(values) == 1 else f"{values[0]}-{values[-1]}"


HATCHES = {"-": None, "--": "//", ":": "..", "-.": "xx"}  # a variant's bars, after its line style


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
    arms = _sort_arms(score_intervals["arm"], algorithms)
    style = _arm_styles(arms, algorithms)
    fig, axes = _grid(len(scopes), len(statistics), width=3.3, height=0.3 * max(len(arms), 2) + 1.1, sharey=True, sharex="col")
    for row, scope in enumerate(scopes):
        for ax, statistic in zip(axes[row], statistics):
            ax.set_title(_title(scope, statistic), fontsize=10)
            panel = score_intervals[(score_intervals["scope"] == scope) & (score_intervals["statistic"] == statistic)]
            if panel.empty:
                _placeholder(ax)
            _note_nonfinite(ax, _draw_intervals(ax, panel, arms, style), "estimate or interval")
        here = score_intervals[score_intervals["scope"] == scope]
        axes[row][0].set_ylabel(f"{_counts(here, 'tasks')} tasks, {_counts(here, 'runs')} runs" if len(here) else "")
    for ax, statistic in zip(axes[-1], statistics):
        ax.set_xlabel("optimality gap (lower is better)" if statistic == "optimality gap" else "normalized score")
    for ax in axes.flat:
        ax.set_yticks(range(len(arms)), arms)
        ax.set_ylim(len(arms) - 0.5 if arms else 0.5, -0.5)  # the first arm on top
        ax.grid(axis="y", visible=False)
        ax.tick_params(labelbottom=True)  # every row its scale
    return _finish(
        fig,
        axes,
        algorithms,
        [(Line2D([], [], color="black", linewidth=2), "tick: estimate;\nbar: 95% bootstrap interval")],
        "normalized scores: estimates with 95% stratified bootstrap intervals",
    )


# -- a study's figures, across processes ---------------------------------------------------------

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
