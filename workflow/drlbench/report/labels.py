"""How the report and its figures name the metrics and order the arms (no matplotlib here: tables
import them too)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

#: Names of the metrics, as the report's tables and the panels' titles spell them.
METRIC_LABELS = {
    "discounted_return": "J (discounted return)",
    "return": "R (undiscounted return)",
    "value_estimate": "V (value estimate at the initial state)",
    "length": "episode length",
    "entropy": "policy entropy",
}


#: The y axis of a metric, with its unit where it has one.
AXIS_LABELS = {
    "discounted_return": "J (discounted return)",
    "return": "R (sum of rewards)",
    "value_estimate": "V (value estimate)",
    "length": "episode length (steps)",
    "entropy": "entropy (nats)",
}


def arm_rank(order: Sequence[str]) -> Callable[[str], tuple[int, str]]:
    """A sort key for arm labels ('sac', 'ppo2 (normalized)'): by the position of the label's first
    word in `order`, any other after them, then by name."""
    position = {algo: i for i, algo in enumerate(order)}
    return lambda arm: (position.get(arm.split(" ")[0], len(position)), arm)
