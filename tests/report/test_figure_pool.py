"""The figures rule's drawing: a study's figures drawn across processes are the same files, byte for
byte, as drawn in one; each is written atomically as a palette PNG close to matplotlib's rendering;
a figure that fails fails the job; the theme is seaborn's, without importing it. On the small
tables of test_figure_kinds."""

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from helpers import ALGORITHMS, EPOCH_STEPS, FIGURE, episodes, index, timing
from matplotlib.colors import to_rgba
from PIL import Image

from drlbench.analysis.aggregation import aggregate, seed_means
from drlbench.report.figures import layout, png, pool

FIGURES = [FIGURE | {"name": "return"}, FIGURE | {"name": "returns", "metrics": ["discounted_return", "return", "length"]}]


def drawings(out: Path) -> list[pool.Drawing]:
    rows = episodes(nonfinite=("gym", "td3", 1, 1))
    tables = {"aggregate": aggregate(rows), "index": index(), "seeds": seed_means(rows), "timing": timing()}
    return pool.study_drawings(
        tables,
        {"figures": out / "figures", "bias": out / "bias", "cost": out / "cost"},
        figures=FIGURES,
        tasks=["hopper"],
        algorithms=ALGORITHMS,
        fixed_horizon={"gym/hopper": True},
        epoch_steps=EPOCH_STEPS,
        bands=["confidence", "runs"],
        run_percentiles=[10, 90],
    )


def written(out: Path) -> dict[str, bytes]:
    return {path.relative_to(out).as_posix(): path.read_bytes() for path in sorted(out.rglob("*")) if path.is_file()}


def test_the_study_drawings_are_its_figures_bias_and_cost(tmp_path):
    paths = [path.relative_to(tmp_path).as_posix() for path, _ in drawings(tmp_path)]
    assert paths == ["cost/hopper.png", "bias/hopper.png", "figures/hopper/return.png", "figures/hopper/returns.png"]


def test_two_processes_write_the_same_files_as_one(tmp_path):
    pool.draw(drawings(tmp_path / "one"), processes=1)
    pool.draw(drawings(tmp_path / "two"), processes=2)
    one, two = written(tmp_path / "one"), written(tmp_path / "two")
    assert sorted(one) == ["bias/hopper.png", "cost/hopper.png", "figures/hopper/return.png", "figures/hopper/returns.png"]
    assert sorted(two) == sorted(one)
    assert [name for name in one if one[name] != two[name]] == []  # byte for byte
    assert pool._DRAWINGS == []  # the tables are not held after the pool


def failing() -> plt.Figure:
    raise RuntimeError("this figure fails")


@pytest.mark.parametrize("processes", [1, 2])
def test_a_failing_figure_fails_the_drawing_and_leaves_no_file(tmp_path, processes):
    good = drawings(tmp_path)[2]
    with pytest.raises(RuntimeError, match="this figure fails"):
        pool.draw([(tmp_path / "figures" / "bad.png", failing), good], processes=processes)
    assert not (tmp_path / "figures" / "bad.png").exists()


def test_save_is_atomic(tmp_path, monkeypatch):
    """A figure that fails while written leaves neither the file nor its temporary one, and an
    earlier file of that name stays whole."""
    path = tmp_path / "hopper" / "return.png"
    path.parent.mkdir()
    path.write_bytes(b"the earlier figure")
    fig, _ = plt.subplots()

    def broken(self, *args, **kwargs):
        Path(args[0]).write_bytes(b"half a PNG")
        raise OSError("disk full")

    monkeypatch.setattr(Image.Image, "save", broken)
    with pytest.raises(OSError, match="disk full"):
        png.save(fig, path)
    assert [p.name for p in path.parent.iterdir()] == ["return.png"] and path.read_bytes() == b"the earlier figure"
    assert not plt.fignum_exists(fig.number)  # freed all the same


def test_a_figure_is_saved_as_a_palette_png_close_to_its_rendering(tmp_path):
    path, make = drawings(tmp_path)[3]
    fig = make()
    fig.set_dpi(png.DPI)
    fig.canvas.draw()
    rendered = np.asarray(fig.canvas.buffer_rgba(), dtype=int)
    png.save(fig, path)
    saved = Image.open(path)
    assert saved.mode == "P" and saved.size == (rendered.shape[1], rendered.shape[0])
    difference = np.abs(np.asarray(saved.convert("RGBA"), dtype=int) - rendered)
    assert difference.mean() < 1 and difference.max() <= 32  # the octree's palette: a level off on average, tens on a rare edge


def test_the_theme_is_seaborns_whitegrid_notebook():
    """theme.mplstyle holds what seaborn.set_theme(style="whitegrid", context="notebook") sets,
    colours compared as RGBA; image.cmap (seaborn's own map) is left out: no figure draws an image."""
    import seaborn as sns

    def settings() -> dict:
        rc = dict(matplotlib.rcParams)
        rc["axes.prop_cycle"] = [to_rgba(c["color"]) for c in rc["axes.prop_cycle"]]
        rc.pop("image.cmap")
        return rc

    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        sns.set_theme(style="whitegrid", context="notebook")
        theirs = settings()
    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        plt.style.use(layout.THEME)
        ours = settings()
    assert {k: (theirs[k], ours[k]) for k in theirs if theirs[k] != ours[k]} == {}
