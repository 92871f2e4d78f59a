"""What the measuring scripts share (workflow/resources/measure_*.py, which write the tables the
planner reads, and workflow/benchmarks/): the machine's CPU, this process's memory, the general
study's label of an algorithm, a prefilled replay buffer and a job's training rate. Nothing of
the pipeline imports it."""

from __future__ import annotations

import copy
import platform
import resource
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from drlbench.plan.registry import policy_type
from drlbench.plan.studies import Label, labels_of
from drlbench.protocol.algorithm_classes import hyperparameter
from drlbench.protocol.models import build_model, make_training_env


def cpu_name() -> str:
    """The CPU's model name (/proc/cpuinfo), else what platform knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _status_mb(field: str) -> float | None:
    """A field of /proc/self/status in MB (Linux only), None where there is none."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(f"{field}:"):
                return int(line.split()[1]) / 1024  # kB
    except OSError:
        pass
    return None


def resident_mb() -> float:
    """This process's resident memory now (VmRSS)."""
    found = _status_mb("VmRSS")
    if found is None:
        raise OSError("no VmRSS in /proc/self/status (Linux only)")
    return found


def peak_mb() -> float:
    """This process's peak RSS. VmHWM, not ru_maxrss: a child process's ru_maxrss starts at its
    parent's peak (Linux keeps it across exec), VmHWM belongs to the process's own memory."""
    found = _status_mb("VmHWM")
    return found if found is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux


def general_label(config: Mapping[str, Any], environment: str, algorithm: str, seed: int = 0) -> Label:
    """The general study's label of `algorithm` on `environment`: its variant is the one the study
    runs there (the captions' normalization per task)."""
    library, task = environment.split("/")
    return next(label for label in labels_of(config, "general") if (label.library, label.task, label.algo, label.seed) == (library, task, algorithm, seed))


def prefill(buffer, rng, chunk: int = 10000) -> None:
    """Random data in every row of SB3's ReplayBuffer, then marked full. In chunks of rows, so
    that no temporary array as large as the buffer adds to the peak measured."""
    for start in range(0, buffer.buffer_size, chunk):
        rows = slice(start, start + chunk)
        for name in ("observations", "next_observations", "actions", "rewards"):
            array = getattr(buffer, name, None)
            if array is not None and array.size:
                part = array[rows]
                part[...] = rng.standard_normal(part.shape)
        buffer.actions[rows].clip(-1, 1, out=buffer.actions[rows])
        buffer.dones[rows] = 0
        buffer.timeouts[rows] = 0
    buffer.pos, buffer.full = 0, True


def train_rate(identity, off_policy_steps: int = 1024) -> tuple[float, object]:
    """Training steps per second, and the model: on-policy over whole updates, off-policy after
    its learning starts (lowered to one batch: seconds, not hours)."""
    algorithm = identity["algorithm"]
    env = make_training_env(identity)
    if policy_type(algorithm).on_policy:
        model = build_model(identity, env)
        steps = max(2 * hyperparameter(algorithm, "n_steps") * algorithm["n_envs"], 2048)
        start = time.perf_counter()
        model.learn(steps)
    else:
        identity = copy.deepcopy(identity)
        hyper = identity["algorithm"]["hyperparameters"]
        hyper["learning_starts"] = hyperparameter(algorithm, "batch_size")
        model = build_model(identity, env)
        period = hyperparameter(algorithm, "train_freq")
        model.learn(period * max(1, -(-hyper["learning_starts"] // period)) + period)  # past the start, one update
        steps = max(off_policy_steps, 2 * period)
        start = time.perf_counter()
        model.learn(steps, reset_num_timesteps=False)
    seconds = time.perf_counter() - start
    env.close()
    return steps / seconds, model
