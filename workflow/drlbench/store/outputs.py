"""Writing outputs so that nothing half-written is ever taken as complete: every file and
directory is written under a temporary name and renamed into place when finished."""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd


class CorruptOutput(RuntimeError):
    """An output that cannot be read (truncated, corrupt or missing), named with what to do."""


def what_to_delete(path: str | Path) -> str:
    """What to delete so that `snakemake` rebuilds `path`, and what that rebuilds: a run's whole
    directory for any file of a run (the `all` target lists every run's manifest, so that run alone
    is trained again), else the file. (A damaged checkpoint needs nothing: checkpoints.latest
    removes it and the run starts over.)"""
    found = re.match(r"(.*?results/runs/[^/]+/[^/]+/[^/]+)/", Path(path).as_posix())
    if found:
        return f"delete {found.group(1)}/ and rerun snakemake: it trains that run alone again"
    return f"delete {path} and rerun snakemake: it rebuilds that file"


def corrupt_output(path: str | Path, error: Exception) -> CorruptOutput:
    """The error for an output `path` that failed to read with `error` (raised from it, so that the
    reader's own message stays in the traceback)."""
    if isinstance(error, FileNotFoundError):
        return CorruptOutput(f"{path} is missing; {what_to_delete(path)}")
    return CorruptOutput(f"{path} is truncated or corrupt ({type(error).__name__}); {what_to_delete(path)}")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to `path`; rename it to `path` if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it private; give it the usual mode
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


@contextlib.contextmanager
def atomic_directory(path: str | Path) -> Iterator[Path]:
    """Yield a temporary directory next to `path`; it replaces `path` if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp"))
    tmp.chmod(0o777 & ~_umask())
    try:
        yield tmp
        if path.exists():
            shutil.rmtree(path)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)


def write_table(frame: pd.DataFrame, path: str | Path) -> None:
    with atomic_path(path) as tmp:
        frame.to_parquet(tmp, index=False)


def write_text(text: str, path: str | Path) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def with_run_columns(frame: pd.DataFrame, spec: Mapping[str, Any]) -> pd.DataFrame:
    """Prefix a run's table with its key (the study indexes map labels onto it)."""
    frame = frame.copy()
    frame.insert(0, "run", pd.Series([spec["key"]] * len(frame), dtype="string"))
    return frame


def read_table(path: str | Path, columns: list[str] | None = None) -> pd.DataFrame:
    """A Parquet table; CorruptOutput naming the file and what to delete if it cannot be read."""
    try:
        return pd.read_parquet(path, columns=columns)
    except MemoryError:  # the machine's limit, not the file's fault
        raise
    except Exception as error:  # pyarrow raises several types for truncated or corrupt files
        raise corrupt_output(path, error) from error


def unreadable(paths: Sequence[str | Path]) -> list[tuple[str, Exception]]:
    """The Parquet files among `paths` that are missing or whose footer cannot be read (a
    truncated file has none), each with its error: after a reader failed on many files, which
    one it was."""
    import pyarrow.parquet as pq

    broken = []
    for path in paths:
        try:
            pq.read_metadata(path)
        except Exception as error:  # pyarrow raises several types for truncated or corrupt files
            broken.append((str(path), error))
    return broken


def read_tables(paths: list[str | Path], columns: list[str] | None = None) -> pd.DataFrame:
    """Concatenate tables (read_table's error if one cannot be read)."""
    return pd.concat([read_table(path, columns) for path in paths], ignore_index=True)


def write_manifest(manifest: Mapping[str, Any], path: Path) -> None:
    write_text(json.dumps(manifest, indent=2, sort_keys=True), path)


def read_manifest(path: str | Path) -> dict[str, Any]:
    """A manifest; CorruptOutput naming it and what to delete if it cannot be read."""

    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        raise corrupt_output(path, error) from error
