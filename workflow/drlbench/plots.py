"""Figures in the thesis's style: per task, a row per metric and a panel per library, a line per
algorithm and variant (mean over seeds) with its 95% confidence band in a transparent version of
its color. Each algorithm keeps its color in every figure; variants differ by line style."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from drlbench.metrics import spans  # noqa: E402

METRIC_LABELS = {
    "discounted_return": "J (discounted return)",
    "return": "R (undiscounted return)",
    "value_estimate": "V (value estimate at the initial state)",
    "length": "episode length",
    "entropy": "policy entropy",
}
LINE_STYLES = ["-", "--", ":", "-."]
LIBRARY_ORDER = ("gym", "pybullet", "dmc")

#: The thesis's rows keep their colors whatever else a config registers.
THESIS_ALGORITHMS = ("a2c", "trpo", "ppo1", "ppo2", "ddpg", "td3", "sac")


def algorithm_order(algorithms: Sequence[str]) -> list[str]:
    """The thesis's rows in its order, then any other registered algorithm by name."""
    return [a for a in THESIS_ALGORITHMS if a in algorithms] + sorted(set(algorithms) - set(THESIS_ALGORITHMS))


def algorithm_colors(algorithms: Sequence[str]) -> dict[str, tuple[float, float, float]]:
    """A fixed color per algorithm of the registry, the same in every figure of every study."""
    order = list(THESIS_ALGORITHMS) + sorted(set(algorithms) - set(THESIS_ALGORITHMS))
    palette = sns.color_palette("tab10", n_colors=10) + sns.color_palette("husl", n_colors=max(0, len(order) - 10))
    return {algo: palette[i] for i, algo in enumerate(order)}


def libraries_of(index: pd.DataFrame, task: str) -> list[str]:
    libraries = set(index.loc[index["task"] == task, "library"])
    return [lib for lib in LIBRARY_ORDER if lib in libraries] + sorted(libraries - set(LIBRARY_ORDER))


def line_labels(lines: pd.DataFrame) -> dict[tuple[str, str], str]:
    """(algo, variant) -> legend label: the algorithm alone where no panel shows it with two
    variants (the general study), else 'algo (variant)'."""
    several = lines.groupby(["library", "algo"])["variant"].nunique().gt(1).any()
    pairs = lines[["algo", "variant"]].drop_duplicates().itertuples(index=False)
    return {(a, v): f"{a} ({v})" if several else a for a, v in pairs}


def study_figure(
    aggregate: pd.DataFrame,
    index: pd.DataFrame,
    figure: Mapping[str, Any],
    algorithms: Sequence[str],
    fixed_horizon: Mapping[str, bool],
) -> plt.Figure:
    """aggregate: the study's aggregate table; index: its index (every label, finished or not).
    figure: drlbench.planning.Figure as data (task, metrics, algorithms). algorithms: the
    registry's order, which fixes the colors."""
    task, metrics = figure["task"], list(figure["metrics"])
    wanted = index[(index["task"] == task) & index["algo"].isin(figure["algorithms"])]
    data = aggregate[(aggregate["task"] == task) & aggregate["algo"].isin(figure["algorithms"]) & aggregate["metric"].isin(metrics)]
    libraries = libraries_of(wanted, task)
    colors = algorithm_colors(algorithms)
    variants = list(dict.fromkeys(wanted["variant"]))
    labels = line_labels(wanted)
    by_variant = any(label != algo for (algo, _), label in labels.items())  # else one style for all
    sns.set_theme(style="whitegrid", context="notebook")
    fig, axes = plt.subplots(len(metrics), len(libraries), figsize=(4.6 * len(libraries), 3.4 * len(metrics) + 0.6), squeeze=False, sharex=True)
    for row, metric in enumerate(metrics):
        for ax, library in zip(axes[row], libraries):
            ax.set_title(f"{library}: {METRIC_LABELS[metric]}", fontsize=10)
            if metric == "length" and fixed_horizon[f"{library}/{task}"]:
                ax.text(0.5, 0.5, "fixed horizon: not shown", ha="center", va="center", transform=ax.transAxes)
                continue
            panel = data[(data["library"] == library) & (data["metric"] == metric)]
            if panel.empty:
                ax.text(0.5, 0.5, "no finished runs yet", ha="center", va="center", transform=ax.transAxes)
            flagged = []
            for (algo, variant), line in panel.groupby(["algo", "variant"], sort=False):
                line = line.sort_values("epoch")
                style = LINE_STYLES[variants.index(variant) % len(LINE_STYLES)] if by_variant else "-"
                finite = np.isfinite(line["mean"])  # an inf or NaN mean breaks the line, and is named
                ax.plot(line["epoch"], line["mean"].where(finite), style, color=colors[algo], label=labels[(algo, variant)], linewidth=1.8)
                ax.fill_between(line["epoch"], line["ci_low"], line["ci_high"], color=colors[algo], alpha=0.2, linewidth=0)
                if not finite.all():
                    flagged.append(f"{labels[(algo, variant)]} at epochs {spans(line.loc[~finite, 'epoch'].tolist())}")
            if flagged:
                ax.text(0.02, 0.98, "non-finite mean, not drawn: " + "; ".join(flagged), ha="left", va="top", fontsize=7,
                        color="firebrick", wrap=True, transform=ax.transAxes)
            ax.xaxis.get_major_locator().set_params(integer=True)
        axes[row][0].set_ylabel(METRIC_LABELS[metric].split(" (")[0])
    for ax in axes[-1]:
        ax.set_xlabel("epoch")
    handles: dict[str, Any] = {}
    for ax in axes.flat:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    order = algorithm_order(algorithms)
    legend = sorted(handles, key=lambda label: (order.index(label.split(" ")[0]), label))
    fig.legend([handles[label] for label in legend], legend, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    finished = data.groupby(["library", "algo", "variant"])["n"].max()
    expected = int(wanted.groupby(["library", "algo", "variant"])["seed"].nunique().max())
    if finished.empty:
        seeds = "0"
    else:
        low, high = int(finished.min()), int(finished.max())
        seeds = str(high) if low == high else f"{low}-{high}"
    fig.suptitle(f"{task}: mean of {seeds} of {expected} seeds per line, with 95% confidence bands")
    fig.tight_layout()
    return fig
