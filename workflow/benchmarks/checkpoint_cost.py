"""What a checkpoint costs: the time to write and to restore one, and its size, beside the time
of the epoch it protects (epoch steps over the measured training steps per second of
workflow/resources/throughput.csv). Thesis configuration, one torch thread; the replay buffer
is filled to its 500,000 rows with random data first, as at the end of a thesis run, so that the
measurement takes seconds, not hours.

    python workflow/benchmarks/checkpoint_cost.py [--environment gym/ant] [--algos sac ppo2] [--repeats 3]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from drlbench.jobs import checkpoints
from drlbench.jobs.measure import prefill
from drlbench.plan.config import ROOT, load_config
from drlbench.plan.products import net_of
from drlbench.plan.studies import Label, identity_of
from drlbench.protocol.models import build_model, make_training_env
from drlbench.report.plan_tables import read_throughput


def model_at_a_boundary(identity):
    """A model as a checkpoint finds it: set up for learning, with a full replay buffer."""
    env = make_training_env(identity)
    model = build_model(identity, env)
    model._setup_learn(total_timesteps=1)
    if getattr(model, "replay_buffer", None) is not None:
        prefill(model.replay_buffer, np.random.default_rng(0))
    return model


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--environment", default="gym/ant")
    parser.add_argument("--algos", nargs="+", default=["sac", "ppo2"])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    torch.set_num_threads(1)
    config = load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")
    throughput = read_throughput()
    epoch_steps = config["protocol"]["epoch_steps"]
    library, task = args.environment.split("/")
    print(f"{'algo':6} {'size MB':>8} {'write s':>8} {'restore s':>9} {'epoch s':>8} {'(write+restore)/epoch':>22}  (median of {args.repeats})")
    for algo in args.algos:
        identity = identity_of(config, Label("general", library, task, algo, "default", 0))
        model = model_at_a_boundary(identity)
        writes, restores, size = [], [], 0
        with tempfile.TemporaryDirectory() as tmp:
            directory = Path(tmp)
            for repeat in range(args.repeats):
                start = time.perf_counter()
                path = checkpoints.save(directory, repeat + 1, {"run": "benchmark"}, model, None)
                writes.append(time.perf_counter() - start)
                size = sum(p.stat().st_size for p in path.rglob("*") if p.is_file())
                start = time.perf_counter()
                checkpoints.restore(model, checkpoints.read(path, {"run": "benchmark"}))
                restores.append(time.perf_counter() - start)
            shutil.rmtree(directory, ignore_errors=True)
        rate = throughput.loc[(args.environment, algo, net_of(identity["algorithm"])), "train_steps_per_s"]
        epoch = epoch_steps / rate
        write, restore = statistics.median(writes), statistics.median(restores)
        print(f"{algo:6} {size / 1e6:8.1f} {write:8.2f} {restore:9.2f} {epoch:8.0f} {(write + restore) / epoch:22.4f}", flush=True)


if __name__ == "__main__":
    main()
