"""A study's tables never silently drop a run: one lacking some of the study's epochs fails the
aggregate, naming it, unless partial, where it is counted."""

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from drlbench.analysis.aggregation import aggregate_study, seed_means
from drlbench.plan import runs
from drlbench.report.chapters.study import completeness_table
from drlbench.store import outputs

EPOCH = 100
RUNS = {0: "Hopper-v4/TD3-0123456789/0", 1: "Hopper-v4/TD3-0123456789/1"}


def write_run(seed, epochs, returns=None):
    """A run's evaluation (two episodes per point, returns 10 x epoch + seed and that + 2) and
    timing tables at the given epochs."""
    key = RUNS[seed]
    rows = [
        {
            "timesteps": e * EPOCH,
            "episode": i,
            "episode_seed": i,
            "return": (returns or {}).get((e, i), 10.0 * e + seed + 2 * i),
            "discounted_return": 1.0,
            "length": 5,
            "value_estimate": 0.5,
            "entropy": None,
        }
        for e in epochs
        for i in range(2)
    ]
    frame = pd.DataFrame(rows).astype({"entropy": "Float64"})
    outputs.write_table(outputs.with_run_columns(frame, {"key": key}), runs.run_outputs(key)["evaluation"])
    timing = pd.DataFrame(
        {"timesteps": [e * EPOCH for e in epochs], "train_wall_s": 1.0, "train_cpu_s": 1.0, "eval_wall_s": 1.0, "eval_cpu_s": 1.0, "episodes": 2}
    )
    outputs.write_table(outputs.with_run_columns(timing, {"key": key}), runs.run_outputs(key)["training"])
    return runs.run_outputs(key)["evaluation"]


def index_records():
    return [dict(study="s", library="gym", task="hopper", algo="td3", variant="default", seed=seed, run=key) for seed, key in RUNS.items()]


@pytest.fixture
def lacking(tmp_path, monkeypatch):
    """Seed 0 has epochs 0-2; seed 1 only 0 (its last epochs missing, e.g. trained for a shorter study)."""
    monkeypatch.chdir(tmp_path)
    return [write_run(0, [0, 1, 2]), write_run(1, [0])]


def test_a_run_lacking_epochs_fails_naming_it(lacking):
    with pytest.raises(ValueError) as error:
        aggregate_study(index_records(), lacking, EPOCH, 2)
    assert "1 runs lack evaluation rows at some of the study's epoch boundaries" in str(error.value)
    assert f"{RUNS[1]} (s, gym/hopper, td3, default, seed 1): no rows at epochs 1-2 of 0-2" in str(error.value)
    assert RUNS[0] + " " not in str(error.value)


def test_partial_counts_it_and_uses_the_epochs_it_has(lacking):
    tables = aggregate_study(index_records(), lacking, EPOCH, 2, partial=True)
    index = tables["index"].set_index("seed")
    assert index["epochs_done"].tolist() == [3, 1] and index["finished"].tolist() == [True, False]
    returns = tables["aggregate"][tables["aggregate"]["metric"] == "return"].set_index("epoch")
    assert returns["n"].tolist() == [2, 1, 1]
    assert returns.loc[0, "mean"] == pytest.approx(1.5)  # seeds' means 1 and 2
    assert returns.loc[2, "mean"] == pytest.approx(21.0)  # seed 0 alone
    table = completeness_table(tables["index"]).iloc[0]
    assert (table["finished"], table["asked"], table["missing"], table["partly"]) == (1, 2, 1, 1)


