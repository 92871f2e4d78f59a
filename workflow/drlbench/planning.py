"""Planning: what the studies produce (figures, known from the config before any job) and what
they cost (runs, training and evaluation steps, core-hours, disk), from the table of measured
throughput that workflow/benchmarks/throughput.py writes. pandas is imported only for costs:
Snakemake imports this module to plan its figures."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from drlbench import runs
from drlbench.config import METRICS, seeds_of
from drlbench.registry import has_entropy
from drlbench.studies import Plan, labels_of, study_steps

#: Measured throughput and sizes, per environment, algorithm and network (benchmarks/throughput.py).
THROUGHPUT = Path(__file__).resolve().parent.parent / "resources" / "throughput.csv"
#: Assumed for the tables' disk estimate: episodes per evaluation and bytes per Parquet row.
EPISODES_PER_EVALUATION = 64
BYTES_PER_ROW = 40


def net_of(algorithm: Mapping[str, Any]) -> str:
    """The policy's hidden layers, e.g. '400x300' (the actor's; critics have the same here)."""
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
    if "entropy" in kept and not any(has_entropy(config["algorithms"][algo]["class"]) for algo in algorithms):
        kept.remove("entropy")
    return kept


def figures_of(config: Mapping[str, Any], study: str) -> list[Figure]:
    spec = config["studies"][study]
    figures = spec.get("figures", {})
    groups = figures.get("groups", {"all": spec["algorithms"]})
    groups = {name: [a for a in algos if a in spec["algorithms"]] for name, algos in groups.items()}
    groups = {name: algos for name, algos in groups.items() if algos}  # algorithms the study does not run are left out
    wanted = tuple(figures.get("metrics", METRICS))
    result = []
    for task in tasks_of(config, study):
        for group, algorithms in groups.items():
            metrics = metrics_of(config, study, task, tuple(algorithms), wanted)
            if figures.get("one_per_metric", True):
                for metric in metrics:
                    name = metric if len(groups) == 1 else f"{group}_{metric}"
                    result.append(Figure(study, task, name, group, (metric,), tuple(algorithms)))
            elif metrics:
                result.append(Figure(study, task, group, group, tuple(metrics), tuple(algorithms)))
    return result


def read_throughput(path: Path = THROUGHPUT):
    import pandas as pd

    return pd.read_csv(path).set_index(["environment", "algo", "net"])


def first_labels(plan: Plan) -> dict[str, Any]:
    """Each run key's first label: the environment and algorithm names its costs are looked up by."""
    first: dict[str, Any] = {}
    for label, key in plan.labels.items():
        first.setdefault(key, label)
    return first


def run_cost(key: str, spec: Mapping[str, Any], label: Any, rows: Mapping[tuple, Mapping[str, Any]], keep: Any) -> dict[str, Any]:
    """One run's steps, estimated core-hours (NaN where the table has no row for its environment,
    algorithm and network) and disk: the planner's row, and the basis of a job's runtime. rows:
    the throughput table's, by (environment, algo, net): `throughput.to_dict("index")`, once, since
    a pandas .loc per run was most of the cost of pricing thousands."""
    schedule = runs.Schedule.from_data(spec["schedule"])
    points = schedule.points()
    net = net_of(spec["identity"]["algorithm"])
    train_steps, eval_steps = schedule.total_steps, len(points) * spec["identity"]["evaluation"]["eval_steps"]
    row = rows.get((label.environment, label.algo, net))
    measured = row is not None
    return {
        "run": key, "environment": label.environment, "algo": label.algo, "net": net, "measured": measured,
        "train_steps": train_steps, "eval_steps": eval_steps,
        "core_hours": (train_steps / row["train_steps_per_s"] + eval_steps / row["eval_steps_per_s"]) / 3600 if measured else float("nan"),
        "snapshot_bytes": len(runs.kept_snapshots(points, keep)) * row["snapshot_bytes"] if measured else float("nan"),
        "all_snapshot_bytes": len(points) * row["snapshot_bytes"] if measured else float("nan"),
        "final_bytes": row["final_bytes"] if measured else float("nan"),
        "table_bytes": len(points) * EPISODES_PER_EVALUATION * BYTES_PER_ROW,
    }


