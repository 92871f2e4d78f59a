"""Measure every configured environment's observation and action sizes, and the resident memory
it takes: the table the cluster memory requests are computed from (drlbench.resources), so that
Snakemake never builds an environment to plan. Writes workflow/resources/spaces.csv.

    python workflow/benchmarks/spaces.py [--out workflow/resources/spaces.csv]

Memory, per environment in a fresh process with torch and Stable-Baselines3 imported (as in a job):
env_mb, what each further environment adds (the mean over 8), and import_mb, what the first one
adds beyond that (its library's imports and scene files, paid once per job). A job builds one
training environment per `n_envs` and `protocol.eval_envs` evaluation environments.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

import numpy as np
import pandas as pd

from drlbench.plan.config import load_config
from drlbench.plan.resources import SPACES
from drlbench.protocol.envs import make_env

FURTHER = 8


def space_row(name, entry) -> dict:
    env = make_env(entry)
    row = {
        "environment": name,
        "id": entry["id"],
        "obs_dim": int(np.prod(env.observation_space.shape)),
        "obs_itemsize": env.observation_space.dtype.itemsize,
        "act_dim": int(np.prod(env.action_space.shape)),
    }
    env.close()
    return row


def resident_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise OSError("no VmRSS in /proc/self/status (Linux only)")


def memory_row(name: str) -> dict:
    """In this (fresh) process: the environment's import_mb and env_mb, rounded up to 0.1 MB."""
    import gc

    import stable_baselines3  # noqa: F401 (a job's imports before its environments)
    import torch  # noqa: F401

    entry = load_config(ROOT / "config.yaml")["environments"][name]
    before = resident_mb()
    envs = [make_env(entry)]
    first = resident_mb() - before
    envs += [make_env(entry) for _ in range(FURTHER)]
    gc.collect()
    each = (resident_mb() - before - first) / FURTHER
    return {"import_mb": float(np.ceil(max(first - each, 0) * 10) / 10), "env_mb": float(np.ceil(each * 10) / 10)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=SPACES)
    parser.add_argument("--memory", help=argparse.SUPPRESS)  # measure one environment's memory, in this process
    args = parser.parse_args()
    if args.memory:
        print(json.dumps(memory_row(args.memory)))
        return
    config = load_config(ROOT / "config.yaml")
    rows = []
    for name, entry in config["environments"].items():
        measured = subprocess.run([sys.executable, __file__, "--memory", name], check=True, capture_output=True, text=True)
        rows.append(space_row(name, entry) | json.loads(measured.stdout.splitlines()[-1]))
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
