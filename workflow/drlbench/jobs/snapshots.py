"""A run's policy snapshots: what re-evaluation needs (the policy's weights without target
networks, no optimizer state, and the observation-normalization statistics), written, read, and
evaluated again."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import pandas as pd
import torch

from drlbench.protocol.evaluation import Evaluator
from drlbench.protocol.models import build_model, make_training_env
from drlbench.protocol.policies import ObservationNormalizer, greedy_policy
from drlbench.store import outputs


def snapshot_state(model: Any) -> dict[str, Any]:
    """What re-evaluation needs from a model: the policy's weights without target networks, and
    the observation-normalization statistics (frozen copies)."""
    weights = {k: v.detach().clone() for k, v in model.policy.state_dict().items() if "_target." not in k}
    normalizer = model.get_vec_normalize_env()
    statistics = None
    if normalizer is not None:
        statistics = {
            "mean": torch.as_tensor(normalizer.obs_rms.mean.copy()),
            "var": torch.as_tensor(normalizer.obs_rms.var.copy()),
            "count": float(normalizer.obs_rms.count),
            "clip_obs": float(normalizer.clip_obs),
            "epsilon": float(normalizer.epsilon),
            "min_var": float(getattr(normalizer, "min_var", 0.0)),
        }
    return {"policy": weights, "observation_normalization": statistics}


def save_snapshot(state: Mapping[str, Any], path: Path) -> int:
    """Write a snapshot atomically; return its size in bytes."""

    with outputs.atomic_path(path) as tmp:
        torch.save(dict(state), tmp)
    return Path(path).stat().st_size


def load_snapshot(path: Path) -> dict[str, Any]:
    """A snapshot's state; outputs.CorruptOutput naming it and what to delete if it cannot be read."""

    try:
        return torch.load(path, weights_only=True)
    except Exception as error:  # torch raises several types for truncated or garbage files
        raise outputs.corrupt_output(path, error) from error


def load_policies(identity: Mapping[str, Any], snapshots: str | Path) -> Iterator[tuple[int, Any]]:
    """(timesteps, frozen greedy policy) for every snapshot of a run, in order."""
    files = sorted(Path(snapshots).glob("*.pt"))
    if not files:
        raise FileNotFoundError(f"no snapshots in {snapshots}")
    env = make_training_env(identity)
    model = build_model(identity, env)  # the architecture; its weights are replaced below
    for path in files:
        state = load_snapshot(path)
        missing, unexpected = model.policy.load_state_dict(state["policy"], strict=False)
        if unexpected or any("_target." not in name for name in missing):
            raise ValueError(f"snapshot {path} does not fit the run's policy: missing {missing}, unexpected {unexpected}")
        normalizer = ObservationNormalizer.from_state(state["observation_normalization"])
        yield int(path.stem), greedy_policy(model, normalizer, identity)
    env.close()


def reevaluate(identity: Mapping[str, Any], snapshots: str | Path):
    """Evaluate a run's saved snapshots again: the rows training wrote for those points."""

    evaluator = Evaluator(identity, eval_envs=1)
    for timesteps, policy in load_policies(identity, snapshots):
        evaluator(timesteps, policy)
    evaluator.close()
    return pd.concat(evaluator.frames, ignore_index=True)
