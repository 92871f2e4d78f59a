"""Measure every configured environment's observation and action sizes, and the resident memory
it takes: the table the cluster memory requests are computed from (drlbench.plan.resources), so
that Snakemake never builds an environment to plan.

    python workflow/resources/measure_spaces.py [--configfile OVERLAY ...] [--environments gym/swimmer ...] [--out CSV]

The configuration is config.yaml merged with the overlays, as `snakemake --configfile` merges
them. Rows are merged into `--out`, by default results/resources/spaces.csv (a task of your own,
measured here: the planner reads it after the shipped table); the shipped table,
workflow/resources/spaces.csv, is re-measured with `--out workflow/resources/spaces.csv`.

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

import numpy as np
import pandas as pd

from drlbench.jobs.measure import resident_mb
from drlbench.plan.config import ROOT, load_config
from drlbench.plan.products import MEASURED_HERE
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


def memory_row(entry: dict) -> dict:
    """In this (fresh) process: the environment's import_mb and env_mb, rounded up to 0.1 MB."""
    import gc

    import stable_baselines3  # noqa: F401 (a job's imports before its environments)
    import torch  # noqa: F401

    before = resident_mb()
    envs = [make_env(entry)]
    first = resident_mb() - before
    envs += [make_env(entry) for _ in range(FURTHER)]
    gc.collect()
    each = (resident_mb() - before - first) / FURTHER
    return {"import_mb": float(np.ceil(max(first - each, 0) * 10) / 10), "env_mb": float(np.ceil(each * 10) / 10)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--configfile", nargs="*", default=[], type=Path, help="overlays merged over config.yaml, as snakemake --configfile does")
    parser.add_argument("--environments", nargs="*", help="the environments to measure (default: every configured one)")
    parser.add_argument("--out", type=Path, default=MEASURED_HERE / "spaces.csv")
    parser.add_argument("--memory", help=argparse.SUPPRESS)  # measure one environment's memory (its entry, JSON), in this process
    args = parser.parse_args()
    if args.memory:
        print(json.dumps(memory_row(json.loads(args.memory))))
        return
    config = load_config(ROOT / "config.yaml", *args.configfile)
    names = args.environments or list(config["environments"])
    unknown = sorted(set(names) - set(config["environments"]))
    if unknown:
        parser.error(f"not configured: {', '.join(unknown)} (configured: {', '.join(config['environments'])})")
    rows = []
    for name in names:
        entry = config["environments"][name]
        measured = subprocess.run([sys.executable, __file__, "--memory", json.dumps(entry)], check=True, capture_output=True, text=True)
        rows.append(space_row(name, entry) | json.loads(measured.stdout.splitlines()[-1]))
    table = pd.DataFrame(rows)
    if args.out.exists():  # the rows of the environments not measured now stay
        kept = pd.read_csv(args.out)
        table = pd.concat([kept[~kept["environment"].isin(table["environment"])], table], ignore_index=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
