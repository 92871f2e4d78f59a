"""The kinds of CPU behind a study's runs (drlbench.analysis.cpu_kinds), from manifests written by
hand: the aggregate's cpu_kinds table has one row per label of a run with a manifest, its kinds in
the order it ran on them, whether it spanned more than one, and 'unrecorded' for a manifest
written before kinds were; with partial, a run without a manifest is left out."""

import pandas as pd

from drlbench.analysis import cpu_kinds
from drlbench.analysis.aggregation import aggregate_study
from drlbench.plan import runs
from drlbench.plan.config import LABELS
from drlbench.plan.cpu_kind import UNRECORDED
from drlbench.store import outputs

EPOCH = 100
AMD, INTEL = "amd-26-17-0-0a1b2c3d", "intel-6-85-7-4e5f6a7b"
#: Each run's kinds, one per training process (None: a manifest written before kinds were).
KINDS = {
    "Hopper-v4/TD3-0123456789/0": [AMD],
    "Hopper-v4/TD3-0123456789/1": [INTEL],
    "Hopper-v4/TD3-0123456789/2": [AMD, INTEL, AMD],  # resumed on another kind, then back
    "Hopper-v4/TD3-0123456789/3": None,
}


def manifest(key, kinds):
    """A finished run's manifest: one allocation per kind, or (kinds None) one that records none."""
    if kinds is None:
        return {"key": key, "protocol_version": runs.PROTOCOL_VERSION, "execution": {"allocations": [{"from_step": 0, "slurm_job_id": None, "host": "h"}]}}
    allocations = [
        {"from_step": i * EPOCH, "slurm_job_id": None, "host": f"node{i}", "cpu_kind": {"name": kind, "vendor": "x"}} for i, kind in enumerate(kinds)
    ]
    return {"key": key, "protocol_version": runs.PROTOCOL_VERSION, "execution": {"allocations": allocations}}


def write_run(key, kinds):
    """A run's evaluation and timing rows at epochs 0 and 1, and its manifest; its manifest's path."""
    paths = runs.run_outputs(key)
    rows = pd.DataFrame(
        {"timesteps": [0, EPOCH], "episode": 0, "episode_seed": 0, "return": 1.0, "discounted_return": 1.0, "length": 5, "value_estimate": 0.5}
    ).assign(entropy=pd.array([None, None], dtype="Float64"))
    outputs.write_table(outputs.with_run_columns(rows, {"key": key}), paths["evaluation"])
    timing = pd.DataFrame({"timesteps": [0, EPOCH], "train_wall_s": 1.0, "train_cpu_s": 1.0, "eval_wall_s": 1.0, "eval_cpu_s": 1.0, "episodes": 1})
    outputs.write_table(outputs.with_run_columns(timing, {"key": key}), paths["training"])
    outputs.write_manifest(manifest(key, kinds), paths["manifest"])
    return paths["manifest"]


def labels(study, keys):
    return [dict(study=study, library="gym", task="hopper", algo="td3", variant="default", seed=int(key[-1]), run=key) for key in keys]


def aggregated(study, keys, partial=False, manifests=None):
    """The study's cpu_kinds table from the aggregate, written and read back as the rule does."""
    evaluation = [runs.run_outputs(key)["evaluation"] for key in keys]
    manifests = [write_run(key, KINDS[key]) for key in keys] if manifests is None else manifests
    table = aggregate_study(labels(study, keys), evaluation, EPOCH, 1, partial, manifests)["cpu_kinds"]
    outputs.write_table(table, f"{study}.cpu_kinds.parquet")
    return outputs.read_table(f"{study}.cpu_kinds.parquet")


def test_a_study_of_one_kind_has_that_kind_in_every_row(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    table = aggregated("single", ["Hopper-v4/TD3-0123456789/0"])
    assert list(table.columns) == [*LABELS, "run", "cpu_kinds", "spans_kinds"] == cpu_kinds.COLUMNS
    assert table[["run", "cpu_kinds", "spans_kinds"]].values.tolist() == [["Hopper-v4/TD3-0123456789/0", AMD, False]]
    assert cpu_kinds.kind_counts(table) == {AMD: 1} and cpu_kinds.spanning_runs(table) == []


def test_a_study_of_two_kinds_names_each_runs_kinds_in_order(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    table = aggregated("mixed", list(KINDS))
    assert table[["seed", "cpu_kinds", "spans_kinds"]].values.tolist() == [
        [0, AMD, False],
        [1, INTEL, False],
        [2, f"{AMD}, {INTEL}", True],  # the distinct kinds in the order it first ran on each
        [3, UNRECORDED, False],
    ]
    assert table.dtypes[["seed", "spans_kinds"]].tolist() == ["int64", "bool"] and (table["study"] == "mixed").all()
    # Distinct runs per kind, a run of two counted under each, the unrecorded last.
    assert list(cpu_kinds.kind_counts(table).items()) == [(AMD, 2), (INTEL, 2), (UNRECORDED, 1)]
    assert cpu_kinds.spanning_runs(table) == ["Hopper-v4/TD3-0123456789/2"]


def test_a_manifest_without_any_execution_record_reads_as_unrecorded():
    assert cpu_kinds.run_kinds({"key": "k"}) == [UNRECORDED]
    assert cpu_kinds.run_columns({"execution": {"allocations": []}}) == {"cpu_kinds": UNRECORDED, "spans_kinds": False}


def test_partial_lists_the_runs_with_a_manifest_only(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    keys = list(KINDS)
    manifests = [write_run(key, KINDS[key]) for key in keys]
    # The partial rule's input: the finished runs' manifests, and the others' rows missing.
    table = aggregated("mixed", keys, partial=True, manifests=manifests[:2])
    assert table["run"].tolist() == keys[:2]
    assert aggregated("mixed", keys, partial=True, manifests=[])["run"].tolist() == []
