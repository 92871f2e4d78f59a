"""Each algorithm's color, each variant's line style, and the order of algorithms, arms and
libraries: the same in every figure of every study."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

import matplotlib
import pandas as pd

from drlbench.analysis.comparisons import arm_names
from drlbench.plan.config import LIBRARY_ORDER
from drlbench.plan.thesis import THESIS_ALGORITHMS
from drlbench.report.labels import arm_rank

LINE_STYLES = ["-", "--", ":", "-."]

Style = Callable[[Any], tuple[str, Any, str]]  # a line's key -> (legend label, color, line style)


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


def label_styles(wanted: pd.DataFrame, algorithms: Sequence[str]) -> Style:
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


def arm_styles(arms: Iterable[str], algorithms: Sequence[str]) -> Style:
    """Per arm ('sac', 'ppo2 (normalized)'): the arm, its first word's color, and a line style
    per suffix where arms have several."""
    colors = algorithm_colors(algorithms)
    suffixes = list(dict.fromkeys(arm.partition(" ")[2] for arm in arms))

    def style(arm: str) -> tuple[str, Any, str]:
        line = LINE_STYLES[suffixes.index(arm.partition(" ")[2]) % len(LINE_STYLES)] if len(suffixes) > 1 else "-"
        return arm, colors.get(arm.split(" ")[0], "0.4"), line

    return style


def sort_arms(arms: Iterable[str], algorithms: Sequence[str]) -> list[str]:
    """Labels whose first word is an algorithm, in the algorithms' order, then by name."""
    return sorted(set(arms), key=arm_rank(algorithm_order(algorithms)))
