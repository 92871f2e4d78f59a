"""The protocol's per-episode numbers (Section 3.1): small pure functions over arrays."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def discounted_return(rewards: Sequence[float], gamma: float) -> float:
    """G = sum_t gamma^t r_t over one episode's rewards r_0..r_T (shape (T+1,))."""
    rewards = np.asarray(rewards, dtype=np.float64)
    return float(np.sum(rewards * gamma ** np.arange(len(rewards))))


def episodes_within_budget(lengths: Sequence[int], budget: int) -> int:
    """How many episodes count: the largest n with sum(lengths[:n]) <= budget.

    lengths: (N,) episode lengths in index order. The episodes that complete within the step
    budget count; the one cut off by it, and all after it, do not.
    """
    return int(np.searchsorted(np.cumsum(lengths), budget, side="right"))