def cost_table(config: Mapping[str, Any], plan: Plan, throughput):
    """One row per distinct run: its first label's environment and algorithm, network, training
    and evaluation steps, estimated core-hours, and disk (snapshots kept, final model)."""
    import pandas as pd

    first = first_labels(plan)
    keep = config["protocol"]["snapshots"]
    rows = throughput.to_dict("index")
    return pd.DataFrame([run_cost(key, spec, first[key], rows, keep) for key, spec in plan.specs.items()])


def _bytes(value: float) -> str:
    return f"{value / 1e9:,.1f} GB" if value >= 1e9 else f"{value / 1e6:,.0f} MB"


def plan_text(config: Mapping[str, Any], plan: Plan, throughput) -> str:
    """The planner's printout: runs per study, sharing, steps, core-hours per algorithm, disk."""
    import pandas as pd

    costs = cost_table(config, plan, throughput)
    studies = []
    unshared_train = unshared_eval = 0
    for name, study in config["studies"].items():
        epoch_steps, total = study_steps(config, name)
        labels = labels_of(config, name)
        unshared_train += len(labels) * total
        unshared_eval += len(labels) * (study["epochs"] + 1) * config["protocol"]["eval_steps"]
        studies.append({
            "study": name, "runs asked for": len(labels), "distinct runs read": len(plan.keys_of(name)),
            "seeds": len(seeds_of(study)), "epochs": study["epochs"], "epoch steps": epoch_steps, "steps per run": total,
        })
    train, evaluate = int(costs["train_steps"].sum()), int(costs["eval_steps"].sum())
    lines = [
        "# Plan",
        "",
        pd.DataFrame(studies).to_markdown(index=False),
        "",
        f"Distinct runs (training jobs): {len(plan.specs)} for {len(plan.labels)} runs asked for.",
        f"Training steps: {train:,} with sharing, {unshared_train:,} without ({unshared_train / train:.2f}x).",
        f"Evaluation steps (budget x evaluation points): {evaluate:,} with sharing, {unshared_eval:,} without.",
        "",
    ]
    by_algo = costs.groupby(["algo", "net"], sort=False).agg(
        runs=("run", "size"), train_steps=("train_steps", "sum"), eval_steps=("eval_steps", "sum"),
        core_hours=("core_hours", "sum"), unmeasured=("measured", lambda m: int((~m).sum())),
        disk=("snapshot_bytes", "sum"), final=("final_bytes", "sum"),
    ).reset_index()
    by_algo["disk"] = [_bytes(s + f) for s, f in zip(by_algo["disk"], by_algo["final"])]
    by_algo["core_hours"] = by_algo["core_hours"].round(0).astype("int64")
    for column in ("train_steps", "eval_steps"):
        by_algo[column] = [f"{steps:,}" for steps in by_algo[column]]
    by_algo = by_algo.drop(columns="final").rename(columns={"core_hours": "core-hours (1 thread)", "disk": "snapshots + final models"})
    lines += [
        "## Cost per algorithm and network",
        "",
        by_algo.to_markdown(index=False),
        "",
        f"Core-hours in total: {costs['core_hours'].sum():,.0f} (training {costs['train_steps'].sum():,} steps and "
        f"evaluation at the measured steps per second of each algorithm, network and environment; "
        f"{int((~costs['measured']).sum())} runs have no measurement and are not counted).",
        f"Disk: snapshots {_bytes(costs['snapshot_bytes'].sum())} (protocol.snapshots: {config['protocol']['snapshots']}; "
        f"{_bytes(costs['all_snapshot_bytes'].sum())} if every evaluation point kept one), "
        f"final models {_bytes(costs['final_bytes'].sum())}, tables about {_bytes(costs['table_bytes'].sum())} "
        f"(assuming {EPISODES_PER_EVALUATION} episodes per evaluation).",
        f"Throughput table: {THROUGHPUT.relative_to(THROUGHPUT.parents[2])}, re-measured by "
        "`python workflow/benchmarks/throughput.py` (one torch thread).",
    ]
    return "\n".join(lines) + "\n"
