"""A run's resumable training state, written, checked and restored: the model's and optimizers'
state dicts, the tensors SB3's `save` leaves out (RecurrentPPO's LSTM states), every Python-side
object of the model and its environments, the replay buffer's
filled part, every random state, and the simulators' state (drlbench.jobs.simulators). Where it
lives: drlbench.jobs.checkpoint_paths."""

from __future__ import annotations

import collections
import copy
import json
import logging
import os
import random
import shutil
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import cloudpickle
import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.buffers import BaseBuffer
from stable_baselines3.common.save_util import recursive_getattr, recursive_setattr
from stable_baselines3.common.vec_env import VecEnv

from drlbench.jobs import simulators
from drlbench.jobs.checkpoint_paths import checkpoint_at, finished_checkpoints, set_aside_dir, set_aside_steps
from drlbench.plan import runs

# ---- Writing and reading a checkpoint -------------------------------------------------------

log = logging.getLogger(__name__)

FORMAT = 1
_TORCH = "torch.pt"  # state dicts of the policy and every optimizer, torch tensors, torch RNG
_STATE = "state.pkl"  # everything else of the model, the environments and the callback, pickled
_META = "meta.json"


class CheckpointError(RuntimeError):
    """A checkpoint that cannot serve the run, for a proven reason: damaged (a file shorter than
    recorded, or read whole and not unpickled), or written for another run, identity or schedule.
    It names the directory and why; `latest` sets it aside. An I/O error is none of these: it
    propagates as the OSError it is, and the checkpoint stays where it is."""


class WrittenByOtherCode(RuntimeError):
    """A checkpoint whose pickled objects this code cannot rebuild (an ImportError or
    AttributeError unpickling it, or restoring it): a change of code, not damage. The job fails
    and leaves it; it names what changed and what to do."""


def identification(spec: Mapping[str, Any]) -> dict[str, Any]:
    """What a checkpoint records of its run and a resume checks (`_mismatch`): the run key, the
    digest of its identity, and its schedule (a longer one resumes a checkpoint whose evaluation
    points agree with it up to the checkpoint's step); `spec`, the digest of both, is what
    checkpoints written before identity and schedule were recorded are checked by."""
    return {
        "run": spec["key"],
        "identity": runs.canonical_digest(spec["identity"]),
        "schedule": dict(spec["schedule"]),
        "spec": runs.spec_digest(spec),
    }


def _mismatch(meta: Mapping[str, Any], wanted: Mapping[str, Any]) -> str | None:
    """Why a checkpoint's meta cannot serve the run `wanted` identifies, or None."""
    if meta.get("format") != FORMAT:
        return f"is of format {meta.get('format')}, and this code reads format {FORMAT}"
    if "identity" in meta and "identity" in wanted:
        if meta.get("run") != wanted["run"] or meta["identity"] != wanted["identity"]:
            return "belongs to another run or identity"
        steps = meta["timesteps"]
        old, new = (runs.Schedule.from_data(data) for data in (meta["schedule"], wanted["schedule"]))
        if steps >= new.total_steps or [t for t in old.points() if t <= steps] != [t for t in new.points() if t <= steps]:
            return f"was written under a schedule whose evaluation points up to its step {steps} differ from this run's"
        return None
    differs = [name for name, value in wanted.items() if name not in ("identity", "schedule") and meta.get(name) != value]
    return f"belongs to another run, schedule or format ({', '.join(differs)} differ)" if differs else None


