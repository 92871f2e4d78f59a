"""What a run is: its identity, key, paths, manifest and snapshots.

A run is identified by what it computes, never by the study that asked for it. Its identity is
the resolved configuration that changes its rows:

- the environment's Gymnasium id and wrappers (not its name or its Table 2.1 row);
- the resolved algorithm (class, n_envs, normalize, every hyperparameter given);
- the evaluation numbers that change rows: the step budget, and for SAC the entropy estimate's
  samples and seed (eval_envs does not: the batched evaluation is exact);
- the torch threads (more than one changes the floating-point sums of the bigger networks:
  SAC (400, 300) on Hopper differed after 600 steps with 2 threads; PPO (32, 32) did not);
- the seed;
- the total training steps, only where a schedule over training progress makes every update
  depend on them (A2C's and PPO1's 'linear'). Elsewhere a shorter run is a prefix of a longer
  one and is read from it;
- the protocol version (PROTOCOL_VERSION) of the code, from version 2 on: version 1 is left
  out, so that the runs made before versions existed keep their keys.

The run key `<environment id>/<Class>-<digest>/<seed>` names its directory under results/runs/;
the digest is the SHA-256 of the identity's canonical JSON. Which evaluation points a run has and
how long it trains (its schedule) follow from the studies that need it; they are Snakemake
params of the train job, so a longer request trains the run again.

Snapshots hold only what re-evaluation needs: the policy's weights (actor and critics; no target
networks, no optimizer state) and the observation-normalization statistics.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

# Snakemake imports this module to plan; what trains, saves and loads models (torch, the
# algorithm libraries) is imported inside the functions that need it, so that planning stays fast.

RUNS_DIR = "results/runs"
LOGS_DIR = "results/logs/train"
#: A run's TensorBoard event files (drlbench.jobs.live): an execution output, beside its results.
TENSORBOARD_DIR = "results/tensorboard"
#: Each training process's own log of a run (drlbench.jobs.live), which Snakemake's declared one does not keep.
ALLOCATION_LOGS_DIR = "results/logs/allocations"
#: The files of a run, by output name. `snapshots` and `final` are directories.
OUTPUTS = {
    "evaluation": "evaluation.parquet",
    "training": "training.parquet",
    "training_episodes": "training_episodes.parquet",
    "snapshots": "snapshots",
    "final": "final",
    "manifest": "manifest.json",
}
#: Where the train job moves the manifest of a run whose files no longer match it (damage):
#: the run counts as unfinished, and is trained again.
DAMAGED_MANIFEST = "manifest.json.damaged"
#: Regular expression of a run key, for the train rule's wildcard.
KEY_PATTERN = r"[A-Za-z0-9_.\-]+/[A-Za-z0-9_]+-[0-9a-f]{10}/[0-9]+"

#: The version of the code that makes a run's rows (docs/protocol.md, Protocol versions).
#:
#: Move it up by one with any change that changes a row of a run's tables for the same identity:
#: the evaluation (budget rule, seeds, metrics, the entropy estimates), an environment's build or
#: wrappers, a model's construction or update (the SB2 ports, the optimizers, the schedules,
#: the normalizers, the time limits), the training loop. A refactor that changes no row leaves it.
#: From version 2 on it is part of every identity, so every run key changes with it and no
#: finished run of the old code is read beside the new ones (the old runs' directories are then
#: stale: `python workflow/runs.py stale --remove`). Version 1, the rows made before versions
#: existed, is left out of the identity: those runs keep their keys.
#:
#: Moving it means regenerating the golden rows with it (`python workflow/golden.py --write`,
#: which records the version in tests/golden/golden.json): tests/test_golden.py fails
#: when rows change without it moving, and when it moves without new golden rows.
PROTOCOL_VERSION = 1


def protocol_version_of(record: Mapping[str, Any]) -> int:
    """The protocol version an identity or a manifest records; 1 where it records none (every
    identity of version 1, and the manifests written before versions existed)."""
    return int(record.get("protocol_version", 1))


def with_protocol_version(identity: Mapping[str, Any], version: int | None = None) -> dict[str, Any]:
    """The identity with the protocol version (default PROTOCOL_VERSION) in it from version 2
    on; version 1 is left out, so that its identities and keys stay those of before versions."""
    version = PROTOCOL_VERSION if version is None else version
    identity = {k: v for k, v in identity.items() if k != "protocol_version"}
    if version > 1:
        identity["protocol_version"] = version
    return identity


def canonical_json(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def digest(identity: Mapping[str, Any]) -> str:
    """10 hex digits of the SHA-256 of the identity without its seed (seeds share a directory).
    A protocol version of 1 spelled out counts as none (with_protocol_version leaves it out)."""
    without_seed = {k: v for k, v in identity.items() if k != "seed" and not (k == "protocol_version" and v == 1)}
    return hashlib.sha256(canonical_json(without_seed).encode()).hexdigest()[:10]


def canonical_digest(value: Any) -> str:
    """SHA-256 of a value's canonical JSON, in hex."""
    return hashlib.sha256(canonical_json(value).encode()).hexdigest()


