"""Planning: what the studies produce (figures, known from the config before any job) and what
they cost (runs, training and evaluation steps, core-hours, disk), from the table of measured
throughput that workflow/resources/measure_throughput.py writes. Snakemake imports this module to plan:
no pandas here (drlbench.report.plan_tables prints the plan as tables)."""

from __future__ import annotations

import csv
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drlbench.plan import runs
from drlbench.plan.config import WORKFLOW
from drlbench.plan.registry import policy_type
from drlbench.plan.studies import Plan

#: Measured throughput and sizes, per environment, algorithm and network (workflow/resources/measure_throughput.py).
THROUGHPUT = WORKFLOW / "resources" / "throughput.csv"
#: Tables measured here, for a task or algorithm of a user's own (the measuring scripts' default
#: output, under the working directory's results/, never a tracked file): their rows are read after
#: the shipped table's and replace them where both have one.
MEASURED_HERE = Path("results") / "resources"
#: The statistics rule's tables, by name (drlbench.analysis.statistics_tables builds exactly these).
STATISTICS_TABLES = ("comparisons", "claims", "scores", "score_intervals", "profiles", "improvement", "rankings", "published")
#: Assumed for the tables' disk estimate: episodes per evaluation and bytes per Parquet row.
EPISODES_PER_EVALUATION = 64
BYTES_PER_ROW = 40


def net_of(algorithm: Mapping[str, Any]) -> str:
    """The actor's hidden layers, e.g. '400x300': the throughput table's key (critics of another
    size, as CrossQ's 1024 units, are priced by their algorithm's row)."""
    arch = algorithm["hyperparameters"].get("policy_kwargs", {}).get("net_arch", {})
    layers = arch.get("pi", []) if isinstance(arch, Mapping) else arch
    return "x".join(map(str, layers)) or "default"


@dataclass(frozen=True)
class Figure:
    """One figure of a study: a panel per library for each of `metrics`, a line per algorithm of
    `algorithms` and variant."""

    study: str
    task: str
    name: str
    group: str
    metrics: tuple[str, ...]
    algorithms: tuple[str, ...]

    @property
    def path(self) -> str:
        return f"{self.study}/figures/{self.task}/{self.name}.png"


def tasks_of(config: Mapping[str, Any], study: str) -> list[str]:
    """The study's tasks, in config order (a task is shared by its libraries' environments)."""
    return list(dict.fromkeys(env.split("/")[1] for env in config["studies"][study]["environments"]))


def metrics_of(config: Mapping[str, Any], study: str, task: str, algorithms: tuple[str, ...], metrics: tuple[str, ...]) -> list[str]:
    """The metrics figured for a task: episode length is left out where every library's horizon
    is fixed (Section 3.1), entropy where no algorithm of the figure has one."""
    envs = [env for env in config["studies"][study]["environments"] if env.split("/")[1] == task]
    kept = list(metrics)
    if "length" in kept and all(config["environments"][env]["fixed_horizon"] for env in envs):
        kept.remove("length")
    if "entropy" in kept and not any(policy_type(config["algorithms"][algo]).entropy for algo in algorithms):
        kept.remove("entropy")
    return kept


def figures_of(config: Mapping[str, Any], study: str) -> list[Figure]:
    spec = config["studies"][study]
    figures = spec["figures"]
    groups = figures.get("groups", {"all": spec["algorithms"]})  # never filled: it follows the study's algorithms
    groups = {name: [a for a in algos if a in spec["algorithms"]] for name, algos in groups.items()}
    groups = {name: algos for name, algos in groups.items() if algos}  # algorithms the study does not run are left out
    wanted = tuple(figures["metrics"])
    result = []
    for task in tasks_of(config, study):
        for group, algorithms in groups.items():
            metrics = metrics_of(config, study, task, tuple(algorithms), wanted)
            if figures["one_per_metric"]:
                for metric in metrics:
                    name = metric if len(groups) == 1 else f"{group}_{metric}"
                    result.append(Figure(study, task, name, group, (metric,), tuple(algorithms)))
            elif metrics:
                result.append(Figure(study, task, group, group, tuple(metrics), tuple(algorithms)))
    return result


def throughput_rows(path: Path = THROUGHPUT, here: Path | None = MEASURED_HERE / "throughput.csv") -> dict[tuple[str, str, str, int], dict[str, Any]]:
    """The measured throughput table, and the one measured here where it exists (`here`, whose
    rows replace the shipped ones), as {(environment, algo, net, threads): row}: their one reader
    (the report's DataFrame is made from it). Byte counts are ints and rates floats, as in the
    file; `threads` is the torch threads a row was measured at."""
    rows = _throughput_table(path)
    if here is not None and here.exists():
        rows |= _throughput_table(here)
    return rows


