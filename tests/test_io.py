"""Nothing half-written is ever taken as complete; a corrupt table is named."""

import pandas as pd
import pytest

from drlbench import io


def test_failed_write_leaves_nothing(tmp_path):
    target = tmp_path / "table.parquet"
    with pytest.raises(ZeroDivisionError):
        with io.atomic_path(target) as tmp:
            tmp.write_text("partial")
            1 / 0
    assert list(tmp_path.iterdir()) == []


def test_failed_directory_keeps_the_old_one(tmp_path):
    target = tmp_path / "snapshots"
    with io.atomic_directory(target) as tmp:
        (tmp / "epoch_0000.zip").write_text("complete")
    with pytest.raises(RuntimeError):
        with io.atomic_directory(target) as tmp:
            (tmp / "epoch_0000.zip").write_text("partial")
            raise RuntimeError("killed")
    assert [p.name for p in tmp_path.iterdir()] == ["snapshots"]
    assert (target / "epoch_0000.zip").read_text() == "complete"


def test_corrupt_table_is_named(tmp_path):
    good, bad = tmp_path / "good.parquet", tmp_path / "bad.parquet"
    io.write_table(pd.DataFrame({"x": [1]}), good)
    bad.write_bytes(b"PAR1 not really")
    with pytest.raises(RuntimeError, match="bad.parquet"):
        io.read_tables([good, bad])
    assert io.read_tables([good, good])["x"].tolist() == [1, 1]
