"""The planner's printout and its table of costs per run (the plan rule and the status command):
the plan's numbers (drlbench.plan.planning) as tables."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from drlbench.plan.config import seeds_of
from drlbench.plan.planning import EPISODES_PER_EVALUATION, THROUGHPUT, first_labels, run_cost, throughput_rows
from drlbench.plan.studies import Plan, labels_of, study_steps


def read_throughput(path: Path = THROUGHPUT) -> pd.DataFrame:
    """The measured throughput table (planning.throughput_rows), indexed by (environment, algo, net)."""
    rows = throughput_rows(path)
    return pd.DataFrame(list(rows.values()), index=pd.MultiIndex.from_tuples(list(rows), names=["environment", "algo", "net"]))


def planned_costs(config: Mapping[str, Any], plan: Plan, throughput):
    """One row per distinct run: its first label's environment and algorithm, network, training
    and evaluation steps, estimated core-hours, and disk (snapshots kept, final model)."""
    first = first_labels(plan)
    keep = config["protocol"]["snapshots"]
    rows = throughput.to_dict("index")
    return pd.DataFrame([run_cost(key, spec, first[key], rows, keep) for key, spec in plan.specs.items()])


def _bytes(value: float) -> str:
    return f"{value / 1e9:,.1f} GB" if value >= 1e9 else f"{value / 1e6:,.0f} MB"


def plan_text(config: Mapping[str, Any], plan: Plan, throughput) -> str:
    """The planner's printout: runs per study, sharing, steps, core-hours per algorithm, disk."""
    costs = planned_costs(config, plan, throughput)
    studies = []
    unshared_train = unshared_eval = 0
    for name, study in config["studies"].items():
        epoch_steps, total = study_steps(config, name)
        labels = labels_of(config, name)
        unshared_train += len(labels) * total
        unshared_eval += len(labels) * (study["epochs"] + 1) * config["protocol"]["eval_steps"]
        studies.append(
            {
                "study": name,
                "runs asked for": len(labels),
                "distinct runs read": len(plan.keys_of(name)),
                "seeds": len(seeds_of(study)),
                "epochs": study["epochs"],
                "epoch steps": epoch_steps,
                "steps per run": total,
            }
        )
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
    by_algo = (
        costs.groupby(["algo", "net"], sort=False)
        .agg(
            runs=("run", "size"),
            train_steps=("train_steps", "sum"),
            eval_steps=("eval_steps", "sum"),
            core_hours=("core_hours", "sum"),
            unmeasured=("measured", lambda m: int((~m).sum())),
            disk=("snapshot_bytes", "sum"),
            final=("final_bytes", "sum"),
        )
        .reset_index()
    )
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
        f"Throughput table: {THROUGHPUT.relative_to(THROUGHPUT.parents[2])}, re-measured by `python workflow/benchmarks/throughput.py` (one torch thread).",
    ]
    return "\n".join(lines) + "\n"
