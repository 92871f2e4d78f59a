"""Run directories no study reads: `python workflow/runs.py stale [--configfile config/thesis.yaml] [--remove]`.

`stale` lists the run directories under results/runs/ whose key is in no configured study's plan
(config.yaml merged with the --configfile overlays, as snakemake --configfile does; every study,
whatever select_studies says, that can run under that configuration): runs left behind by a change of the configuration, of a run's
identity, or of the protocol version (drlbench.plan.runs.PROTOCOL_VERSION), which changes every
key. Their TensorBoard event files and logs (results/tensorboard/<key>/,
results/logs/allocations/<key>/) count with them, and so do those of a stale run that never
finished. `--remove` deletes them, and nothing else: only directories three levels under those
folders (<environment>/<Class>-<digest>/<seed>) that are not planned runs, then the folders they
leave empty. A plain Python entry point that reads files only, like workflow/status.py."""

from __future__ import annotations

import argparse
import shutil
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from drlbench.plan import runs  # noqa: E402
from drlbench.plan.config import check_config, load_config, study_step_errors  # noqa: E402
from drlbench.plan.studies import plan_of  # noqa: E402


def planned_keys(configfiles: Sequence[str | Path]) -> set[str]:
    """The run keys every configured study reads that can run under this configuration: the
    selected ones, checked as Snakemake checks them, and every other study whose epochs end on
    its algorithms' update boundaries (a selection runs some studies, the others still read their
    runs; a preset such as config/learn.yaml changes the protocol under studies it does not run,
    which cannot run under it and read no run of it)."""
    return set(plan_of(readable_config(configfiles)[0]).specs)


def readable_config(configfiles: Sequence[str | Path]) -> tuple[dict, list[str]]:
    """(the merged configuration with the studies planned_keys reads, the names of those left out)."""
    config = load_config(ROOT / "config.yaml", *configfiles)
    check_config(config)
    config.pop("select_studies", None)
    left_out = [name for name in config["studies"] if study_step_errors(config, name)]
    config["studies"] = {name: study for name, study in config["studies"].items() if name not in left_out}
    return config, left_out


#: Where a run has a directory of its own, its key below: its results, its event files, its processes' logs.
RUN_FOLDERS = (runs.RUNS_DIR, runs.TENSORBOARD_DIR, runs.ALLOCATION_LOGS_DIR)


def run_directories(directory: str | Path = ".", folder: str = runs.RUNS_DIR) -> list[str]:
    """The keys of the run directories under `directory`/`folder`/: every folder three levels
    down (a symbolic link there counts as one)."""
    base = Path(directory) / folder
    if not base.is_dir():
        return []
    found = []
    for environment in sorted(base.iterdir()):
        if not environment.is_dir():
            continue
        for configuration in sorted(environment.iterdir()):
            if not configuration.is_dir():
                continue
            found += [f"{environment.name}/{configuration.name}/{seed.name}" for seed in sorted(configuration.iterdir()) if seed.is_dir()]
    return found


def stale_runs(planned: Iterable[str], directory: str | Path = ".") -> list[str]:
    """The keys with a directory under any of RUN_FOLDERS that no planned run has, sorted."""
    planned = set(planned)
    return sorted({key for folder in RUN_FOLDERS for key in run_directories(directory, folder) if key not in planned})


def existing_runs(directory: str | Path = ".") -> dict[str, set[str]]:
    """{folder of RUN_FOLDERS: the keys of its run directories}."""
    return {folder: set(run_directories(directory, folder)) for folder in RUN_FOLDERS}


def stale_paths(key: str, directory: str | Path = ".", existing: dict[str, set[str]] | None = None) -> list[Path]:
    """A key's run directories under RUN_FOLDERS (three levels down: run_directories; `existing`:
    existing_runs, read once for many keys)."""
    existing = existing_runs(directory) if existing is None else existing
    return [Path(directory) / folder / key for folder in RUN_FOLDERS if key in existing[folder]]


def size(path: Path) -> int:
    if path.is_symlink():
        return 0
    return sum(entry.stat().st_size for entry in path.rglob("*") if entry.is_file() and not entry.is_symlink())


def remove(keys: Iterable[str], planned: Iterable[str], directory: str | Path = ".") -> list[Path]:
    """Delete the directories of `keys` under RUN_FOLDERS (a symbolic link is unlinked, never
    followed), then the folders above them that this leaves empty; return what was removed.
    Refuses a planned run, and any key that has no such directory."""
    planned, existing = set(planned), existing_runs(directory)
    removed = []
    for key in keys:
        if key in planned:
            raise ValueError(f"{key} is a planned run: not removed")
        paths = stale_paths(key, directory, existing)
        if not paths:
            raise ValueError(f"{key} is not a run directory under {', '.join(f'{Path(directory) / folder}/' for folder in RUN_FOLDERS)}: not removed")
        for path in paths:
            if path.is_symlink():
                path.unlink()
            else:
                shutil.rmtree(path)
            removed.append(path)
            for parent in (path.parent, path.parent.parent):
                if parent.is_dir() and not parent.is_symlink() and not any(parent.iterdir()):
                    parent.rmdir()
    return removed


def megabytes(n: int) -> str:
    return f"{n / 1e6:.1f} MB"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    stale = commands.add_parser("stale", help="list (and with --remove delete) the run directories no configured study reads")
    stale.add_argument("--configfile", nargs="*", default=[], help="merged over config.yaml, as snakemake --configfile does")
    stale.add_argument("--directory", default=".", help="the directory holding results/ (snakemake --directory)")
    stale.add_argument("--remove", action="store_true", help="delete them (never a planned run) and print what was removed")
    args = parser.parse_args(argv)
    config, left_out = readable_config(args.configfile)
    planned = set(plan_of(config).specs)
    keys = stale_runs(planned, args.directory)
    base = Path(args.directory) / runs.RUNS_DIR
    sources = ", ".join(["config.yaml", *args.configfile])
    if left_out:
        print(f"Not read: {', '.join(left_out)}, whose epochs do not end on their algorithms' updates under {sources}, so they cannot run under it.")
    if not keys:
        print(f"No stale runs under {base}/: every run directory there is read by a study of {sources} ({len(planned)} planned runs).")
        return 0
    existing = existing_runs(args.directory)
    sizes = {key: sum(size(path) for path in stale_paths(key, args.directory, existing)) for key in keys}
    if not args.remove:
        print(f"{len(keys)} runs with directories under {base.parent}/ that no study of {sources} reads ({megabytes(sum(sizes.values()))}):")
        for key in keys:
            print(f"  {'  '.join(str(path) for path in stale_paths(key, args.directory, existing))}  ({megabytes(sizes[key])})")
        print("Remove them with --remove (the planned runs are never touched).")
        return 0
    for path in remove(keys, planned, args.directory):
        print(f"removed {path}")
    print(f"Removed {len(keys)} stale run directories ({megabytes(sum(sizes.values()))}); {len(planned)} planned runs kept.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
