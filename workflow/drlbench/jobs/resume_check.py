"""Whether a configured algorithm resumes exactly: a tiny run trained in one go, the same run
killed (SIGKILL) right after its first checkpoint and resumed, and every output of the two
compared, naming what differs. A checkpoint holds SB3's `save`, the model's plain attributes and
what drlbench.jobs.checkpoints knows of; a module or optimizer of a class's own may fall outside
it, and this is how a user finds out (workflow/check_resume.py)."""

from __future__ import annotations

import copy
import json
import signal
import subprocess
import sys
import time
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import torch
from stable_baselines3.common.save_util import recursive_getattr

from drlbench.jobs import checkpoint_paths, snapshots
from drlbench.plan import runs
from drlbench.plan.registry import policy_type
from drlbench.protocol.algorithm_classes import algorithm_class

#: The tiny run: epochs of at least this many steps (a multiple of the rollout), three of them,
#: so that the resumed process trains two epochs past the checkpoint it starts from.
EPOCH_STEPS, EPOCHS = 512, 3
#: Off-policy: updates start within the first epoch, and the buffer stays small to save.
LEARNING_STARTS, BUFFER_SIZE = 100, 100_000
#: The kill lands this long after the first checkpoint is complete: inside the next epoch.
KILL_DELAY_S = 0.3
DRIVER = """
import json, sys
from pathlib import Path
from drlbench.jobs import train
spec, out, directory = json.loads(Path(sys.argv[1]).read_text()), json.loads(sys.argv[2]), Path(sys.argv[3])
train.train(spec, {k: Path(v) for k, v in out.items()}, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
"""


