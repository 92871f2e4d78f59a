"""How long `snakemake -n` takes on a configuration (default: the thesis's three studies), with
no results on disk and with a share of the runs finished. Prints the median of a few repeats.

    python workflow/benchmarks/dry_run.py [--configfile config.yaml config/thesis.yaml] [--finished 0.5] [--repeats 3]

The finished runs are made by writing every output of a run (empty files and directories) with
no Snakemake metadata: the dry run then stats and compares them as it would real ones.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "workflow"))

from drlbench import runs  # noqa: E402
from drlbench.config import load_config  # noqa: E402
from drlbench.studies import plan_of  # noqa: E402


def dry_run(workdir: Path, configfiles: list[Path]) -> tuple[float, str]:
    command = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
               "-n", "--quiet", "rules", "--configfile", *map(str, configfiles)]
    start = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if result.returncode:
        raise SystemExit(result.stdout[-3000:] + result.stderr[-3000:])
    train = next((line.split()[1] for line in result.stdout.splitlines() if line.startswith("train ")), "0")
    return seconds, train


def fake_finished(workdir: Path, keys: list[str]) -> None:
    for key in keys:
        for name, path in runs.run_outputs(key).items():
            target = workdir / path
            if name in ("snapshots", "final"):
                target.mkdir(parents=True, exist_ok=True)
            else:
                target.parent.mkdir(parents=True, exist_ok=True)
                target.touch()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", nargs="+", type=Path, default=[ROOT / "config.yaml", ROOT / "config" / "thesis.yaml"])
    parser.add_argument("--finished", type=float, default=0.5, help="share of the runs to mark finished")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    plan = plan_of(load_config(*args.configfile))
    keys = list(plan.specs)
    print(f"{len(keys)} distinct runs in {', '.join(p.name for p in args.configfile)}")
    print(f"{'results on disk':32s} {'train jobs':>10s} {'median s':>9s} {'all s':>20s}")
    with tempfile.TemporaryDirectory() as directory:
        workdir = Path(directory)
        for label, finished in (("none", []), (f"{args.finished:.0%} of the runs", keys[: int(len(keys) * args.finished)])):
            fake_finished(workdir, finished)
            times, train = [], ""
            for _ in range(args.repeats):
                seconds, train = dry_run(workdir, args.configfile)
                times.append(seconds)
            print(f"{label:32s} {train:>10s} {statistics.median(times):9.1f} {' '.join(f'{t:.1f}' for t in times):>20s}")


if __name__ == "__main__":
    main()
