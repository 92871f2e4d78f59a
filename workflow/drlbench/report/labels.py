"""How the report and its figures name the metrics (no matplotlib here: tables import them too)."""

from __future__ import annotations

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