def tiny_spec(identity: Mapping[str, Any], rollout: int) -> dict[str, Any]:
    """The run spec of the check: `identity` (a label's, drlbench.plan.studies.identity_of) with a
    small evaluation budget and, off-policy, learning from the first epoch on; three epochs of
    the smallest multiple of `rollout` (steps between updates) of at least EPOCH_STEPS."""
    identity = copy.deepcopy(dict(identity))
    identity["evaluation"]["eval_steps"] = 1000 if identity["environment"]["id"].startswith("dm_control") else 300
    hyper = identity["algorithm"]["hyperparameters"]
    if not policy_type(identity["algorithm"]).on_policy:
        hyper["learning_starts"] = min(hyper.get("learning_starts", LEARNING_STARTS), LEARNING_STARTS)
        hyper["buffer_size"] = min(hyper.get("buffer_size", BUFFER_SIZE), BUFFER_SIZE)
    epoch = rollout * -(-EPOCH_STEPS // rollout)
    if "total_steps" in identity:
        identity["total_steps"] = EPOCHS * epoch
    return runs.run_spec(runs.run_key(identity), identity, runs.Schedule.of([(epoch, EPOCHS * epoch)]))


def outputs_in(directory: Path) -> dict[str, Path]:
    return {name: directory / file for name, file in runs.OUTPUTS.items()}


def start(spec: Mapping[str, Any], directory: Path) -> subprocess.Popen:
    """A training process of `spec` with its outputs (outputs_in) and checkpoints in `directory`."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "spec.json").write_text(json.dumps(spec))
    out = {k: str(v) for k, v in outputs_in(directory).items()}
    command = [sys.executable, "-c", DRIVER, str(directory / "spec.json"), json.dumps(out), str(directory / "checkpoints")]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def wait_for_checkpoint(process: subprocess.Popen, directory: Path, timeout: float = 1800) -> None:
    """Until the process started in `directory` has finished its first checkpoint."""
    deadline = time.monotonic() + timeout
    while not checkpoint_paths.finished_checkpoints(directory / "checkpoints"):
        if process.poll() is not None:
            _finish(process, "interrupted")
            raise RuntimeError("the interrupted run ended before its first checkpoint")
        if time.monotonic() > deadline:
            process.kill()
            raise RuntimeError(f"no checkpoint within {timeout:.0f} s")
        time.sleep(0.02)


def _finish(process: subprocess.Popen, what: str) -> None:
    _, error = process.communicate()
    if process.returncode:
        raise RuntimeError(f"the {what} run failed (exit status {process.returncode}):\n{error[-3000:]}")


def train_both(spec: Mapping[str, Any], directory: Path, timeout: float = 1800) -> tuple[dict[str, Path], dict[str, Path]]:
    """Train the run uninterrupted (in `directory`/straight) and, side by side, killed after its
    first checkpoint and resumed (in `directory`/resumed); their outputs."""
    straight, resumed = directory / "straight", directory / "resumed"
    once = start(spec, straight)
    killed = start(spec, resumed)
    wait_for_checkpoint(killed, resumed, timeout)
    time.sleep(KILL_DELAY_S)
    killed.send_signal(signal.SIGKILL)
    killed.wait()
    _finish(start(spec, resumed), "resumed")
    _finish(once, "uninterrupted")
    return outputs_in(straight), outputs_in(resumed)


def _frame_differences(name: str, a: pd.DataFrame, b: pd.DataFrame) -> Iterator[str]:
    if list(a.columns) != list(b.columns) or len(a) != len(b):
        yield f"{name}: {len(a)} rows of {list(a.columns)} against {len(b)} of {list(b.columns)}"
        return
    for column in a.columns:
        same = (a[column] == b[column]) | (a[column].isna() & b[column].isna())
        if not same.all():
            row = int(np.argmax(~same.to_numpy()))
            first, second = (getattr(value, "item", lambda v=value: v)() for value in (a[column].iloc[row], b[column].iloc[row]))
            yield f"{name}.{column}: {int((~same).sum())} of {len(a)} rows differ, first at row {row} ({first!r} against {second!r})"


def _tensor_differences(name: str, a: Any, b: Any) -> Iterator[str]:
    """Nested state dicts (parameters, optimizer states) compared exactly."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        if set(a) != set(b):
            yield f"{name}: keys {sorted(map(str, set(a) ^ set(b)))} in one only"
        for key in sorted(set(a) & set(b), key=str):
            yield from _tensor_differences(f"{name}.{key}", a[key], b[key])
    elif isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and len(a) == len(b):
        for index, (x, y) in enumerate(zip(a, b)):
            yield from _tensor_differences(f"{name}[{index}]", x, y)
    elif isinstance(a, torch.Tensor) and isinstance(b, torch.Tensor):
        if a.shape != b.shape or not torch.equal(a, b):
            yield f"{name}: differs" + (f" (largest difference {(a.double() - b.double()).abs().max().item():.3g})" if a.shape == b.shape else "")
    elif a != b:
        yield f"{name}: {a!r} against {b!r}"


def differences(spec: Mapping[str, Any], a: Mapping[str, Path], b: Mapping[str, Path]) -> list[str]:
    """What differs between two runs' outputs (`a`, `b`: runs.OUTPUTS names to paths): their
    evaluation rows and training episodes, every snapshot's policy, and the final model's
    parameters and optimizer states (`get_parameters`); empty where they are identical."""
    found = []
    for name in ("evaluation", "training_episodes"):
        found += _frame_differences(name, pd.read_parquet(a[name]), pd.read_parquet(b[name]))
    names = sorted(path.name for path in a["snapshots"].iterdir())
    if names != sorted(path.name for path in b["snapshots"].iterdir()):
        found.append("snapshots: other evaluation points")
    for name in names:
        if (b["snapshots"] / name).exists():
            sa, sb = (snapshots.load_snapshot(out["snapshots"] / name) for out in (a, b))
            found += _tensor_differences(f"snapshots/{name}", sa, sb)
    cls = algorithm_class(spec["identity"]["algorithm"]["class"])
    pa, pb = (cls.load(out["final"] / "model.zip", device="cpu").get_parameters() for out in (a, b))
    found += _tensor_differences("final", pa, pb)
    return found


def unheld_state(model: Any) -> list[str]:
    """The model's modules and optimizers that no checkpoint holds: attributes outside its
    policy and outside SB3's `_get_torch_save_params`, whose state a resumed run starts afresh
    (the likely cause of a difference; `name (class)` each)."""
    state_dicts, _ = model._get_torch_save_params()
    held = {id(recursive_getattr(model, name)) for name in state_dicts}
    held |= {id(module) for module in model.policy.modules()}
    return [
        f"{name} ({type(value).__module__}.{type(value).__qualname__})"
        for name, value in vars(model).items()
        if isinstance(value, (torch.nn.Module, torch.optim.Optimizer)) and id(value) not in held
    ]
