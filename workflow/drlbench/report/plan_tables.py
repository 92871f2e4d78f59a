"""The planner's printout and its table of costs per run (the plan rule and the status command):
the plan's numbers (drlbench.plan.products) as tables."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from drlbench.plan import schedule
from drlbench.plan.config import seeds_of
from drlbench.plan.products import EPISODES_PER_EVALUATION, MEASURED_HERE, THROUGHPUT, first_labels, hours_of, rates_of, run_cost, throughput_rows
from drlbench.plan.resources import read_spaces, unmeasured_space
from drlbench.plan.studies import Plan, labels_of, study_steps


def read_throughput(path: Path = THROUGHPUT) -> pd.DataFrame:
    """The measured throughput table (products.throughput_rows), indexed by (environment, algo, net, threads)."""
    rows = throughput_rows(path)
    return pd.DataFrame(list(rows.values()), index=pd.MultiIndex.from_tuples(list(rows), names=["environment", "algo", "net", "threads"]))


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
        costs.groupby(["algo", "net", "threads"], sort=False)
        .agg(
            runs=("run", "size"),
            train_steps=("train_steps", "sum"),
            eval_steps=("eval_steps", "sum"),
            core_hours=("core_hours", "sum"),
            rates=("rates", lambda r: ", ".join(sorted(set(r)))),
            disk=("snapshot_bytes", "sum"),
            final=("final_bytes", "sum"),
        )
        .reset_index()
    )
    by_algo["disk"] = [_bytes(s + f) for s, f in zip(by_algo["disk"], by_algo["final"])]
    by_algo["core_hours"] = by_algo["core_hours"].round(0).astype("int64")
    for column in ("train_steps", "eval_steps"):
        by_algo[column] = [f"{steps:,}" for steps in by_algo[column]]
    by_algo = by_algo.drop(columns="final").rename(columns={"core_hours": "core-hours", "disk": "snapshots + final models"})
    lines += [
        "## Cost per algorithm and network",
        "",
        by_algo.to_markdown(index=False),
        "",
        f"Core-hours in total: {costs['core_hours'].sum():,.0f} (training {costs['train_steps'].sum():,} steps and "
        f"evaluation at the measured steps per second of each algorithm, network, environment and thread count, "
        f"times the threads; {int((~costs['measured']).sum())} runs have no measurement and are not counted). "
        "Rates: measured at the run's threads; scaled (the one-thread rate times the smallest speedup measured at "
        "that count for the algorithm elsewhere); as one thread (a count never measured: no speedup counted).",
        f"Disk: snapshots {_bytes(costs['snapshot_bytes'].sum())} (protocol.snapshots: {config['protocol']['snapshots']}; "
        f"{_bytes(costs['all_snapshot_bytes'].sum())} if every evaluation point kept one), "
        f"final models {_bytes(costs['final_bytes'].sum())}, tables about {_bytes(costs['table_bytes'].sum())} "
        f"(assuming {EPISODES_PER_EVALUATION} episodes per evaluation).",
        f"Throughput table: {THROUGHPUT.relative_to(THROUGHPUT.parents[2])}, re-measured by `python workflow/resources/measure_throughput.py --out "
        f"{THROUGHPUT.relative_to(THROUGHPUT.parents[2])}` (`--threads 1 2 4 8` on a cluster's node); rows measured here, in "
        f"{MEASURED_HERE / 'throughput.csv'}, replace its rows.",
        *unmeasured_lines(costs),
        "",
        *makespan_lines(config, costs, throughput),
    ]
    return "\n".join(lines) + "\n"


def unmeasured_lines(costs: pd.DataFrame) -> list[str]:
    """What the plan prices without a measurement: tasks with no measured spaces (their memory
    requests) and algorithms with no measured throughput on a task (their time limits), each with
    the command that measures it (into MEASURED_HERE, read after the shipped tables)."""
    lines = []
    spaces = read_spaces()
    missing = sorted(set(costs["environment"]) - set(spaces))
    if missing:
        largest = ", ".join(f"{column} {value:g}" for column, value in unmeasured_space(spaces).items())
        lines.append(
            f"No measured spaces for {', '.join(missing)}: their jobs ask for the memory of the largest measured task ({largest}); "
            f"measure them with `python workflow/resources/measure_spaces.py --configfile <your overlay>` (writes {MEASURED_HERE / 'spaces.csv'})."
        )
    unpriced = costs.loc[~costs["measured"], ["algo", "environment"]].drop_duplicates()
    if len(unpriced):
        pairs = "; ".join(f"{algo} on {', '.join(group['environment'])}" for algo, group in unpriced.groupby("algo", sort=False))
        lines.append(
            f"No measured throughput for {pairs}: not counted above, and their jobs ask for the time of the slowest measured rates; "
            f"measure them with `python workflow/resources/measure_throughput.py --configfile <your overlay> --algorithms ...` (writes "
            f"{MEASURED_HERE / 'throughput.csv'})."
        )
    return lines


def makespan_lines(config: Mapping[str, Any], costs: pd.DataFrame, throughput) -> list[str]:
    """When the plan ends on `cluster.cores` cores and `cluster.jobs` jobs at once, under
    `cluster.max_runtime` (drlbench.plan.schedule's model), per algorithm and in all, and the
    measured thread counts that would end it soonest."""
    cluster = config["cluster"]
    limit, stop = cluster["max_runtime"], cluster["stop_before"]
    priced = costs[costs["measured"]]
    if priced.empty:
        return ["No run is priced: no makespan."]
    jobs = schedule.plan_jobs(priced.to_dict("records"), limit, stop)
    ends = schedule.makespan(jobs, cluster["cores"], cluster["jobs"])
    bound = schedule.lower_bound(jobs, cluster["cores"])
    table = (
        priced.assign(allocations=[schedule.allocations(h, limit, stop) for h in priced["wall_hours"]])
        .groupby(["algo", "threads"], sort=False)
        .agg(
            runs=("run", "size"),
            allocations=("allocations", lambda a: f"{a.min()}" if a.min() == a.max() else f"{a.min()}-{a.max()}"),
            longest=("wall_hours", "max"),
            core_hours=("core_hours", "sum"),
        )
        .reset_index()
    )
    table["longest"] = table["longest"].round(1)
    table["core_hours"] = table["core_hours"].round(0).astype("int64")
    table = table.rename(columns={"allocations": "allocations per run", "longest": "longest run (h)", "core_hours": "core-hours"})
    lines = [
        "## When it ends",
        "",
        f"On {cluster['cores']} cores and {cluster['jobs']} jobs at once (cluster.cores, cluster.jobs), allocations of at most "
        f"{limit} minutes (cluster.max_runtime), each stopping {stop:g} minutes before its end (cluster.stop_before):",
        "",
        table.to_markdown(index=False),
        "",
        f"Makespan: {ends:,.1f} hours ({ends / 24:,.1f} days); no schedule ends before {bound:,.1f} hours "
        f"(max(core-hours / cores, the longest run)). Model (drlbench.plan.schedule): each run takes the estimate, not the "
        f"padded request, plus {schedule.REQUEUE_SECONDS} s per requeue; no queue wait; the longest start first, and "
        "whenever a job ends every waiting job that fits starts.",
    ]
    counts = {algo: sorted({threads for (_, a, _, threads) in throughput.index if a == algo}) for algo in priced["algo"].unique()}
    if all(len(options) <= 1 for options in counts.values()):
        return lines
    rows = throughput.to_dict("index")
    walls = {
        algo: {
            threads: [wall_at(cost, rows, threads) for cost in priced[priced["algo"] == algo].to_dict("records")]
            for threads in sorted(set(options) | set(priced.loc[priced["algo"] == algo, "threads"]))
        }
        for algo, options in counts.items()
    }
    start = {algo: int(priced.loc[priced["algo"] == algo, "threads"].iloc[0]) for algo in walls}
    best, best_end = schedule.best_threads(walls, start, cluster["cores"], cluster["jobs"], limit, stop)
    best_core_hours = sum(hours * best[algo] for algo in walls for hours in walls[algo][best[algo]])
    changed = ", ".join(f"{algo} {threads}" for algo, threads in best.items() if threads != start[algo])
    measured = "; ".join(f"{algo} {', '.join(map(str, options))}" for algo, options in counts.items())
    lines += ["", "## Threads that end it sooner", ""]
    if not changed:
        return [*lines, f"Of the thread counts measured ({measured}), none ends this plan sooner than the threads configured."]
    return [
        *lines,
        f"Of the thread counts measured ({measured}), these end it soonest: {changed} (an algorithm entry's "
        f"`threads`; a new count makes new runs). Makespan {best_end:,.1f} hours against "
        f"{ends:,.1f}; core-hours {best_core_hours:,.0f} against {priced['core_hours'].sum():,.0f} "
        f"({best_core_hours / priced['core_hours'].sum() - 1:+.1%}).",
    ]


def wall_at(cost: Mapping[str, Any], rows: Mapping[tuple, Mapping[str, Any]], threads: int) -> float:
    """A priced run's wall-clock hours had it `threads` torch threads (products.rates_of's prices)."""
    rates, _ = rates_of(rows, cost["environment"], cost["algo"], cost["net"], threads)
    return hours_of(cost["train_steps"], cost["eval_steps"], rates)
