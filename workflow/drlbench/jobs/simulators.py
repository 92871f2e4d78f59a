"""The three simulators' state inside a checkpoint: MuJoCo's integration state (Gymnasium's and
dm_control's environments) and PyBullet's world."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import mujoco
import numpy as np


def _mujoco(env: Any):
    """(MjModel, MjData) of a MuJoCo-based environment (Gymnasium's or dm_control's), else None."""
    data = getattr(env, "data", None)
    if isinstance(data, mujoco.MjData):
        return env.model, data
    inner = getattr(env, "_env", None)
    if inner is not None and hasattr(inner, "physics"):
        return inner.physics.model.ptr, inner.physics.data.ptr
    return None


def save_states(envs: list[Any], directory: Path) -> dict[str, Any]:
    """Each training environment's (`envs`: the innermost vectorized environment's) simulator state: MuJoCo's integration state (positions,
    velocities, actuator activations, controls, applied forces, the solver's warm start, time),
    or PyBullet's full world written with saveBullet to a file in `directory`."""
    states: dict[str, Any] = {}
    for index, env in enumerate(envs):
        env = env.unwrapped
        pair = _mujoco(env)
        if pair is not None:
            spec = mujoco.mjtState.mjSTATE_INTEGRATION
            state = np.empty(mujoco.mj_stateSize(pair[0], spec))
            mujoco.mj_getState(pair[0], pair[1], state, spec)
            states[f"env{index}"] = ("mujoco", state)
        elif hasattr(env, "_p"):
            name = f"env{index}.bullet"
            env._p.saveBullet(str(Path(directory) / name))
            states[f"env{index}"] = ("bullet", name)
        else:
            raise TypeError(f"no way to save the simulator state of {type(env).__name__}")
    return states


def restore_states(envs: list[Any], states: Mapping[str, Any], directory: Path) -> None:
    for index, env in enumerate(envs):
        env = env.unwrapped
        kind, data = states[f"env{index}"]
        if kind == "mujoco":
            m, d = _mujoco(env)
            mujoco.mj_setState(m, d, data, mujoco.mjtState.mjSTATE_INTEGRATION)
            mujoco.mj_forward(m, d)  # the derived quantities dm_control's next step reads
        else:
            env._p.restoreState(fileName=str(Path(directory) / data))
