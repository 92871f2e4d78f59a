"""Where a run stands, read off files alone (manifests, checkpoint directory names, heartbeats,
failure records; the layout is drlbench.jobs.checkpoint_paths's), so that it is safe beside a live Snakemake
or SLURM run: nothing here takes Snakemake's lock or writes anything.

A run's state, first match wins:

- finished: its manifest exists (training writes it last);
- running: its heartbeat was refreshed less than HEARTBEAT_STALE_SECONDS ago (and, where it
  names this host, its process is alive);
- failed: SLURM ended its job in a way the executor plugin does not see (its scheduler record:
  cancelled, preempted, pending for ever), or its failure record names an error that is not a
  signal, or its heartbeat is stale and
  it has no checkpoint and no failure record (killed before its first checkpoint, e.g. out of
  memory);
- resumable: it was stopped by a signal (a time limit or preemption) or before its allocation's
  end (its requeued job goes on in the next), or it has a checkpoint;
  the next train job continues from the newest checkpoint (from the start without one);
- not started: none of these files.
"""

from __future__ import annotations

import json
import os
import socket
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drlbench.jobs import checkpoint_paths, live
from drlbench.plan import runs
from drlbench.plan.studies import Plan, study_steps

STATES = ("finished", "running", "resumable", "failed", "not started")


@dataclass(frozen=True)
class RunState:
    """state: one of STATES; timesteps: the newest complete checkpoint's evaluation point (None
    without one; the total for a finished run); note: the failure's first line, why it stopped, or
    where it runs."""

    key: str
    state: str
    timesteps: int | None = None
    note: str | None = None


def _failure(path: Path) -> dict[str, Any]:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as error:  # being written, or corrupt: still a failure
        return {"error": f"unreadable failure.json ({error})", "signal": None}


def _heartbeat(directory: Path) -> dict[str, Any]:
    try:
        return json.loads(checkpoint_paths.heartbeat_path(directory).read_text())
    except (OSError, ValueError):  # being rewritten: who beats is only a note
        return {}


def _where(beat: Mapping[str, Any]) -> str | None:
    return f"on {beat.get('host')}, pid {beat.get('pid')}, SLURM job {beat.get('slurm_job_id')}" if beat else None


def _dead_here(beat: Mapping[str, Any]) -> bool:
    """Whether the heartbeat's process ran on this host and is gone (killed since its last beat):
    then it is not running, fresh heartbeat or not. Other hosts' processes cannot be asked."""
    if beat.get("host") != socket.gethostname() or not isinstance(beat.get("pid"), int):
        return False
    try:
        os.kill(beat["pid"], 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # alive, another user's
        return False
    return False


def run_state(key: str, total_steps: int, root: str | Path = ".", now: float | None = None) -> RunState:
    """The state of one run from its files under `root` (see the module's docstring)."""
    if os.path.exists(Path(root) / runs.run_outputs(key)["manifest"]):
        return RunState(key, "finished", total_steps)
    directory = checkpoint_paths.checkpoint_dir(key, root)
    try:
        names = set(os.listdir(directory))
    except FileNotFoundError:
        return RunState(key, "not started")
    timesteps = max((steps for name in names if (steps := checkpoint_paths.checkpoint_steps(name)) is not None), default=None)
    if "heartbeat" in names:
        try:
            age = (time.time() if now is None else now) - checkpoint_paths.heartbeat_path(directory).stat().st_mtime
        except FileNotFoundError:  # removed since the listing: the run just finished or stopped
            age = float("inf")
        if age < checkpoint_paths.HEARTBEAT_STALE_SECONDS:
            beat = _heartbeat(directory)
            if not _dead_here(beat):
                return RunState(key, "running", timesteps, _where(beat))
    if "scheduler.json" in names:  # SLURM ended its job after the trainer's last word, if any
        failure = _failure(checkpoint_paths.scheduler_path(directory))
        return RunState(key, "failed", timesteps, str(failure.get("error") or "scheduler.json names no error"))
    if "failure.json" in names:
        failure = _failure(checkpoint_paths.failure_path(directory))
        message = str(failure.get("error") or "").strip().splitlines()
        if failure.get("signal"):
            return RunState(key, "resumable", timesteps, f"stopped by {failure['signal']}")
        if failure.get("continues"):
            return RunState(key, "resumable", timesteps, "stopped before its allocation's end; its job goes on in the next")
        return RunState(key, "failed", timesteps, message[0] if message else "failure.json names no error")
    if timesteps is None and "heartbeat" in names:
        return RunState(key, "failed", None, "heartbeat stale, no checkpoint, no failure.json: killed before its first checkpoint")
    if timesteps is None:
        return RunState(key, "not started")
    return RunState(key, "resumable", timesteps, "heartbeat stale" if "heartbeat" in names else None)


def run_states(plan: Plan, root: str | Path = ".", now: float | None = None) -> dict[str, RunState]:
    """run key -> RunState for every distinct run of the plan."""
    now = time.time() if now is None else now
    return {key: run_state(key, spec["schedule"]["total_steps"], root, now) for key, spec in plan.specs.items()}


def points_done(points: Iterable[int], state: RunState) -> int:
    """How many of `points` (evaluation points, in steps) a run has behind it: all if finished,
    else those <= its newest checkpoint's timesteps (none without one)."""
    if state.state == "finished":
        return len(list(points))
    return 0 if state.timesteps is None else sum(1 for t in points if t <= state.timesteps)


def core_hours_left(core_hours: float, total_steps: int, state: RunState) -> float:
    """core_hours x (total_steps - t) / total_steps, t the newest checkpoint's timesteps (0
    without one, total_steps when finished): the planner's estimate scaled by the steps left."""
    done = total_steps if state.state == "finished" else (state.timesteps or 0)
    return core_hours * (total_steps - done) / total_steps


def status_table(config: Mapping[str, Any], plan: Plan, states: Mapping[str, RunState], core_hours: Mapping[str, float]):
    """One row per study and one for all: its distinct runs per state, its evaluation points done
    and in all (a study's: epoch 0..epochs of each of its runs; all: each run's schedule), and the
    core-hours left of its runs (NaN core-hours, unmeasured, are left out and counted)."""
    import pandas as pd  # here, for start-up speed: the status command's text needs no pandas

    def row(name: str, keys: list[str], points_of) -> dict[str, Any]:
        counts = {s: sum(states[k].state == s for k in keys) for s in STATES}
        left = [core_hours_left(core_hours[k], plan.specs[k]["schedule"]["total_steps"], states[k]) for k in keys]
        return (
            {"study": name, "runs": len(keys)}
            | counts
            | {
                "points done": sum(points_done(points_of(k), states[k]) for k in keys),
                "points": sum(len(points_of(k)) for k in keys),
                "core-hours left": sum(h for h in left if h == h),
                "unmeasured": sum(h != h for h in left),
            }
        )

    rows = []
    for name in config["studies"]:
        epoch_steps, total = study_steps(config, name)
        boundaries = range(0, total + 1, epoch_steps)
        rows.append(row(name, plan.keys_of(name), lambda key: boundaries))
    rows.append(row("all (distinct runs)", list(plan.specs), lambda key: runs.Schedule.from_data(plan.specs[key]["schedule"]).points()))
    return pd.DataFrame(rows)


def _point(plan: Plan, state: RunState) -> str:
    if state.timesteps is None:
        return "none (restarts from 0)"
    points = runs.Schedule.from_data(plan.specs[state.key]["schedule"]).points()
    return f"{points_done(points, state) - 1}/{len(points) - 1} ({state.timesteps} steps)"


def progress_of(curve: Mapping[str, Any] | None) -> str | None:
    """A running run's last evaluation point, its progress and its expected end (from its
    curve.json: drlbench.jobs.live), or None without one."""
    if not curve or not curve.get("points"):
        return None
    last, total = curve["points"][-1], curve["total_steps"]
    end = live.expected_end(curve)
    when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(end)) if end is not None else "not yet measured"
    text = (
        f"return {last.get('eval/return', float('nan')):.1f} at step {last['timesteps']}, {last['timesteps']}/{total} steps ({last['timesteps'] / total:.0%})"
    )
    return f"{text}, expected end {when}" + kind_change(curve.get("cpu_kinds") or [])


