"""What a run shows while it trains: TensorBoard event files, the curve so far for the status
command, and each allocation's own log. All of it is an execution output: in no identity, key,
spec or manifest, and none of it changes a row.

- `results/tensorboard/<run key>/` (runs.TENSORBOARD_DIR): the run's event files, one per
  training process. At each evaluation point, at that point's training step, the protocol's
  numbers over the point's episodes (EVALUATION_SCALARS: the means of the evaluation rows, and
  the episode count); beside them Stable-Baselines3's own scalars (`rollout/*`, `train/*`,
  `time/*`) at its own cadence, through the run's own SummaryWriter; and once, at step 0, the
  run's identity in TensorBoard's hyperparameters view. A process that resumes from a checkpoint
  at step S opens its writer with `purge_step=S + 1`: readers then hide what a killed process
  wrote past the checkpoint, so no step shows twice and none goes backwards. A run trained from
  step 0 starts its event files anew.
- `curve.json` in the run's checkpoint directory: the evaluation points so far (the same means),
  the steps planned and the training throughput measured, rewritten whole at each point; what
  `workflow/status.py` reads of a running run.
- `results/logs/allocations/<run key>/<UTC start>-<SLURM job or pid>.log`: a copy of the run's
  log lines of one training process, which Snakemake's declared log (rewritten by each attempt)
  does not keep.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import shutil
import socket
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from drlbench.plan import runs
from drlbench.store import outputs

#: The TensorBoard tags of an evaluation point: tag -> the evaluation rows' column it is the mean of.
EVALUATION_SCALARS = {
    "eval/return": "return",
    "eval/discounted_return": "discounted_return",
    "eval/value_estimate": "value_estimate",
    "eval/length": "length",
    "eval/entropy": "entropy",
}
#: The tag of a point's episode count.
EPISODES_TAG = "eval/episodes"
CURVE = "curve.json"


def tensorboard_dir(key: str, root: str | Path = ".") -> Path:
    return Path(root) / runs.TENSORBOARD_DIR / key


def allocation_logs_dir(key: str, root: str | Path = ".") -> Path:
    return Path(root) / runs.ALLOCATION_LOGS_DIR / key


def point_means(rows: pd.DataFrame) -> dict[str, float]:
    """{tag: value} of one evaluation point's rows (its episodes): the mean of each column of
    EVALUATION_SCALARS, leaving out one with no value (entropy, for a deterministic policy) or
    absent (a test's stand-in evaluator), and the episode count."""
    means = {tag: float(pd.to_numeric(rows[column], errors="coerce").astype("float64").mean()) for tag, column in EVALUATION_SCALARS.items() if column in rows}
    means = {tag: value for tag, value in means.items() if not math.isnan(value)}
    return means | {EPISODES_TAG: float(len(rows))}


def _flat(value: Any, prefix: str) -> dict[str, Any]:
    """A nested mapping as {dotted key: bool, int, float or str}, what TensorBoard's
    hyperparameters view takes."""
    if isinstance(value, Mapping):
        return {key: item for name, inner in value.items() for key, item in _flat(inner, f"{prefix}.{name}" if prefix else str(name)).items()}
    if isinstance(value, (bool, int, float, str)):
        return {prefix: value}
    return {prefix: json.dumps(value)}


def hyperparameters(spec: Mapping[str, Any]) -> dict[str, Any]:
    """The run's identity and key, flat, for TensorBoard's hyperparameters view."""
    return {"run": spec["key"], **_flat(spec["identity"], "")}


class LiveRecord:
    """A training process's live record of its run (see the module's docstring). `directory`: its
    event files' (tensorboard_dir); `checkpoint_dir`: the run's; `start`: the step it trains from
    (0, or its checkpoint's); `fence`: raises where this process no longer holds the run."""

    def __init__(self, spec: Mapping[str, Any], directory: Path, checkpoint_dir: Path, start: int = 0, fence: Callable[[], None] = lambda: None):
        from stable_baselines3.common.logger import Logger, TensorBoardOutputFormat
        from torch.utils.tensorboard import SummaryWriter
        from torch.utils.tensorboard.summary import hparams

        self.key, self.start, self.fence = spec["key"], start, fence
        self.directory = Path(directory)
        self.curve_path = Path(checkpoint_dir) / CURVE
        self.total = spec["schedule"]["total_steps"]
        if start == 0:
            shutil.rmtree(self.directory, ignore_errors=True)  # trained from step 0: its earlier curves are not this run's
        self.writer = SummaryWriter(log_dir=str(self.directory), purge_step=start + 1 if start else None)
        if start == 0:
            for summary in hparams(hyperparameters(spec), {tag: 0.0 for tag in EVALUATION_SCALARS}):
                self.writer.file_writer.add_summary(summary)

        class Format(TensorBoardOutputFormat):
            def __init__(self, writer):  # the run's writer (purge_step), not one of SB3's numbered folders
                self.writer, self._is_closed = writer, False

        self.logger = Logger(folder=None, output_formats=[Format(self.writer)])

    def point(self, timesteps: int, rows: pd.DataFrame, history: list[tuple[int, pd.DataFrame]], rate: float | None, kinds: list[str] = ()) -> None:
        """One evaluation point: its scalars at its step, and the curve so far (`history`: every
        point's (step, rows), this one's included; `rate`: training steps per second, if measured;
        `kinds`: the CPU kind of each training process so far, drlbench.plan.cpu_kind)."""
        self.fence()
        for tag, value in point_means(rows).items():
            self.writer.add_scalar(tag, value, timesteps)
        self.writer.flush()
        curve = [{"timesteps": int(steps), **point_means(frame)} for steps, frame in history]
        record = {"run": self.key, "total_steps": self.total, "steps_per_second": rate, "time": time.time(), "cpu_kinds": list(kinds), "points": curve}
        outputs.write_text(json.dumps(record), self.curve_path)

    def close(self) -> None:
        self.writer.close()


def read_curve(checkpoint_dir: Path) -> dict[str, Any] | None:
    """A running run's curve.json; None where it has none (yet) or it is being rewritten."""
    try:
        return json.loads((Path(checkpoint_dir) / CURVE).read_text())
    except (OSError, ValueError):
        return None


def expected_end(curve: Mapping[str, Any]) -> float | None:
    """When the run should finish (Unix time), from its last point's step and its throughput."""
    points, rate = curve.get("points") or [], curve.get("steps_per_second")
    if not points or not rate:
        return None
    return curve["time"] + (curve["total_steps"] - points[-1]["timesteps"]) / rate


@contextlib.contextmanager
def allocation_log(key: str, root: str | Path = ".", environ: Mapping[str, str] = os.environ) -> Iterator[Path]:
    """Copy this process's `drlbench` log lines, and the traceback it ends with, to a file of its
    own (allocation_logs_dir), named by its start and its SLURM job or pid."""
    where = f"job{environ['SLURM_JOB_ID']}" if environ.get("SLURM_JOB_ID") else f"{socket.gethostname()}-pid{os.getpid()}"
    directory = allocation_logs_dir(key, root)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-{where}.log"
    handler = logging.FileHandler(path)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    logger = logging.getLogger("drlbench")
    logger.addHandler(handler)
    try:
        yield path
    except BaseException as error:
        record = logger.makeRecord(logger.name, logging.ERROR, __file__, 0, "the training process ended: %r", (error,), sys.exc_info())
        handler.handle(record)
        raise
    finally:
        logger.removeHandler(handler)
        handler.close()