def spec_digest(spec: Mapping[str, Any]) -> str:
    """SHA-256 of what a train job computes (identity and schedule), which checkpoints written
    before they recorded both were identified by."""
    return canonical_digest({"identity": spec["identity"], "schedule": spec["schedule"]})


def run_key(identity: Mapping[str, Any]) -> str:
    env = re.sub(r"[^A-Za-z0-9_.\-]", "-", identity["environment"]["id"])
    cls = identity["algorithm"]["class"].rpartition(".")[2]
    return f"{env}/{cls}-{digest(identity)}/{identity['seed']}"


def configuration_of(key: str) -> str:
    """The key without its seed: the runs that differ only in the seed share it."""
    return key.rpartition("/")[0]


def run_dir(key: str) -> str:
    return f"{RUNS_DIR}/{key}"


def key_of_output(path: str | Path) -> str:
    """The run key of one of its outputs' paths (run_outputs' inverse)."""
    parts = Path(path).parts
    start = len(Path(RUNS_DIR).parts)
    if parts[:start] != Path(RUNS_DIR).parts or len(parts) < start + 4:
        raise ValueError(f"{path} is not an output of a run under {RUNS_DIR}/")
    return "/".join(parts[start : start + 3])


def run_outputs(key: str) -> dict[str, str]:
    return {name: f"{run_dir(key)}/{file}" for name, file in OUTPUTS.items()}


def file_sizes(paths: Mapping[str, str | Path]) -> dict[str, int]:
    """A run's files but its manifest (`paths`: OUTPUTS names to paths; the directories' files
    each), path relative to the manifest's directory -> bytes: what its manifest records as
    `files`, and `damage` checks."""
    directory = Path(paths["manifest"]).parent
    files = [Path(path) for name, path in paths.items() if name != "manifest"]
    files = [inner for path in files for inner in (sorted(path.iterdir()) if path.is_dir() else [path])]
    return {path.relative_to(directory).as_posix(): path.stat().st_size for path in files}


def _recorded(manifest: Mapping[str, Any]) -> dict[str, int | None]:
    """The files a manifest vouches for, with their sizes where it records them. Manifests
    written before `files` existed record the snapshots' sizes and the final model's total."""
    if "files" in manifest:
        return dict(manifest["files"])
    recorded: dict[str, int | None] = {OUTPUTS[name]: None for name in ("evaluation", "training", "training_episodes")}
    for timesteps, size in manifest.get("snapshot_bytes", {}).items():
        recorded[f"{OUTPUTS['snapshots']}/{int(timesteps):010d}.pt"] = size
    return recorded


def damage(key: str, root: str | Path = ".") -> str | None:
    """Why a finished run (one with a manifest) cannot be taken as complete, proven: a file its
    manifest records is missing or has another size than recorded (truncated, or rewritten), or
    the manifest, read whole, is not JSON. None when it is intact, or has no manifest
    (unfinished). An I/O error (EIO, ESTALE: a passing fault) proves nothing and propagates as
    the OSError it is. Stats the files, reads none but the manifest: Snakemake declares the
    manifest alone, so that planning thousands of runs stays fast."""
    return damage_in(os.path.join(root, RUNS_DIR, key))


