"""What a training job asks a cluster for: CPUs, time and memory, from the run's spec alone.

- threads: the run's torch threads (its identity's `threads`).
- runtime (minutes): the planner's per-run estimate of its wall-clock on its threads
  (products.run_cost, from the measured throughput table at that thread count, or priced
  conservatively: products.rates_of), times RUNTIME_SAFETY, times the attempt, so that a job
  killed by its time limit asks for more on its retry; never under MIN_RUNTIME_MINUTES, and never
  over `cluster.max_runtime`, on any attempt: a run that needs longer is trained over several
  allocations (drlbench.jobs.allocation).
- mem_mb: BASE_MB (interpreter, torch, Stable-Baselines3 and the model), the environment
  library's imports (import_mb) and each of the job's environments (env_mb: a PyBullet
  environment holds 29 MB, a DeepMind Control one 14 MB, a Gymnasium MuJoCo one 1 MB; a job has
  protocol.eval_envs of them and n_envs for training), plus the replay buffer counted twice (the
  buffer and a copy of its filled part, for saving or loading a checkpoint), times MEMORY_MARGIN.
  `python workflow/benchmarks/performance.py --only memory` measures every algorithm's job on its
  largest task against this.

Sizes of observations and actions, and the environments' memory, come from
workflow/resources/spaces.csv (measured by workflow/resources/measure_spaces.py; a task of a user's own
from results/resources/spaces.csv, which the same script writes), so that Snakemake never builds
an environment to plan. A task measured in neither is priced as the largest measured one
(unmeasured_space), and the plan names it.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from drlbench.plan.config import WORKFLOW
from drlbench.plan.products import MEASURED_HERE, RATES, first_labels, hours_of, run_cost, throughput_rows

#: Measured spaces per configured environment (workflow/resources/measure_spaces.py).
SPACES = WORKFLOW / "resources" / "spaces.csv"
#: The throughput table is a median on an idle core; a cluster core may be slower or shared.
RUNTIME_SAFETY = 2.0
#: Start-up (imports, environments) and a scheduler's minute granularity.
MIN_RUNTIME_MINUTES = 10
#: Peak RSS of the thesis's SAC job on gym/ant with a 1000-row buffer, 511 MB (benchmarks/memory.py
#: --buffer-size 1000, 17 December 2026), less its 17 environments and their imports (42 MB by
#: spaces.csv), rounded up. Before the environments were counted apart, PyBullet's on-policy jobs
#: peaked at 970 MB against a request of 578 MB.
BASE_MB = 470
#: Copies of the replay buffer budgeted: the buffer, and its filled part saved or loaded by a checkpoint.
BUFFER_COPIES = 2
#: Measured on-policy peaks are 0.95 of the request at 1.05 (PyBullet, 16 evaluation environments):
#: a library version or allocator that takes a few percent more must not kill the job.
MEMORY_MARGIN = 1.15
#: SB3's ReplayBuffer: actions are stored as float32 (float64 is cast down); rewards, dones and
#: timeouts as float32; observations in the observation space's own dtype.
ACTION_BYTES = 4
SCALAR_FIELDS_BYTES = 3 * 4


def read_spaces(path: Path = SPACES, here: Path | None = MEASURED_HERE / "spaces.csv") -> dict[str, dict[str, float]]:
    """{environment name: {obs_dim, obs_itemsize, act_dim (int), import_mb, env_mb}} from the
    measured table, and the one measured here where it exists (`here`, whose rows replace the
    shipped ones: products.MEASURED_HERE)."""
    spaces = {}
    for table in (path, here):
        if table is None or not table.exists():
            continue
        with open(table, newline="") as handle:
            spaces |= {
                row["environment"]: {k: int(row[k]) for k in ("obs_dim", "obs_itemsize", "act_dim")} | {k: float(row[k]) for k in ("import_mb", "env_mb")}
                for row in csv.DictReader(handle)
            }
    return spaces


def unmeasured_space(spaces: Mapping[str, Mapping[str, float]]) -> dict[str, float]:
    """The space a task without a measurement is priced as: the largest of each measured column
    (observation and action sizes, item size, library imports and environment memory), so that
    its request is at least every measured task's; the plan names such a task."""
    return {column: max(space[column] for space in spaces.values()) for column in next(iter(spaces.values()))}