def test_complete_runs_pass(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    tables = aggregate_study(index_records(), [write_run(0, [0, 1]), write_run(1, [0, 1, 2])], EPOCH, 1)
    assert tables["index"]["finished"].all() and tables["index"]["epochs_done"].tolist() == [2, 2]


def test_nonfinite_values_go_through_aggregate_plot_and_report(tmp_path, monkeypatch):
    """Seed 0's returns at epoch 1 are inf and 12; seed 1's at epoch 2 are NaN and 23."""
    from drlbench.report.chapters.study import nonfinite_table, summary_table
    from drlbench.report.figures.curves import study_figure

    monkeypatch.chdir(tmp_path)
    files = [write_run(0, [0, 1, 2], returns={(1, 0): float("inf")}), write_run(1, [0, 1, 2], returns={(2, 0): float("nan")})]
    tables = aggregate_study(index_records(), files, EPOCH, 2)
    seeds = tables["seeds"].set_index(["seed", "epoch"])
    assert seeds.loc[(0, 1), "return"] == float("inf") and seeds.loc[(0, 1), "return_nonfinite"] == 1  # each seed's mean keeps it
    assert pd.isna(seeds.loc[(1, 2), "return"]) and seeds.loc[(1, 2), "return_nonfinite"] == 1
    returns = tables["aggregate"][tables["aggregate"]["metric"] == "return"].set_index("epoch")
    assert returns["mean"].tolist()[1:] == [float("inf"), pytest.approx(float("nan"), nan_ok=True)]
    assert returns["mean"].iloc[0] == pytest.approx(1.5)  # seeds' means 1 and 2
    assert returns["nonfinite_episodes"].tolist() == [0, 1, 1] and returns["nonfinite_seeds"].tolist() == [0, 1, 1]
    assert tables["aggregate"].loc[tables["aggregate"]["metric"] != "return", "nonfinite_episodes"].eq(0).all()

    flagged = nonfinite_table(tables["aggregate"])
    assert flagged.to_dict("records") == [
        {"environment": "gym/hopper", "algorithm": "td3", "metric": "R (undiscounted return)", "epochs": "1-2", "seeds (most at one epoch)": 1, "episodes": 2}
    ]
    assert summary_table(tables["aggregate"], "return").iloc[0]["gym/hopper"].startswith("nan ± nan (n=2, epoch 2)")

    figure = {"task": "hopper", "metrics": ["return"], "algorithms": ["td3"]}
    plot = study_figure(tables["aggregate"], tables["index"], figure, ["td3"], {"gym/hopper": False}, epoch_steps=EPOCH)
    texts = [text.get_text() for ax in plot.axes for text in ax.texts]
    assert [t for t in texts if t.startswith("non-finite")] == ["non-finite mean, not drawn: td3 at epochs 1-2"]
    plot.savefig(tmp_path / "figure.png")
    assert (tmp_path / "figure.png").stat().st_size > 1000


def _cut(path):
    path = Path(path)
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


@pytest.mark.parametrize("damage", ["truncated", "deleted"])
def test_a_run_file_damaged_while_read_is_named_or_counted_missing(tmp_path, monkeypatch, damage):
    monkeypatch.chdir(tmp_path)
    files = [write_run(0, [0, 1, 2]), write_run(1, [0, 1, 2])]
    _cut(files[1]) if damage == "truncated" else Path(files[1]).unlink()
    with pytest.raises(outputs.CorruptOutput, match=re.escape(f"{files[1]} is {'truncated or corrupt' if damage == 'truncated' else 'missing'}")):
        aggregate_study(index_records(), files, EPOCH, 2, manifests=[])
    tables = aggregate_study(index_records(), files, EPOCH, 2, partial=True, manifests=[])
    index = tables["index"].set_index("seed")
    assert index["epochs_done"].tolist() == [3, 0] and index["finished"].tolist() == [True, False]
    assert tables["seeds"]["seed"].unique().tolist() == [0]


def test_the_tables_are_the_same_from_one_run_to_the_next(tmp_path, monkeypatch):
    # Sums of many values in another order differ in their last bits: each run's sums are taken
    # in its file's row order (one DuckDB thread), so the tables are equal to the bit.
    monkeypatch.chdir(tmp_path)
    rng = np.random.default_rng(0)
    returns = {(e, i): float(x) for e in range(3) for i, x in enumerate(rng.normal(0, 1e6, 2))}
    files = [write_run(0, [0, 1, 2], returns), write_run(1, [0, 1, 2])]
    first, second = (aggregate_study(index_records(), files, EPOCH, 2, manifests=[]) for _ in range(2))
    for name in first:
        pd.testing.assert_frame_equal(first[name], second[name], check_exact=True)


def test_the_per_seed_means_of_a_study_are_those_of_its_episodes(tmp_path, monkeypatch):
    # One query and one formula (sums_query, means) for the files and for an episodes table.
    monkeypatch.chdir(tmp_path)
    files = [write_run(0, [0, 1, 2], {(1, 0): float("inf")}), write_run(1, [0, 1, 2], {(2, 1): float("nan")})]
    tables = aggregate_study(index_records(), files, EPOCH, 2, manifests=[])
    rows = pd.concat([outputs.read_table(path) for path in files]).merge(pd.DataFrame(index_records()), on="run")
    episodes = rows.assign(epoch=rows["timesteps"] // EPOCH).drop(columns=["run"])
    pd.testing.assert_frame_equal(tables["seeds"], seed_means(episodes), check_exact=True)
    # Hand-computed: seed 0's returns at epoch 1 are inf and 12; seed 1's at epoch 1 are 11 and 13.
    means = tables["seeds"].set_index(["seed", "epoch"])["return"]
    assert means[(0, 1)] == float("inf") and means[(1, 1)] == 12.0 and pd.isna(means[(1, 2)])
    # Counted where they are, and nowhere else (the counts are read only for runs whose sums are not finite).
    counts = tables["seeds"].set_index(["seed", "epoch"])["return_nonfinite"]
    assert counts[counts > 0].to_dict() == {(0, 1): 1, (1, 2): 1}
