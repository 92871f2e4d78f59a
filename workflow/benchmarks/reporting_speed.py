"""Aggregation, statistics, figures and report at a configuration's full size, against the floor:
on a synthetic result set (synthetic.py) of every run of the configuration (by default the
thesis's), `snakemake report --config partial=True` (the train rule is not even defined) beside
reading every run's tables once (pandas file by file, and DuckDB in one pass), drawing one
study-sized figure with matplotlib alone, and drawing every study, bias and cost figure's shape
(its panels, lines and epochs) with matplotlib alone: the figures' floor. Prints the wall times,
each job's wall time and peak resident memory of its process tree (Snakemake's `benchmark:`
files), and their ratios.

    python workflow/benchmarks/reporting_speed.py [DIRECTORY] [--configfile config/thesis.yaml] [--cores 2]

Without DIRECTORY the result set is written to a temporary one first (the thesis: 24.5 million
episode rows, 1.3 GB, about 2 minutes); with it, an existing one is used as it is."""

from __future__ import annotations

import argparse
import csv
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from benchmarks.synthetic import fabricate
from drlbench.plan.config import METRICS, ROOT


def evaluation_files(directory: Path) -> list[Path]:
    return sorted(manifest.with_name("evaluation.parquet") for manifest in directory.glob("results/runs/**/manifest.json"))


def read_once(directory: Path) -> tuple[float, int]:
    """Seconds to read every run's evaluation and training table with pandas, file by file, and
    the episode rows."""
    started = time.perf_counter()
    rows = 0
    for evaluation in evaluation_files(directory):
        rows += len(pd.read_parquet(evaluation))
        pd.read_parquet(evaluation.with_name("training.parquet"))
    return time.perf_counter() - started, rows


def read_once_duckdb(directory: Path, threads: int) -> float:
    """Seconds for DuckDB to read every run's metrics once (one pass summing each column)."""
    import duckdb

    files = [str(path) for path in evaluation_files(directory)]
    started = time.perf_counter()
    sums = ", ".join(f'sum(CAST("{metric}" AS DOUBLE))' for metric in METRICS)
    duckdb.connect(config={"threads": threads}).execute(f"SELECT count(*), {sums} FROM read_parquet($files)", {"files": files}).fetchall()
    return time.perf_counter() - started


def figure_floor(panels: int = 15, lines: int = 7, points: int = 61, *, rows: int = 3, runs: bool = False) -> float:
    """Seconds for matplotlib alone to draw and save one figure of `rows` rows and `panels`
    panels, a line and a 95% band per line in each (and with runs, two dotted lines per line: the
    band of the runs), titles, axis labels and a legend, with a fixed layout."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    columns = max(panels // rows, 1)
    started = time.perf_counter()
    fig, axes = plt.subplots(rows, columns, figsize=(4.6 * columns + 1.6, 3.4 * rows + 0.9), squeeze=False, dpi=110)
    x = np.arange(points)
    for ax in axes.flat:
        for line in range(lines):
            y = np.cumsum(np.random.default_rng(line).normal(size=points))
            ax.plot(x, y, label=str(line))
            ax.fill_between(x, y - 1, y + 1, alpha=0.2)
            if runs:
                ax.plot(x, y - 2, ":", linewidth=1)
                ax.plot(x, y + 2, ":", linewidth=1)
        ax.set_title("title")
        ax.set_xlabel("epoch")
        ax.set_ylabel("value")
    fig.subplots_adjust(left=0.08, right=0.85, bottom=0.12, top=0.88, wspace=0.25, hspace=0.4)
    fig.legend(loc="center right")
    with tempfile.TemporaryDirectory() as tmp:
        fig.savefig(Path(tmp) / "floor.png", dpi=110)
    plt.close(fig)
    return time.perf_counter() - started


def figures_floor(configfiles: list[Path]) -> tuple[float, int]:
    """Seconds for matplotlib alone to draw every study figure, bias and cost figure of the
    configuration (figure_floor of each one's shape: its rows, libraries, lines and epochs; each
    distinct shape drawn once, the median of 3), in one process, and how many figures."""
    import statistics

    from drlbench.plan.config import load_config
    from drlbench.plan.products import figures_of
    from drlbench.plan.studies import study_steps

    config = load_config(*configfiles)
    shapes: dict[tuple[int, int, int, int, bool], int] = {}
    for study, spec in config["studies"].items():
        epoch_steps, total = study_steps(config, study)
        points = total // epoch_steps + 1
        variants = len(spec["variants"])
        libraries = {task: sum(1 for env in spec["environments"] if env.split("/")[1] == task) for task in {e.split("/")[1] for e in spec["environments"]}}
        for figure in figures_of(config, study):
            shape = (len(figure.metrics), libraries[figure.task], len(figure.algorithms) * variants, points, True)
            shapes[shape] = shapes.get(shape, 0) + 1
        for task, count in libraries.items():  # per task: the cost figure (2 rows) and the bias figure
            lines = len(spec["algorithms"]) * variants
            for rows in (2, 1):
                shape = (rows, count, lines, points, False)
                shapes[shape] = shapes.get(shape, 0) + 1
    seconds = 0.0
    for (rows, columns, lines, points, runs), count in shapes.items():
        one = statistics.median(figure_floor(rows * columns, lines, points, rows=rows, runs=runs) for _ in range(3))
        seconds += count * one
    return seconds, sum(shapes.values())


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


def job_benchmarks(directory: Path) -> list[dict[str, float | str]]:
    """Each downstream job's wall seconds and peak memory of its process tree (MB), from the
    `benchmark:` files Snakemake wrote (results/partial/benchmarks/): max_pss, the proportional
    set size summed over the tree (max_rss would count the tables a forked child shares with its
    parent once per child)."""
    jobs = []
    for path in sorted((directory / "results" / "partial" / "benchmarks").rglob("*.tsv")):
        with path.open() as handle:
            row = next(csv.DictReader(handle, delimiter="\t"))
        jobs.append(
            {
                "job": path.relative_to(directory / "results" / "partial" / "benchmarks").with_suffix("").as_posix(),
                "s": float(row["s"]),
                "max_pss_mb": float(row["max_pss"]),
                "max_rss_mb": float(row["max_rss"]),
            }
        )
    return jobs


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
        duck_s = read_once_duckdb(directory, args.cores)
        figure_s = figure_floor()
        figures_s, drawn = figures_floor([ROOT / "config.yaml", args.configfile])
        pipeline_s = downstream(directory, args.configfile, args.cores)
        jobs = job_benchmarks(directory)
    print(f"{rows:,} episode rows")
    print(f"{'what':<60} {'wall s':>8} {'x DuckDB':>9}")
    print(f"{'read every run table once (pandas, file by file)':<60} {read_s:8.1f} {read_s / duck_s:9.2f}")
    print(f"{'read every run metric once (DuckDB, one pass)':<60} {duck_s:8.1f} {1.0:9.2f}")
    print(f"{'one study-sized figure, matplotlib alone':<60} {figure_s:8.2f}")
    print(f"{f'the {drawn} study, bias and cost figures, matplotlib alone, one process':<60} {figures_s:8.1f}")
    print(f"{f'aggregate + statistics + figures + report (--cores {args.cores})':<60} {pipeline_s:8.1f} {pipeline_s / duck_s:9.2f}")
    for job in jobs:
        print(f"  {job['job']:<58} {job['s']:8.1f}  {job['max_pss_mb']:7.0f} MB (PSS; RSS summed {job['max_rss_mb']:.0f} MB)")


if __name__ == "__main__":
    main()
