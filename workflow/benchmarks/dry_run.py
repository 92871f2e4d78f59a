"""How long `snakemake -n` takes on a configuration (default: the thesis, config/thesis.yaml), with
no results on disk and with a share of the runs finished, beside a bare Snakefile with the same
number of train jobs and outputs (Snakemake's own cost per job). Prints the median of a few
repeats and the ratio to the bare Snakefile.

    python workflow/benchmarks/dry_run.py [--configfile config.yaml config/thesis.yaml] [--finished 0.5] [--repeats 3]

The finished runs are made by writing every file of a run (empty files and directories) and a
manifest recording them, with no Snakemake metadata: the dry run then checks and compares them as
it would real ones.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from drlbench.plan import runs
from drlbench.plan.config import ROOT, load_config
from drlbench.plan.studies import plan_of

BARE = """
KEYS = {keys!r}
rule all:
    input: "report.txt", [path.format(run=key) for key in KEYS for path in {outputs!r}.values()]
rule aggregate:
    input: expand({manifest!r}, run=KEYS)
    output: "report.txt"
    shell: "touch {{output}}"
rule train:
    output: **{outputs!r}
    log: "logs/{{run}}.log"
    shell: "touch {{output}}"
"""


def bare_snakefile(directory: Path, keys: list[str]) -> Path:
    """A Snakefile with the pipeline's train jobs and their declared output (the manifest) and
    nothing else."""
    outputs = {"manifest": runs.run_outputs("{run}")["manifest"]}
    path = directory / "Snakefile"
    path.write_text(BARE.format(keys=keys, outputs=outputs, manifest=outputs["manifest"]))
    return path


def dry_run(workdir: Path, configfiles: list[Path], snakefile: Path = ROOT / "Snakefile") -> tuple[float, str]:
    command = [sys.executable, "-m", "snakemake", "-s", str(snakefile), "--directory", str(workdir), "-n", "--quiet", "rules"]
    if configfiles:
        command += ["--configfile", *map(str, configfiles)]
    start = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if result.returncode:
        raise SystemExit(result.stdout[-3000:] + result.stderr[-3000:])
    train = next((line.split()[1] for line in result.stdout.splitlines() if line.startswith("train ")), "0")
    return seconds, train


def fake_finished(workdir: Path, keys: list[str]) -> None:
    for key in keys:
        paths = {name: workdir / path for name, path in runs.run_outputs(key).items()}
        for name, target in paths.items():
            if name in ("snapshots", "final"):
                target.mkdir(parents=True, exist_ok=True)
                (target / ("0000000000.pt" if name == "snapshots" else "model.zip")).touch()
            elif name != "manifest":
                target.parent.mkdir(parents=True, exist_ok=True)
                target.touch()
        paths["manifest"].write_text(json.dumps({"key": key, "files": runs.file_sizes(paths)}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", nargs="+", type=Path, default=[ROOT / "config.yaml", ROOT / "config" / "thesis.yaml"])
    parser.add_argument("--finished", type=float, default=0.5, help="share of the runs to mark finished")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    plan = plan_of(load_config(*args.configfile))
    keys = list(plan.specs)
    print(f"{len(keys)} distinct runs in {', '.join(p.name for p in args.configfile)}")
    print(f"{'snakefile':10s} {'results on disk':20s} {'train jobs':>10s} {'median s':>9s} {'x bare':>7s} {'all s':>16s}")
    with tempfile.TemporaryDirectory() as directory:
        workdir, bare = Path(directory) / "pipeline", Path(directory) / "bare"
        bare.mkdir()
        snakefile = bare_snakefile(bare, keys)
        for label, finished in (("none", []), (f"{args.finished:.0%} of the runs", keys[: int(len(keys) * args.finished)])):
            fake_finished(workdir, finished)
            fake_finished(bare, finished)
            medians = {}
            for name, where, configs, file in (("bare", bare, [], snakefile), ("pipeline", workdir, args.configfile, ROOT / "Snakefile")):
                times, train = [], ""
                for _ in range(args.repeats):
                    seconds, train = dry_run(where, configs, file)
                    times.append(seconds)
                medians[name] = statistics.median(times)
                print(
                    f"{name:10s} {label:20s} {train:>10s} {medians[name]:9.1f} {medians[name] / medians['bare']:7.2f} "
                    f"{' '.join(f'{t:.1f}' for t in times):>16s}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