def kind_change(kinds: list[str]) -> str:
    """'; trained on CPU kinds a, then b' where a run's training processes ran on more than one
    kind (drlbench.plan.cpu_kind), else ''."""
    distinct = list(dict.fromkeys(kinds))
    return f"; trained on CPU kinds {', then '.join(distinct)}" if len(distinct) > 1 else ""


def curve_table(key: str, total_steps: int, root: str | Path = ".") -> str:
    """A run's curve so far as a table, one row per evaluation point with the means of its
    episodes: a running or stopped run's from its curve.json, a finished one's from its
    evaluation rows."""
    import pandas as pd  # here, for start-up speed

    evaluation = Path(root) / runs.run_outputs(key)["evaluation"]
    if evaluation.exists():
        rows = pd.read_parquet(evaluation)
        points = [{"timesteps": steps, **live.point_means(frame)} for steps, frame in rows.groupby("timesteps")]
        source = f"{evaluation} (finished)"
    else:
        curve = live.read_curve(checkpoint_paths.checkpoint_dir(key, root))
        if curve is None:
            return f"{key}: no evaluation point yet\n"
        points, source = curve["points"], f"{checkpoint_paths.checkpoint_dir(key, root) / live.CURVE} ({progress_of(curve)})"
    table = pd.DataFrame(points).rename(columns=lambda name: name.removeprefix("eval/"))
    return f"# {key}: {len(points)} evaluation points of {total_steps} steps, from {source}\n\n{table.to_markdown(index=False)}\n"


def status_text(
    config: Mapping[str, Any], plan: Plan, states: Mapping[str, RunState], core_hours: Mapping[str, float], limit: int = 20, root: str | Path = "."
) -> str:
    """The counts table, then the failed, resumable and running runs (at most `limit` of each)
    with their newest checkpoint (evaluation point i of n after epoch 0) and error; a running one
    also with its last evaluation point's mean return, its progress and expected end."""
    table = status_table(config, plan, states, core_hours)
    table["core-hours left"] = table["core-hours left"].round(1)
    lines = [
        table.to_markdown(index=False),
        "",
        "Runs are distinct runs (training jobs); a run two studies read counts in both, and once in the last row. "
        "Points: evaluation points behind each run's newest checkpoint (a study's: its epochs 0..epochs). "
        "Core-hours left: the planner's per run (workflow/resources/throughput.csv) times the fraction of its steps left.",
    ]
    for state in ("failed", "resumable", "running"):
        listed = [s for s in states.values() if s.state == state]
        if not listed:
            continue
        shown = f", the first {limit}" if len(listed) > limit else ""
        lines += ["", f"## {state.capitalize()} ({len(listed)}{shown})", ""]
        for run in listed[:limit]:
            curve = live.read_curve(checkpoint_paths.checkpoint_dir(run.key, root)) if state in ("running", "resumable") else None
            progress = progress_of(curve) if state == "running" else kind_change((curve or {}).get("cpu_kinds") or []).removeprefix("; ") or None
            lines.append(f"- {run.key}: newest checkpoint {_point(plan, run)}" + (f": {run.note}" if run.note else "") + (f"; {progress}" if progress else ""))
    return "\n".join(lines) + "\n"
