"""Nothing half-written is ever taken as complete; a corrupt table is named."""

import pandas as pd
import pytest

from drlbench.store import outputs


def test_failed_write_leaves_nothing(tmp_path):
    target = tmp_path / "table.parquet"
    with pytest.raises(ZeroDivisionError):
        with outputs.atomic_path(target) as tmp:
            tmp.write_text("partial")
            1 / 0
    assert list(tmp_path.iterdir()) == []


def test_failed_directory_keeps_the_old_one(tmp_path):
    target = tmp_path / "snapshots"
    with outputs.atomic_directory(target) as tmp:
        (tmp / "epoch_0000.zip").write_text("complete")
    with pytest.raises(RuntimeError):
        with outputs.atomic_directory(target) as tmp:
            (tmp / "epoch_0000.zip").write_text("partial")
            raise RuntimeError("killed")
    assert [p.name for p in tmp_path.iterdir()] == ["snapshots"]
    assert (target / "epoch_0000.zip").read_text() == "complete"


def test_corrupt_table_is_named(tmp_path):
    good, bad = tmp_path / "good.parquet", tmp_path / "bad.parquet"
    outputs.write_table(pd.DataFrame({"x": [1]}), good)
    bad.write_bytes(b"PAR1 not really")
    with pytest.raises(RuntimeError, match="bad.parquet"):
        outputs.read_tables([good, bad])
    assert outputs.read_tables([good, good])["x"].tolist() == [1, 1]


def test_outputs_get_the_usual_permissions(tmp_path):
    """Temporary names are private; what is renamed into place follows the umask like any file."""
    import os
    import stat

    mask = os.umask(0o022)
    try:
        outputs.write_text("x", tmp_path / "a.txt")
        with outputs.atomic_directory(tmp_path / "d"):
            pass
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "d").stat().st_mode) == 0o755


RUN = "results/runs/Hopper-v4/SAC-0123456789/3"
AGAIN = f"delete {RUN}/ and rerun snakemake: it trains that run alone again"


def test_truncated_run_table_names_the_run_to_delete(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / RUN / "evaluation.parquet"
    outputs.write_table(pd.DataFrame({"x": range(1000)}), path)
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])  # a copy cut off half-way
    with pytest.raises(outputs.CorruptOutput) as error:
        outputs.read_tables([f"{RUN}/evaluation.parquet"])
    message = str(error.value)
    assert message.startswith(f"{RUN}/evaluation.parquet is truncated or corrupt (")
    assert message.endswith(f"); {AGAIN}")


def test_missing_and_other_tables_say_what_to_delete(tmp_path):
    with pytest.raises(outputs.CorruptOutput, match=f"^{RUN}/training.parquet is missing; {AGAIN}$"):
        outputs.read_table(f"{RUN}/training.parquet")
    bad = tmp_path / "results/general/aggregate.parquet"
    bad.parent.mkdir(parents=True)
    bad.write_bytes(b"garbage")
    with pytest.raises(outputs.CorruptOutput, match=f"; delete {bad} and rerun snakemake: it rebuilds that file$"):
        outputs.read_table(bad)


def test_garbage_snapshot_and_manifest_are_named(tmp_path, monkeypatch):
    from drlbench.jobs import snapshots
    from drlbench.store import outputs

    monkeypatch.chdir(tmp_path)
    snapshot, manifest = tmp_path / RUN / "snapshots/0000001024.pt", tmp_path / RUN / "manifest.json"
    snapshot.parent.mkdir(parents=True)
    snapshot.write_bytes(b"\x80\x02 not a torch file")
    manifest.write_text('{"key": "Hopper-v4/SAC')  # cut off
    with pytest.raises(outputs.CorruptOutput) as error:
        snapshots.load_snapshot(f"{RUN}/snapshots/0000001024.pt")
    assert str(error.value).startswith(f"{RUN}/snapshots/0000001024.pt is truncated or corrupt (") and str(error.value).endswith(AGAIN)
    with pytest.raises(outputs.CorruptOutput, match=rf"^{RUN}/manifest.json is truncated or corrupt \(JSONDecodeError\); {AGAIN}$"):
        outputs.read_manifest(f"{RUN}/manifest.json")


def test_a_run_key_is_read_off_its_outputs_paths():
    from drlbench.plan import runs

    for key in ["Hopper-v4/SAC-0123456789/1", "Ant-v4/PPO1-abcdef0123/0"]:
        assert runs.key_of_output(runs.run_outputs(key)["evaluation"]) == key
    with pytest.raises(ValueError, match="is not an output of a run under results/runs/"):
        runs.key_of_output("results/other/x/evaluation.parquet")