def _throughput_table(path: Path) -> dict[tuple[str, str, str, int], dict[str, Any]]:
    def number(text: str) -> int | float:
        return int(text) if text.lstrip("-").isdigit() else float(text)

    with open(path, newline="") as handle:
        return {
            (row.pop("environment"), row.pop("algo"), row.pop("net"), int(row.pop("threads"))): {
                k: v if k in ("cpu", "date") else number(v) for k, v in row.items()
            }
            for row in csv.DictReader(handle)
        }


RATES = ("train_steps_per_s", "eval_steps_per_s")


def hours_of(train_steps: int, eval_steps: int, rates: Mapping[str, float]) -> float:
    """Wall-clock hours of a run's training and evaluation steps at `rates` (RATES, steps per second)."""
    return (train_steps / rates["train_steps_per_s"] + eval_steps / rates["eval_steps_per_s"]) / 3600


def rates_of(rows: Mapping[tuple, Mapping[str, Any]], environment: str, algo: str, net: str, threads: int) -> tuple[dict[str, float] | None, str]:
    """A run's training and evaluation steps per second on `threads` torch threads, and how
    they were found:

    - 'measured': the table's row for the environment, algorithm, network and thread count;
    - 'scaled': the environment's one-thread row times the smallest speedup measured at that
      count for the algorithm and network on another environment (each rate on its own);
    - 'as one thread': the count was never measured for the algorithm and network, so no speedup
      is counted (the conservative price, named in the plan);
    - (None, 'unmeasured'): no row for the environment, algorithm and network at all."""
    row = rows.get((environment, algo, net, threads))
    if row is not None:
        return {name: float(row[name]) for name in RATES}, "measured"
    base = rows.get((environment, algo, net, 1))
    if base is None:
        return None, "unmeasured"
    speedups = [
        {name: measured[name] / rows[(env, algo, net, 1)][name] for name in RATES}
        for (env, a, n, t), measured in rows.items()
        if (a, n, t) == (algo, net, threads) and (env, algo, net, 1) in rows
    ]
    if not speedups:
        return {name: float(base[name]) for name in RATES}, "as one thread"
    return {name: float(base[name]) * min(speedup[name] for speedup in speedups) for name in RATES}, "scaled"


def first_labels(plan: Plan) -> dict[str, Any]:
    """Each run key's first label: the environment and algorithm names its costs are looked up by."""
    first: dict[str, Any] = {}
    for label, key in plan.labels.items():
        first.setdefault(key, label)
    return first


def run_cost(key: str, spec: Mapping[str, Any], label: Any, rows: Mapping[tuple, Mapping[str, Any]], keep: Any) -> dict[str, Any]:
    """One run's steps, estimated wall-clock hours on its torch threads and core-hours (wall x
    threads; NaN where the table has no row for its environment, algorithm and network, `rates`
    says how they were found: rates_of) and disk: the planner's row, and the basis of a job's
    runtime. rows: products.throughput_rows, read once, since a pandas .loc per run was most of
    the cost of pricing thousands."""
    schedule = runs.Schedule.from_data(spec["schedule"])
    points = schedule.points()
    net = net_of(spec["identity"]["algorithm"])
    threads = int(spec["identity"]["threads"])
    train_steps, eval_steps = schedule.total_steps, len(points) * spec["identity"]["evaluation"]["eval_steps"]
    rates, basis = rates_of(rows, label.environment, label.algo, net, threads)
    row = rows.get((label.environment, label.algo, net, 1)) or rows.get((label.environment, label.algo, net, threads))
    measured = rates is not None
    wall = hours_of(train_steps, eval_steps, rates) if measured else float("nan")
    return {
        "run": key,
        "environment": label.environment,
        "algo": label.algo,
        "net": net,
        "threads": threads,
        "measured": measured,
        "rates": basis,
        "train_steps": train_steps,
        "eval_steps": eval_steps,
        "wall_hours": wall,
        "core_hours": wall * threads,
        "snapshot_bytes": len(runs.kept_snapshots(points, keep)) * row["snapshot_bytes"] if measured else float("nan"),
        "all_snapshot_bytes": len(points) * row["snapshot_bytes"] if measured else float("nan"),
        "final_bytes": row["final_bytes"] if measured else float("nan"),
        "table_bytes": len(points) * EPISODES_PER_EVALUATION * BYTES_PER_ROW,
    }
