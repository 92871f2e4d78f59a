"""Figures in the thesis's style: per task and metric, a panel per library, a line per algorithm
(mean over seeds) with its 95% confidence band in a transparent version of its color."""

from __future__ import annotations

from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

METRIC_LABELS = {
    "discounted_return": "J (discounted return)",
    "return": "R (undiscounted return)",
    "value_estimate": "V (value estimate at the initial state)",
    "length": "episode length",
    "entropy": "policy entropy",
}
LINE_STYLES = ["-", "--", ":", "-."]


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


def metric_figure(
    aggregate: pd.DataFrame,
    task: str,
    metric: str,
    algorithms: Sequence[str],
    fixed_horizon: Mapping[str, bool],
) -> plt.Figure:
    """aggregate: the aggregate table (one row per study/library/task/algo/variant/epoch/metric).
    algorithms: the registry's algorithm order, which fixes the colors."""
    data = aggregate[(aggregate["task"] == task) & (aggregate["metric"] == metric)]
    libraries = [lib for lib in dict.fromkeys(data["library"]) if not (metric == "length" and fixed_horizon[f"{lib}/{task}"])]
    if not libraries:
        raise ValueError(f"no data to plot for task {task!r}, metric {metric!r}")
    colors = algorithm_colors(algorithms)
    variants = list(dict.fromkeys(data["variant"]))
    sns.set_theme(style="whitegrid", context="notebook")
    figure, axes = plt.subplots(1, len(libraries), figsize=(4.6 * len(libraries), 3.8), squeeze=False, sharex=True)
    for ax, library in zip(axes[0], libraries):
        panel = data[data["library"] == library]
        for (algo, variant), line in panel.groupby(["algo", "variant"], sort=False):
            line = line.sort_values("epoch")
            label = algo if len(variants) == 1 else f"{algo} ({variant})"
            style = LINE_STYLES[variants.index(variant) % len(LINE_STYLES)]
            ax.plot(line["epoch"], line["mean"], style, color=colors[algo], label=label, linewidth=1.8)
            ax.fill_between(line["epoch"], line["ci_low"], line["ci_high"], color=colors[algo], alpha=0.2, linewidth=0)
        ax.set_title(library)
        ax.set_xlabel("epoch")
        ax.xaxis.get_major_locator().set_params(integer=True)
    axes[0][0].set_ylabel(METRIC_LABELS[metric])
    handles, labels = {}, []
    for ax in axes[0]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    order = algorithm_order(algorithms)
    labels = sorted(handles, key=lambda label: (order.index(label.split(" ")[0]), label))
    figure.legend([handles[label] for label in labels], labels, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    n = int(data["n"].max())
    figure.suptitle(f"{task}: {METRIC_LABELS[metric]}, mean of {n} seeds with 95% confidence bands")
    figure.tight_layout()
    return figure
