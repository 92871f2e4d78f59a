"""Measure every configured environment's observation and action sizes: the table the cluster
memory requests are computed from (drlbench.resources), so that Snakemake never builds an
environment to plan. Writes workflow/resources/spaces.csv.

    python workflow/benchmarks/spaces.py [--out workflow/resources/spaces.csv]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "workflow"))

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from drlbench.config import load_config  # noqa: E402
from drlbench.envs import make_env  # noqa: E402
from drlbench.resources import SPACES  # noqa: E402


def space_row(name, entry) -> dict:
    env = make_env(entry)
    row = {
        "environment": name, "id": entry["id"],
        "obs_dim": int(np.prod(env.observation_space.shape)), "obs_itemsize": env.observation_space.dtype.itemsize,
        "act_dim": int(np.prod(env.action_space.shape)),
    }
    env.close()
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=SPACES)
    args = parser.parse_args()
    config = load_config(ROOT / "config.yaml")
    table = pd.DataFrame([space_row(name, entry) for name, entry in config["environments"].items()])
    table.to_csv(args.out, index=False)
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
