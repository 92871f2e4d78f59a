"""Where a run's resumable training state lives, outside everything Snakemake owns.

Snakemake deletes a failed job's declared outputs, so the state a retry resumes from lives under
results/checkpoints/<run key>/, which no rule declares:

- `epoch-<timesteps:010d>/`: the checkpoint taken at that evaluation point (an epoch boundary);
  `step-<timesteps:010d>/`: one taken inside an epoch (every `cluster.checkpoint_every`, and
  before an allocation ends: drlbench.jobs.allocation). Written as `.epoch-<timesteps>.<random>.tmp/`
  (every file fsynced), then renamed; a directory named `epoch-*` or `step-*` is therefore complete.
  Once it is in place the older ones are removed (never a newer one), so one is kept (two for a
  moment). `meta.json` inside names the run, the digest of its identity, its schedule and each
  file's size.
- `set-aside/<timesteps:010d>-<name>/`: a checkpoint (or the snapshots it needed) that cannot
  serve the run, proven damaged or written for another identity or schedule: renamed, never
  removed, until a checkpoint of at least as many steps is durable (or the run is finished).
- `writers/<generation:08d>.json`: the run's lease (drlbench.jobs.lease): the process that may
  write the run's files; no other one writes, moves or deletes any of them.
- `constraint.json`: where `cluster.cpu_kind_features` is set, the features of the node the run
  first ran on, written by the Snakemake process's status hook (drlbench.jobs.slurm): its
  retries' and requeued allocations' constraint.
- `curve.json`: the evaluation points so far, for the status command (drlbench.jobs.live).
- `snapshots/`: the snapshots of the evaluation points passed so far; training's `snapshots`
  output is made from it when the run finishes.
- `heartbeat`: a small JSON file (host, pid, SLURM job id) whose modification time a training
  process refreshes every HEARTBEAT_SECONDS while it runs.
- `failure.json`: written when a training process ends with an error: {"error", "signal",
  "timesteps", "time", "continues"}; `signal` is the signal's name ("SIGTERM") when it was
  stopped by one; `continues` is true when it stopped before its allocation's end to go on in the
  next.
- `scheduler.json`: written by the Snakemake process when SLURM ended the run's job in a way the
  executor plugin does not see (cancelled, preempted, pending for ever: drlbench.jobs.slurm):
  {"slurm_job_id", "error", "time"}; removed when a training process starts.

The whole directory is removed once the run's outputs are complete (its manifest is written),
by the process that holds the lease. Names starting with `.` and ending with `.tmp` are a writer's
temporary files; the next holder of the lease removes those a killed writer left.
"""

from __future__ import annotations

import re
from pathlib import Path

CHECKPOINTS_DIR = "results/checkpoints"


#: How often a running job refreshes its heartbeat, and after how long one counts as stale.
HEARTBEAT_SECONDS = 30


HEARTBEAT_STALE_SECONDS = 120


_CHECKPOINT = re.compile(r"(?:epoch|step)-(\d{10})")


def checkpoint_dir(key: str, root: str | Path = ".") -> Path:
    return Path(root) / CHECKPOINTS_DIR / key


def checkpoint_at(directory: Path, timesteps: int, inside_epoch: bool = False) -> Path:
    """A checkpoint's directory: `epoch-<timesteps>` at an evaluation point, `step-<timesteps>` inside an epoch."""
    return Path(directory) / f"{'step' if inside_epoch else 'epoch'}-{timesteps:010d}"


def checkpoint_steps(name: str) -> int | None:
    """The timesteps of a complete checkpoint's directory name (`epoch-<timesteps>`, `step-<timesteps>`), else None."""
    match = _CHECKPOINT.fullmatch(name)
    return int(match.group(1)) if match else None


def finished_checkpoints(directory: Path) -> list[tuple[int, Path]]:
    """(timesteps, path) of the complete checkpoints in a run's checkpoint directory, newest
    first. Reads directory names only."""
    try:
        entries = list(Path(directory).iterdir())
    except FileNotFoundError:
        return []
    found = [(steps, entry) for entry in entries if (steps := checkpoint_steps(entry.name)) is not None]
    return sorted(found, reverse=True)


def set_aside_dir(directory: Path) -> Path:
    return Path(directory) / "set-aside"


def set_aside_steps(name: str) -> int | None:
    """The timesteps of a set-aside entry's name (`<timesteps:010d>-<name>`), else None."""
    steps, _, rest = name.partition("-")
    return int(steps) if len(steps) == 10 and steps.isdigit() and rest else None


def writers_dir(directory: Path) -> Path:
    return Path(directory) / "writers"


def is_temporary(name: str) -> bool:
    """A writer's temporary file or directory (drlbench.store.outputs, checkpoints.save)."""
    return name.startswith(".") and name.endswith(".tmp")


def heartbeat_path(directory: Path) -> Path:
    return Path(directory) / "heartbeat"


def failure_path(directory: Path) -> Path:
    return Path(directory) / "failure.json"


def scheduler_path(directory: Path) -> Path:
    return Path(directory) / "scheduler.json"


def snapshots_dir(directory: Path) -> Path:
    return Path(directory) / "snapshots"
