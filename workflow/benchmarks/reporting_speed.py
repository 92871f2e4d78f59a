"""Aggregation, statistics, figures and report at a configuration's full size, against reading
the same Parquet files once: on a synthetic result set (synthetic.py) of every run of the
configuration (by default the thesis's), `snakemake report --config partial=True` (the train rule
is not even defined) beside one process that reads every run's evaluation and training tables.
Prints both wall times, their ratio and the largest resident memory of any job.

    python workflow/benchmarks/reporting_speed.py [DIRECTORY] [--configfile config/thesis.yaml] [--cores 2]

Without DIRECTORY the result set is written to a temporary one first (the thesis: about 31
million episode rows, 1.7 GB, several minutes); with it, an existing one is used as it is."""

from __future__ import annotations

import argparse
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

import pandas as pd
from synthetic import fabricate


def read_once(directory: Path) -> tuple[float, int]:
    """Seconds to read every run's evaluation and training table, and the episode rows."""
    started = time.perf_counter()
    rows = 0
    for manifest in sorted(directory.glob("results/runs/**/manifest.json")):
        rows += len(pd.read_parquet(manifest.with_name("evaluation.parquet")))
        pd.read_parquet(manifest.with_name("training.parquet"))
    return time.perf_counter() - started, rows


def downstream(directory: Path, configfile: Path, cores: int) -> float:
    """Seconds for everything after training, from nothing downstream on disk."""
    shutil.rmtree(directory / "results" / "partial", ignore_errors=True)
    command = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(ROOT / "Snakefile"),
        "--directory",
        str(directory),
        "--cores",
        str(cores),
        "--config",
        "partial=True",
        "--configfile",
        str(ROOT / "config.yaml"),
        str(configfile),
        "--",
        "report",
    ]
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directory", type=Path, nargs="?")
    parser.add_argument("--configfile", type=Path, default=ROOT / "config" / "thesis.yaml")
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        directory = args.directory or Path(tmp)
        if args.directory is None:
            fabricate(directory, [ROOT / "config.yaml", args.configfile], 1.0)
        read_s, rows = read_once(directory)
        pipeline_s = downstream(directory, args.configfile, args.cores)
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"{rows:,} episode rows")
    print(f"{'what':<52} {'wall s':>8} {'x read':>7}")
    print(f"{'read every run table once (one process)':<52} {read_s:8.1f} {1.0:7.2f}")
    print(f"{f'aggregate + statistics + figures + report (--cores {args.cores})':<52} {pipeline_s:8.1f} {pipeline_s / read_s:7.2f}")
    print(f"largest resident memory of one job: {peak_mb:.0f} MB")


if __name__ == "__main__":
    main()
