"""A finished run is one whose files match its manifest: Snakemake declares the manifest alone,
and a run with a file missing, truncated or rewritten since is set aside and trained again."""

import errno
import json
import os

import pytest

from drlbench.plan import runs

KEY = "Hopper-v4/SAC-0123456789/0"


@pytest.fixture
def run(tmp_path):
    """A finished run's files under tmp_path and a manifest recording them."""
    paths = {name: tmp_path / path for name, path in runs.run_outputs(KEY).items()}
    for name, path in paths.items():
        if name in ("snapshots", "final"):
            path.mkdir(parents=True)
            (path / ("0000000100.pt" if name == "snapshots" else "model.zip")).write_bytes(b"x" * 100)
        elif name != "manifest":
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(b"PAR1" + b"x" * 50 + b"PAR1")
    paths["manifest"].write_text(json.dumps({"key": KEY, "files": runs.file_sizes(paths)}))
    return paths


def test_the_manifest_records_every_file_of_the_run(run):
    recorded = json.loads(run["manifest"].read_text())["files"]
    assert recorded == {
        "evaluation.parquet": 58,
        "training.parquet": 58,
        "training_episodes.parquet": 58,
        "snapshots/0000000100.pt": 100,
        "final/model.zip": 100,
    }
    assert runs.damage(KEY, run["manifest"].parents[5]) is None


def test_a_truncated_file_is_named_with_both_sizes(run):
    run["evaluation"].write_bytes(run["evaluation"].read_bytes()[:20])
    assert runs.damage(KEY, run["manifest"].parents[5]) == "evaluation.parquet has 20 bytes, its manifest recorded 58"


def test_a_deleted_file_or_directory_is_named(run):
    (run["final"] / "model.zip").unlink()
    run["training"].unlink()
    assert runs.damage(KEY, run["manifest"].parents[5]) == "training.parquet is missing; final/model.zip is missing"


def test_an_unfinished_run_is_not_damaged(run):
    run["manifest"].unlink()
    run["evaluation"].unlink()
    assert runs.damage(KEY, run["manifest"].parents[5]) is None


def test_an_unreadable_manifest_is_damage(run):
    run["manifest"].write_text('{"key": ')
    assert runs.damage(KEY, run["manifest"].parents[5]) == "its manifest cannot be read (JSONDecodeError)"


def test_a_manifest_from_before_files_were_recorded_is_checked_for_what_it_knows(run):
    # Older manifests record the snapshots' sizes and the final model's total, not the tables'.
    root = run["manifest"].parents[5]
    run["manifest"].write_text(json.dumps({"key": KEY, "snapshot_bytes": {"100": 100}, "final_bytes": 100}))
    assert runs.damage(KEY, root) is None
    run["evaluation"].write_bytes(b"PAR1")  # its size was never recorded
    assert runs.damage(KEY, root) is None
    (run["snapshots"] / "0000000100.pt").write_bytes(b"x")
    run["training_episodes"].unlink()
    assert runs.damage(KEY, root) == "training_episodes.parquet is missing; snapshots/0000000100.pt has 1 bytes, its manifest recorded 100"


def test_a_damaged_run_is_found_without_a_change_then_set_aside_and_nothing_else_is_touched(run):
    root = run["manifest"].parents[5]
    before = {path: path.read_bytes() for path in run["manifest"].parent.rglob("*") if path.is_file() and path != run["manifest"]}
    assert runs.damaged_runs([KEY], root) == {}
    run["final"].joinpath("model.zip").write_bytes(b"x" * 10)
    before[run["final"] / "model.zip"] = b"x" * 10
    found = runs.damaged_runs([KEY, "Hopper-v4/SAC-0123456789/1"], root)
    assert found == {KEY: "final/model.zip has 10 bytes, its manifest recorded 100"}
    assert run["manifest"].exists()  # finding changes nothing
    runs.set_aside(KEY, root)
    assert not run["manifest"].exists() and run["manifest"].with_name(runs.DAMAGED_MANIFEST).exists()
    assert {path: path.read_bytes() for path in run["manifest"].parent.rglob("*") if path.is_file() and path.name != runs.DAMAGED_MANIFEST} == before


def test_an_io_error_is_no_damage(run, monkeypatch):
    """EIO reading the manifest or stating a file (a file server's passing fault) proves nothing:
    damage raises it, and damaged_runs takes the run as it stands and says so."""
    root = run["manifest"].parents[5]
    real_stat = os.stat

    def failing_stat(path, *args, **kwargs):
        if str(path).endswith("model.zip"):
            raise OSError(errno.EIO, "Input/output error", str(path))
        return real_stat(path, *args, **kwargs)

    monkeypatch.setattr(os, "stat", failing_stat)
    with pytest.raises(OSError, match="Input/output error"):
        runs.damage(KEY, root)
    said = []
    assert runs.damaged_runs([KEY], root, unreadable=lambda key, error: said.append((key, error.errno))) == {}
    assert said == [(KEY, errno.EIO)] and run["manifest"].exists()
    monkeypatch.undo()
    real_open = open

    def failing_open(path, *args, **kwargs):
        if str(path).endswith("manifest.json"):
            raise OSError(errno.ESTALE, "Stale file handle", str(path))
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr("builtins.open", failing_open)
    assert runs.damaged_runs([KEY], root) == {} and run["manifest"].exists()