def damage_in(directory: str | Path) -> str | None:
    """`damage` of the run whose files are in `directory`."""
    directory = os.fspath(directory)  # strings, not Paths: thousands of runs per plan
    try:
        with open(os.path.join(directory, OUTPUTS["manifest"])) as handle:
            text = handle.read()
    except FileNotFoundError:
        return None
    try:
        manifest = json.loads(text)
    except ValueError as error:
        return f"its manifest cannot be read ({type(error).__name__})"
    problems = []
    for name, size in _recorded(manifest).items():
        try:
            found = os.stat(os.path.join(directory, name)).st_size
        except FileNotFoundError:
            problems.append(f"{name} is missing")
            continue
        if size is not None and found != size:
            problems.append(f"{name} has {found} bytes, its manifest recorded {size}")
    if "files" not in manifest and "final_bytes" in manifest:
        final = Path(directory) / OUTPUTS["final"]
        found = sum(path.stat().st_size for path in final.iterdir()) if final.is_dir() else None
        if found != manifest["final_bytes"]:
            problems.append(
                f"{OUTPUTS['final']}/ is missing"
                if found is None
                else f"{OUTPUTS['final']}/ has {found} bytes, its manifest recorded {manifest['final_bytes']}"
            )
    return "; ".join(problems) or None


def damaged_runs(keys: Sequence[str], root: str | Path = ".", unreadable: Callable[[str, OSError], None] | None = None) -> dict[str, str]:
    """{key: what is wrong} for every finished run among `keys` that is proven damaged. Changes
    no file. A run whose files cannot be read now (an OSError) is taken as it stands, reported
    through `unreadable(key, error)`."""
    damaged = {}
    for key in keys:
        try:
            problem = damage(key, root)
        except OSError as error:
            if unreadable is not None:
                unreadable(key, error)
            continue
        if problem is not None:
            damaged[key] = problem
    return damaged


def set_aside(key: str, root: str | Path = ".") -> None:
    """Rename a damaged run's manifest to DAMAGED_MANIFEST, so that it counts as unfinished and
    is trained again. Nothing else is touched: its files stay until the job rewrites them."""
    directory = Path(root) / run_dir(key)
    os.replace(directory / OUTPUTS["manifest"], directory / DAMAGED_MANIFEST)


@dataclass(frozen=True)
class Schedule:
    """When a run is evaluated and how long it trains.

    evaluate: ((every, until), ...): evaluate at every multiple of `every` steps up to `until`
    (0 included). Minimal: no pair's points are a subset of another's. total_steps: the largest
    `until`."""

    evaluate: tuple[tuple[int, int], ...]

    @classmethod
    def of(cls, requests: Sequence[tuple[int, int]]) -> Schedule:
        unique = sorted(set(requests))
        kept = [(every, until) for every, until in unique if not any((e, u) != (every, until) and every % e == 0 and until <= u for e, u in unique)]
        return cls(tuple(kept))

    @classmethod
    def from_data(cls, data: Mapping[str, Any]) -> Schedule:
        """From `as_data`'s spelling (a run spec's `schedule`, lists from JSON or YAML)."""
        return cls(tuple(tuple(pair) for pair in data["evaluate"]))

    @property
    def total_steps(self) -> int:
        return max(until for _, until in self.evaluate)

    def points(self) -> list[int]:
        """Every evaluation point, in steps, ascending (0 first)."""
        return list(_points(self.evaluate))

    def as_data(self) -> dict[str, Any]:
        return {"total_steps": self.total_steps, "evaluate": [list(pair) for pair in self.evaluate]}


@functools.cache
def _points(evaluate: tuple[tuple[int, int], ...]) -> tuple[int, ...]:
    # Thousands of runs share a few schedules: the planner, the status command and each job's
    # runtime request would otherwise build the same few hundred points again for every run.
    return tuple(sorted({t for every, until in evaluate for t in range(0, until + 1, every)}))


def run_spec(key: str, identity: Mapping[str, Any], schedule: Schedule) -> dict[str, Any]:
    """Everything a train job needs, as plain data: its Snakemake params."""
    return {"key": key, "identity": dict(identity), "schedule": schedule.as_data()}


def kept_snapshots(points: Sequence[int], keep: Any) -> list[int]:
    """The evaluation points that keep a snapshot: `all`, `final`, or {every: k} (every k-th point,
    counted from the untrained policy, and the final one)."""
    if keep == "all":
        return list(points)
    if keep == "final":
        return [points[-1]]
    every = keep["every"]
    return sorted(set(points[::every]) | {points[-1]})


def snapshot_path(directory: Path, timesteps: int) -> Path:
    return Path(directory) / f"{timesteps:010d}.pt"
