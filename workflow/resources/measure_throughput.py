"""Measure what the planner needs, per algorithm, network size, environment and torch thread
count: training steps per second, evaluation steps per second, and the bytes of a snapshot and of
a final model. Thesis hyperparameters (scaling off). Writes the table the planner reads.

    python workflow/resources/measure_throughput.py [--configfile OVERLAY ...] [--environments gym/hopper ...]
        [--algorithms sac mine ddpg:small ...] [--threads 1 2] [--out CSV] [--off-policy-steps 1024]

The configuration is config.yaml and config/thesis.yaml merged with the overlays, so that an
algorithm or task of your own is measured from its overlay entry, without editing code. Rows are
merged into `--out`, by default results/resources/throughput.csv (measured here: the planner
reads it after the shipped table, and its rows replace the shipped ones); the shipped table,
workflow/resources/throughput.csv, is re-measured with `--out workflow/resources/throughput.csv`.

Each thread count is measured right after the others, on a model built alike, so that
their ratio is this machine's, side by side. On a cluster's node, `--threads 1 2 4 8` (with
`--out` a copy of the table) measures what more cores per job buy there.

Off-policy algorithms are timed after their learning starts (learning_starts is lowered to one
batch so that the measurement takes seconds, not hours; the replay buffer is then small, which
does not change the cost of a gradient step). On-policy algorithms are timed over whole updates.
Evaluation is timed over 4096 steps of the untrained policy on 16 environments side by side,
counting every simulated step (cut episodes included). Rows are merged into the existing table,
so one environment or algorithm can be measured again alone.
"""

from __future__ import annotations

import argparse
import datetime
import tempfile
import time
from pathlib import Path

import pandas as pd
import torch

from drlbench.jobs import snapshots
from drlbench.jobs.measure import cpu_name, train_rate
from drlbench.plan.config import ROOT, load_config
from drlbench.plan.products import MEASURED_HERE, net_of
from drlbench.plan.studies import Label, identity_of
from drlbench.protocol.evaluation import Evaluator
from drlbench.protocol.policies import ObservationNormalizer, greedy_policy


class CountingEnv:
    """Counts the simulator steps an evaluation really takes (cut episodes included)."""

    def __init__(self, env):
        self.env, self.steps = env, 0

    def reset(self, **kwargs):
        return self.env.reset(**kwargs)

    def step(self, action):
        self.steps += 1
        return self.env.step(action)

    def close(self):
        self.env.close()


#: (algorithm, variant) pairs measured: the thesis's rows, the network study's SmallNet and the contenders.
MEASURED = (
    [(a, "default") for a in ("a2c", "trpo", "ppo1", "ppo2", "ddpg", "td3", "sac")]
    + [(a, "small") for a in ("ddpg", "td3", "sac")]
    + [(a, "default") for a in ("tqc", "crossq")]
)
EVAL_STEPS = 4096


def eval_rate(identity, model) -> float:
    evaluator = Evaluator(identity | {"evaluation": identity["evaluation"] | {"eval_steps": EVAL_STEPS}}, eval_envs=16)
    evaluator.envs = [CountingEnv(env) for env in evaluator.envs]
    state = snapshots.snapshot_state(model)
    policy = greedy_policy(model, ObservationNormalizer.from_state(state["observation_normalization"]), identity)
    start = time.perf_counter()
    evaluator(0, policy)
    seconds = time.perf_counter() - start
    steps = sum(env.steps for env in evaluator.envs)
    evaluator.close()
    return steps / seconds


def sizes(model, directory: Path) -> tuple[int, int]:
    snapshot = snapshots.save_snapshot(snapshots.snapshot_state(model), directory / "snapshot.pt")
    model.save(directory / "model.zip")
    return snapshot, (directory / "model.zip").stat().st_size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", nargs="*", default=[], type=Path, help="overlays merged over config.yaml and config/thesis.yaml")
    parser.add_argument("--environments", nargs="*")
    parser.add_argument("--algorithms", nargs="*", help="configured algorithms, each as NAME or NAME:VARIANT (default: the shipped table's, MEASURED)")
    parser.add_argument("--out", type=Path, default=MEASURED_HERE / "throughput.csv")
    parser.add_argument("--off-policy-steps", type=int, default=1024, help="off-policy steps timed after the first update (fewer for the slowest)")
    parser.add_argument("--threads", type=int, nargs="+", default=[1], help="torch thread counts, each measured in turn")
    args = parser.parse_args()
    config = load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml", *args.configfile)
    environments = args.environments or list(config["environments"])
    measured = [tuple(f"{name}:default".split(":")[:2]) for name in args.algorithms] if args.algorithms else MEASURED
    unknown = [f"{algo}:{variant}" for algo, variant in measured if algo not in config["algorithms"] or variant not in config["variants"]]
    unknown += [name for name in environments if name not in config["environments"]]
    if unknown:
        parser.error(f"not configured (add an overlay with --configfile): {', '.join(unknown)}")
    table = pd.read_csv(args.out) if args.out.exists() else pd.DataFrame()
    for environment in environments:
        library, task = environment.split("/")
        for algo, variant in measured:
            identity = identity_of(config, Label("general", library, task, algo, variant, 0))
            for threads in args.threads:
                torch.set_num_threads(threads)
                train, model = train_rate(identity, args.off_policy_steps)
                evaluate = eval_rate(identity, model)
                with tempfile.TemporaryDirectory() as directory:
                    snapshot, final = sizes(model, Path(directory))
                row = {
                    "environment": environment,
                    "algo": algo,
                    "net": net_of(identity["algorithm"]),
                    "threads": threads,
                    "train_steps_per_s": round(train, 1),
                    "eval_steps_per_s": round(evaluate, 1),
                    "snapshot_bytes": snapshot,
                    "final_bytes": final,
                    "cpu": cpu_name(),
                    "date": datetime.date.today().isoformat(),
                }
                print(row, flush=True)
                if len(table):
                    same = (table["environment"] == environment) & (table["algo"] == algo) & (table["net"] == row["net"]) & (table["threads"] == threads)
                    table = table[~same]
                table = pd.concat([table, pd.DataFrame([row])], ignore_index=True)
                args.out.parent.mkdir(parents=True, exist_ok=True)
                table.sort_values(["environment", "algo", "net", "threads"]).to_csv(args.out, index=False)


if __name__ == "__main__":
    main()