def _plain(value: Any) -> bool:
    """Data that a deep copy restores exactly and that holds no object of a library."""
    if value is None or isinstance(value, (bool, int, float, str, bytes, np.generic)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype != object
    if isinstance(value, (list, tuple, collections.deque)):
        return all(_plain(item) for item in value)
    if isinstance(value, dict):
        return all(isinstance(k, (str, int)) and _plain(item) for k, item in value.items())
    return False


def _rng_state(value: Any) -> Any:
    """The state of a NumPy random generator, or None for anything else."""
    if isinstance(value, np.random.Generator):
        return ("generator", value.bit_generator.state)
    if isinstance(value, np.random.RandomState):
        return ("random_state", value.get_state())
    return None


def _set_rng_state(value: Any, state: Any) -> None:
    kind, data = state
    if kind == "generator":
        value.bit_generator.state = data
    else:
        value.set_state(data)


def _object_state(obj: Any) -> dict[str, Any]:
    """An object's own attributes that are plain data (copied), random generators (their state)
    and gymnasium spaces (their generator's state). Everything else is structure, rebuilt
    identically from the run's identity."""
    state: dict[str, Any] = {}
    for name, value in vars(obj).items():
        if _plain(value):
            state[name] = ("value", value)
        elif (rng := _rng_state(value)) is not None:
            state[name] = ("rng", rng)
        elif isinstance(value, gym.Space) and value._np_random is not None:
            state[name] = ("space", _rng_state(value._np_random))
    return state


def _set_object_state(obj: Any, state: Mapping[str, Any]) -> None:
    for name, (kind, data) in state.items():
        if kind == "value":
            setattr(obj, name, copy.deepcopy(data))
        elif kind == "rng":
            _set_rng_state(getattr(obj, name), data)
        else:
            space = getattr(obj, name)
            space.seed(0)  # makes its generator exist; the state below replaces it
            _set_rng_state(space._np_random, data)


def _vec_layers(venv: Any) -> Iterator[Any]:
    while True:
        yield venv
        if not hasattr(venv, "venv"):
            return
        venv = venv.venv


def _training_envs(model: Any) -> list[Any]:
    """The training environments inside every layer of the model's vectorized environment."""
    return list(_vec_layers(model.env))[-1].envs


def _python_objects(model: Any) -> dict[str, Any]:
    """The objects whose Python-side state a checkpoint keeps, by a stable name: every layer of
    the vectorized environment (normalization statistics included), every wrapper of every
    training environment, the environment itself and its library's own objects (dm_control's
    environment and task, PyBullet's robot and scene)."""
    objects: dict[str, Any] = {}
    layers = list(_vec_layers(model.env))
    for depth, layer in enumerate(layers):
        objects[f"venv{depth}"] = layer
        for name in ("obs_rms", "ret_rms"):
            if hasattr(layer, name):
                objects[f"venv{depth}.{name}"] = getattr(layer, name)
    for index, env in enumerate(layers[-1].envs):
        depth = 0
        while isinstance(env, gym.Wrapper):
            objects[f"env{index}.wrapper{depth}"] = env
            env, depth = env.env, depth + 1
        objects[f"env{index}"] = env
        inner = getattr(env, "_env", None)  # dm_control's Environment under shimmy
        if inner is not None and hasattr(inner, "physics"):
            objects[f"env{index}.dm_control"] = inner
            objects[f"env{index}.dm_control.task"] = inner.task
        if hasattr(env, "robot") and hasattr(env, "_p"):  # PyBullet
            objects[f"env{index}.robot"] = env.robot
            objects[f"env{index}.scene"] = env.scene
    return objects


def _model_attributes(model: Any) -> dict[str, Any]:
    """The model's attributes that Stable-Baselines3's own `save` pickles (its counters, last
    observation, schedules, action noise, ...), without spaces (their generators are kept in
    place) and without structure (networks, optimizers, environments, buffers)."""
    excluded = set(model._excluded_save_params())
    state_dicts, variables = model._get_torch_save_params()
    excluded |= {name.split(".")[0] for name in state_dicts + variables}
    structure = (torch.nn.Module, torch.optim.Optimizer, VecEnv, BaseBuffer, gym.Space, gym.Env)
    return {k: v for k, v in vars(model).items() if k not in excluded and not isinstance(v, structure)}


def _tensors(value: Any) -> bool:
    """A tensor, or tuples of tensors (RecurrentPPO's LSTM states: ((h, c), (h, c)))."""
    return isinstance(value, torch.Tensor) or (isinstance(value, tuple) and bool(value) and all(_tensors(item) for item in value))


def _excluded_tensors(model: Any) -> dict[str, Any]:
    """The model's tensor state that SB3's own `save` leaves out and no state dict holds:
    RecurrentPPO's `_last_lstm_states`, the training environments' LSTM states between two
    rollouts, which its next rollout starts from."""
    return {name: getattr(model, name) for name in model._excluded_save_params() if _tensors(getattr(model, name, None))}


def _replay_buffer(model: Any) -> Any:
    return getattr(model, "replay_buffer", None)


def _filled(buffer: Any) -> int:
    return buffer.buffer_size if buffer.full else buffer.pos


def _buffer_arrays(buffer: Any) -> dict[str, np.ndarray]:
    return {k: v for k, v in vars(buffer).items() if isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[0] == buffer.buffer_size}


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def save(directory: Path, timesteps: int, identification: Mapping[str, Any], model: Any, extra: Any, inside_epoch: bool = False) -> Path:
    """Write the checkpoint of `model` at `timesteps` into the run's checkpoint `directory`
    atomically, then remove the older ones (`superseded`). `identification`: what a resume checks
    (`identification(spec)`); `extra`: the caller's own state (picklable); `inside_epoch`:
    taken between two evaluation points (named `step-*`, not `epoch-*`).

    The replay buffer's filled part only is written, one .npy file per array."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=directory, prefix=f".epoch-{timesteps:010d}.", suffix=".tmp"))
    try:
        _, variables = model._get_torch_save_params()

        torch.save(
            {
                "parameters": model.get_parameters(),
                "variables": {name: recursive_getattr(model, name) for name in variables},
                "excluded": _excluded_tensors(model),
                "rng": torch.get_rng_state(),
            },
            tmp / _TORCH,
        )
        buffer = _replay_buffer(model)
        buffer_state = None
        if buffer is not None:
            filled = _filled(buffer)
            (tmp / "replay").mkdir()
            arrays = _buffer_arrays(buffer)
            for name, array in arrays.items():
                np.save(tmp / "replay" / f"{name}.npy", array[:filled])
            buffer_state = {"pos": buffer.pos, "full": buffer.full, "filled": filled, "arrays": sorted(arrays)}
        state = {
            "model": _model_attributes(model),
            "objects": {name: _object_state(obj) for name, obj in _python_objects(model).items()},
            "simulators": simulators.save_states(_training_envs(model), tmp),
            "replay_buffer": buffer_state,
            "python_random": random.getstate(),
            "numpy_random": np.random.get_state(),
            "extra": extra,
        }
        with open(tmp / _STATE, "wb") as handle:
            cloudpickle.dump(state, handle)
        files = sorted(p for p in tmp.rglob("*") if p.is_file())
        meta = {
            "format": FORMAT,
            "timesteps": timesteps,
            **identification,
            "files": {str(p.relative_to(tmp)): p.stat().st_size for p in files},
        }
        (tmp / _META).write_text(json.dumps(meta, indent=2, sort_keys=True))
        for path in [*files, tmp / _META]:
            _fsync(path)
        final = checkpoint_at(directory, timesteps, inside_epoch)
        if not final.exists():  # one of the same step stands: this run's, as a resume reads it
            os.replace(tmp, final)
            _fsync(directory)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    superseded(directory, timesteps)
    return final


def superseded(directory: Path, timesteps: int) -> None:
    """Once a checkpoint of `timesteps` is durable: remove the older checkpoints and what was set
    aside at no more steps. A newer checkpoint is never removed."""
    for older, path in finished_checkpoints(directory):
        if older < timesteps:
            shutil.rmtree(path, ignore_errors=True)
    aside = set_aside_dir(directory)
    for entry in sorted(aside.iterdir()) if aside.is_dir() else []:
        steps = set_aside_steps(entry.name)
        if steps is not None and steps <= timesteps:
            shutil.rmtree(entry, ignore_errors=True)


def read(path: Path, identification: Mapping[str, Any]) -> dict[str, Any]:
    """Read a checkpoint directory written by `save`, checking that it is whole and can serve the
    run `identification` names. Raise CheckpointError for proven damage or another run's or
    schedule's checkpoint, WrittenByOtherCode where its objects cannot be rebuilt, and let an
    OSError (EIO, ESTALE: a passing fault) propagate unchanged."""
    path = Path(path)
    try:
        text = (path / _META).read_text()
    except FileNotFoundError as error:  # renamed into place whole: a checkpoint without it is damaged
        raise CheckpointError(f"checkpoint {path} has no {_META}") from error
    try:
        meta = json.loads(text)
    except ValueError as error:
        raise CheckpointError(f"checkpoint {path}: {_META} is not JSON ({error})") from error
    why = _mismatch(meta, identification)
    if why is not None:
        raise CheckpointError(f"checkpoint {path} {why}")
    for name, size in meta["files"].items():
        try:
            actual = os.stat(path / name).st_size
        except FileNotFoundError:
            actual = None
        if actual != size:
            raise CheckpointError(f"checkpoint {path}: {name} is {actual} bytes, {size} written (truncated or damaged)")
    try:
        with open(path / _STATE, "rb") as handle:
            state = cloudpickle.load(handle)
        state["torch"] = torch.load(path / _TORCH, weights_only=False)
    except OSError:
        raise
    except (ImportError, AttributeError) as error:
        raise WrittenByOtherCode(
            f"checkpoint {path} was written by other code: unpickling it raised {type(error).__name__}: {error}. It is left in "
            f"place: install the code that wrote it to resume, or move {path} away to start the run over"
        ) from error
    except Exception as error:  # unpickling a file read whole raises many types where it is damaged
        raise CheckpointError(f"checkpoint {path} cannot be unpickled ({type(error).__name__}: {error})") from error
    state["timesteps"] = meta["timesteps"]
    state["path"] = path
    return state


def set_aside(path: Path, timesteps: int) -> Path:
    """Move a checkpoint (or the snapshots it needed) that cannot serve the run into its run's
    `set-aside/` directory, as `<timesteps>-<name>`; nothing is removed."""
    path = Path(path)
    target_dir = set_aside_dir(path.parent)
    target_dir.mkdir(exist_ok=True)
    target = target_dir / f"{timesteps:010d}-{path.name}"
    suffix = 1
    while target.exists():
        target, suffix = target_dir / f"{timesteps:010d}-{path.name}.{suffix}", suffix + 1
    os.replace(path, target)
    return target


def latest(directory: Path, identification: Mapping[str, Any], discard: Callable[[str], None] = log.warning) -> dict[str, Any] | None:
    """The newest checkpoint of a run that can serve it, or None. One that cannot (CheckpointError)
    is reported through `discard` and set aside, and older ones are tried next; an I/O error or
    WrittenByOtherCode propagates, leaving every checkpoint where it is."""
    for timesteps, path in finished_checkpoints(directory):
        try:
            return read(path, identification)
        except CheckpointError as error:
            moved = set_aside(path, timesteps)
            discard(f"{error}; set aside as {moved}: the run goes on from an older checkpoint or from the start")
    return None


def prepare(model: Any, state: Mapping[str, Any]) -> None:
    """What must be set before `model.learn(reset_num_timesteps=False)` starts: the step
    counter (learn trains to it plus the steps asked) and the last observation (learn resets the
    environments when it has none)."""
    model.num_timesteps = state["model"]["num_timesteps"]
    model._last_obs = state["model"]["_last_obs"]


def restore(model: Any, state: Mapping[str, Any]) -> None:
    """Put the model back into the checkpoint's state; call it once `learn` has set itself up
    (its callback's training start), so that nothing learn's setup does survives."""
    objects = _python_objects(model)
    if set(objects) != set(state["objects"]):
        raise CheckpointError(f"checkpoint {state['path']} does not fit the run's environments")
    model.set_parameters(state["torch"]["parameters"], exact_match=True, device="cpu")

    for name, value in state["torch"]["variables"].items():
        # In place, as SB3's load does: an optimizer holds the tensor itself (SAC's log_ent_coef).
        recursive_setattr(model, f"{name}.data", value.data)
    for name, value in state["torch"].get("excluded", {}).items():  # absent from a checkpoint of code before it
        setattr(model, name, value)
    for name, value in state["model"].items():
        if name != "_total_timesteps":  # learn set this schedule's total, which may be longer than the checkpoint's
            setattr(model, name, value)
    for name, obj in objects.items():
        _set_object_state(obj, state["objects"][name])
    simulators.restore_states(_training_envs(model), state["simulators"], state["path"])
    buffer, saved = _replay_buffer(model), state["replay_buffer"]
    if saved is not None:
        arrays = _buffer_arrays(buffer)
        for name in saved["arrays"]:
            # Memory-mapped, so the copy into the preallocated array is the only one in memory.
            arrays[name][: saved["filled"]] = np.load(state["path"] / "replay" / f"{name}.npy", mmap_mode="r")
        buffer.pos, buffer.full = saved["pos"], saved["full"]
    random.setstate(state["python_random"])
    np.random.set_state(state["numpy_random"])

    torch.set_rng_state(state["torch"]["rng"])