def replay_buffer_bytes(algorithm: Mapping[str, Any], space: Mapping[str, int]) -> int:
    """Bytes of SB3's ReplayBuffer once full; 0 for on-policy algorithms (no `buffer_size`).
    Its buffer_size is divided among n_envs, so the total is buffer_size rows."""
    hyper = algorithm["hyperparameters"]
    if "buffer_size" not in hyper:
        return 0
    observation_copies = 1 if hyper.get("optimize_memory_usage", False) else 2  # observations and next_observations
    row = observation_copies * space["obs_dim"] * space["obs_itemsize"] + space["act_dim"] * ACTION_BYTES + SCALAR_FIELDS_BYTES
    return int(hyper["buffer_size"]) * row


def mem_mb(algorithm: Mapping[str, Any], space: Mapping[str, float], eval_envs: int) -> int:
    """A job's request: its base, environments (eval_envs for evaluation, n_envs for training)
    and two copies of its replay buffer, with the margin."""
    environments = space["import_mb"] + (eval_envs + algorithm.get("n_envs", 1)) * space["env_mb"]
    return math.ceil((BASE_MB + environments + BUFFER_COPIES * replay_buffer_bytes(algorithm, space) / 2**20) * MEMORY_MARGIN)


def wall_hours(cost: Mapping[str, Any], rows: Mapping[tuple[str, str, str, int], Mapping[str, Any]]) -> float:
    """products.run_cost's wall_hours; for a run the table has not measured (a task or algorithm
    added since), the slowest one-thread rates measured for its algorithm and network, else the
    slowest of all. rows: products.throughput_rows."""
    if cost["measured"]:
        return float(cost["wall_hours"])
    one_thread = [row for (_, _, _, threads), row in rows.items() if threads == 1]
    same = [row for (_, algo, net, threads), row in rows.items() if (algo, net, threads) == (cost["algo"], cost["net"], 1)]
    rates = same or one_thread
    return hours_of(cost["train_steps"], cost["eval_steps"], {name: min(row[name] for row in rates) for name in RATES})


def runtime_minutes(hours: float, attempt: int = 1, limit: int | None = None) -> int:
    """Minutes asked for attempt `attempt` (1, 2, ...) of a run estimated at `hours` of
    wall-clock, at most `limit` (cluster.max_runtime)."""
    minutes = max(MIN_RUNTIME_MINUTES, math.ceil(hours * 60 * RUNTIME_SAFETY * attempt))
    return minutes if limit is None else min(minutes, limit)


class JobResources:
    """The train rule's resources per run key, from the plan; tables read once, on first use."""

    def __init__(self, config: Mapping[str, Any], plan: Any):
        self.config, self.plan = config, plan
        self._first = None
        self._rows = None
        self._wall_hours: dict[str, float] = {}
        self._spaces = None

    def _label(self, key: str):
        if self._first is None:
            self._first = first_labels(self.plan)
        return self._first[key]

    def _hours(self, key: str) -> float:
        """The planner's wall-clock hours for the run on its threads, computed once per run."""
        if key not in self._wall_hours:
            if self._rows is None:
                self._rows = throughput_rows()
            cost = run_cost(key, self.plan.specs[key], self._label(key), self._rows, self.config["protocol"]["snapshots"])
            self._wall_hours[key] = wall_hours(cost, self._rows)
        return self._wall_hours[key]

    def runtime(self, key: str, attempt: int = 1) -> int:
        return runtime_minutes(self._hours(key), attempt, self.config["cluster"]["max_runtime"])

    def seconds(self, key: str) -> float:
        """The planner's estimate of the run's wall-clock on its threads (its scheduling priority)."""
        return round(self._hours(key) * 3600, 1)

    def mem_mb(self, key: str) -> int:
        if self._spaces is None:
            self._spaces = read_spaces()
        space = self._spaces.get(self._label(key).environment) or unmeasured_space(self._spaces)
        return mem_mb(self.plan.specs[key]["identity"]["algorithm"], space, self.config["protocol"]["eval_envs"])

    def threads(self, key: str) -> int:
        return int(self.plan.specs[key]["identity"]["threads"])
