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


def test_outputs_get_the_usual_permissions(tmp_path):
    """Temporary names are private; what is renamed into place follows the umask like any file."""
    import os
    import stat

    mask = os.umask(0o022)
    try:
        io.write_text("x", tmp_path / "a.txt")
        with io.atomic_directory(tmp_path / "d"):
            pass
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "d").stat().st_mode) == 0o755
