"""The results as a versioned Frictionless data package (https://datapackage.org): the runs' own
per-episode rows, the studies' per-seed tables, the labels that map studies onto runs, every
run's identity, software versions and kinds of CPU, and the report's normalized scores, each a
Parquet file with its Table Schema, and the protocol and the kinds' run counts in the descriptor.

    package = read_package("results/export/datapackage.json")
    package.tables["episodes"]          # one row per counted evaluation episode of every run
    package.cpu_kinds("general")        # {kind of CPU: runs of the study that ran on it}
    matrices, tasks = score_matrices(package, "general")   # {algorithm: (runs, tasks) array} for rliable, and the tasks in column order

`snakemake export` writes it; `frictionless validate results/export/datapackage.json` checks it,
with what docs/statistics.md says to install (tests/analysis/test_export.py installs exactly that)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from drlbench.analysis.cpu_kinds import SEPARATOR, kind_counts, run_columns, spanning_runs
from drlbench.plan import runs
from drlbench.plan.config import LABELS, METRICS
from drlbench.plan.cpu_kind import UNRECORDED
from drlbench.store import outputs

#: The package's own format: its major part changes when a table's columns are renamed or removed
#: or their meaning changes, its minor part when the descriptor gains a field or a table a column
#: (1.1: the studies' variants_for, contenders, contrast; 1.2: the runs' cpu_kinds and spans_kinds,
#: the descriptor's cpu_kinds).
FORMAT_VERSION = "1.2.0"
DESCRIPTOR = "datapackage.json"

#: Each resource: its file and what one row is.
RESOURCES = {
    "episodes": "one row per counted evaluation episode of every run, from the runs' own evaluation files (Section 3.1's five metrics)",
    "seeds": "per study label and epoch: the means over a run's counted episodes at that evaluation point (results/<study>/seeds.parquet)",
    "labels": "every study's index: which run computes each (study, library, task, algo, variant, seed), and whether it has finished",
    "runs": (
        "one row per run: its identity (the resolved configuration that changes its rows, canonical JSON), protocol version, software "
        "versions and the kinds of CPU it ran on"
    ),
    "scores": "per study and run at the study's final epoch on its environment: the normalized score (R - R0) / (R1 - R0) the report aggregates across tasks",
}
#: What a column holds, where its name does not say it (Table Schema `description`).
COLUMNS = {
    "run": "the run key <environment id>/<Class>-<digest>/<seed> (results/runs/<run>/)",
    "timesteps": "training steps before the evaluation (0: the untrained policy)",
    "episode": "the episode's index in the evaluation (episodes count in index order)",
    "episode_seed": "its reset seed: SeedSequence(run seed, spawn_key=(timesteps, episode)).generate_state(1)[0]",
    "return": "undiscounted return R",
    "discounted_return": "discounted return J = sum_t gamma^t r_t with the run's gamma",
    "length": "episode length in steps",
    "value_estimate": "the policy's value estimate at the episode's initial state (its policy type's: the report's method chapter)",
    "entropy": "the policy's entropy averaged over the episode's states; null where the policy has none",
    "epoch": "the study's epoch (timesteps / the study's epoch length)",
    "identity": "the run's identity as canonical JSON (sorted keys); its SHA-256 without the seed gives the key's digest",
    "versions": "the Python and package versions the run was trained with, as JSON",
    "protocol_version": "the protocol version of the code that made the run (drlbench.plan.runs.PROTOCOL_VERSION)",
    "cpu_kinds": (
        f"the kinds of CPU the run's training processes ran on (drlbench.plan.cpu_kind), in the order it first ran on each, joined by "
        f"'{SEPARATOR}'; '{UNRECORDED}' where its manifest predates the record. An execution record, not part of its identity"
    ),
    "spans_kinds": "whether the run ran on more than one kind: its rows come from both",
    "r0": (
        "the normalization's 0: the mean return at epoch 0 of the study's runs on the environment (their untrained policies), pooled per "
        "study, so that a study's scores depend on its runs alone: a run in two studies has one r0 and one score in each"
    ),
    "r1": "the normalization's 1: the environment's reference score (statistics.reference_scores)",
    "score": "(return - r0) / (r1 - r0), of the run's return at the study's final epoch on the environment",
}
#: What a study's record in the descriptor keeps of its configuration: what makes its labels and
#: its comparisons (its title, note and figures are the report's), those of them it states: the
#: export rule's params hold the config as written, before its defaults are filled (common.smk).
STUDY_KEYS = ("environments", "algorithms", "variants", "variants_for", "seeds", "epochs", "contenders", "contrast")
_TYPES = {"int": "integer", "uint": "integer", "double": "number", "float": "number", "bool": "boolean", "string": "string", "large_string": "string"}


def _field(field: Any) -> dict[str, Any]:
    arrow = str(field.type)
    if arrow.startswith("dictionary"):
        kind = "string"
    else:
        kind = next((name for prefix, name in _TYPES.items() if arrow.startswith(prefix)), None)
        if kind is None:
            raise TypeError(f"column {field.name!r}: no Table Schema type for Parquet type {arrow}")
    return {"name": field.name, "type": kind} | ({"description": COLUMNS[field.name]} if field.name in COLUMNS else {})


def table_schema(path: str | Path) -> dict[str, Any]:
    """The Table Schema of a Parquet file, read off its footer."""
    return {"fields": [_field(field) for field in pq.read_schema(path)]}


def _episodes(paths: Sequence[str], target: Path) -> None:
    """Every run's evaluation rows into one file, in (run, timesteps, episode) order, by DuckDB
    (millions of rows at thesis scale, streamed in batches, never held in memory), written with
    the run files' own Parquet schema: pandas reads back the same dtypes (entropy's null, where a
    policy has none, stays apart from NaN, a value that was not finite)."""
    import duckdb
    import pyarrow as pa

    from drlbench.analysis.aggregation import DUCKDB

    if not paths:
        outputs.write_table(pd.DataFrame(columns=["run", "timesteps"]), target)  # nothing finished yet
        return
    schema = pq.read_schema(paths[0])
    query = "SELECT * FROM read_parquet(?) ORDER BY run, timesteps, episode"
    batches = duckdb.connect(config=DUCKDB).execute(query, [list(paths)]).to_arrow_reader(1_000_000)
    with outputs.atomic_path(target) as tmp, pq.ParquetWriter(tmp, schema, compression="zstd") as writer:
        for batch in batches:
            writer.write_table(pa.Table.from_batches([batch]).cast(schema))


def _runs_table(manifests: Sequence[str]) -> pd.DataFrame:
    rows = []
    for path in manifests:
        manifest = outputs.read_manifest(path)
        identity = manifest["identity"]
        rows.append(
            {
                "run": manifest["key"],
                "identity": runs.canonical_json(identity),
                "protocol_version": runs.protocol_version_of(manifest),
                "versions": runs.canonical_json(manifest.get("versions", {})),
                **run_columns(manifest),
            }
        )
    columns = ["run", "identity", "protocol_version", "versions", "cpu_kinds", "spans_kinds"]
    return pd.DataFrame(rows, columns=columns).astype(
        {"run": "string", "identity": "string", "versions": "string", "cpu_kinds": "string", "spans_kinds": "bool"}
    )


def kinds_provenance(labels: pd.DataFrame, runs_table: pd.DataFrame) -> dict[str, Any]:
    """The descriptor's `cpu_kinds`: `runs`, kind -> how many of the exported runs ran on it (a
    run of two kinds counted under each: cpu_kinds.kind_counts), `studies`, the same per study
    of its finished labels' runs, and `spanning`, the runs that ran on more than one kind."""
    finished = labels.loc[labels["finished"], ["study", "run"]].merge(runs_table[["run", "cpu_kinds", "spans_kinds"]], on="run")
    return {
        "runs": kind_counts(runs_table),
        "studies": {str(study): kind_counts(rows) for study, rows in finished.groupby("study", sort=False)},
        "spanning": spanning_runs(runs_table),
    }


def write_package(
    directory: str | Path, config: Mapping[str, Any], indexes: Mapping[str, str], seeds: Mapping[str, str], scores: str, name: str = "drlbench-results"
) -> Path:
    """Write the package under `directory` from the pipeline's files (indexes, seeds: {study:
    path}; scores: the statistics rule's scores table) and the runs' own: the finished runs the
    indexes list. The descriptor is written last, atomically: a package without it is not one."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    labels = pd.concat([outputs.read_table(path) for path in indexes.values()], ignore_index=True)
    finished = list(dict.fromkeys(labels.loc[labels["finished"], "run"]))
    files = {
        "episodes": [runs.run_outputs(key)["evaluation"] for key in finished],
        "manifests": [runs.run_outputs(key)["manifest"] for key in finished],
    }
    _episodes(files["episodes"], directory / "episodes.parquet")
    outputs.write_table(pd.concat([outputs.read_table(path) for path in seeds.values()], ignore_index=True), directory / "seeds.parquet")
    outputs.write_table(labels, directory / "labels.parquet")
    runs_table = _runs_table(files["manifests"])
    outputs.write_table(runs_table, directory / "runs.parquet")
    outputs.write_table(outputs.read_table(scores), directory / "scores.parquet")
    resources = [
        {
            "name": resource,
            "path": f"{resource}.parquet",
            "format": "parquet",
            "mediatype": "application/vnd.apache.parquet",
            "description": description,
            "schema": table_schema(directory / f"{resource}.parquet"),
        }
        for resource, description in RESOURCES.items()
    ]
    descriptor = {
        "$schema": "https://datapackage.org/profiles/2.0/datapackage.json",
        "name": name,
        "title": "Benchmarking deep RL algorithms: results",
        "version": FORMAT_VERSION,
        "description": (
            "Runs of the protocol of 'Benchmarking Deep Reinforcement Learning Algorithms' (Section 3.1): epochs of training "
            "steps, after each a frozen greedy policy evaluated over a fixed step budget. Read it back with "
            "drlbench.analysis.export.read_package; score_matrices gives rliable's (runs x tasks) matrices and the tasks' order."
        ),
        "resources": resources,
        "drlbench": {
            "protocol": config["protocol"],
            "protocol_version": runs.PROTOCOL_VERSION,
            "metrics": list(METRICS),
            "labels": list(LABELS),
            "studies": {
                study: {key: spec[key] for key in STUDY_KEYS if key in spec} | {"epoch_steps": spec.get("epoch_steps", config["protocol"]["epoch_steps"])}
                for study, spec in config["studies"].items()
            },
            "reference_scores": config["statistics"]["reference_scores"],
            "runs": len(finished),
            "cpu_kinds": kinds_provenance(labels, runs_table),
        },
    }
    outputs.write_text(json.dumps(descriptor, indent=1, sort_keys=True, default=str) + "\n", directory / DESCRIPTOR)
    return directory / DESCRIPTOR


@dataclass
class Package:
    """A data package read back: its tables by resource name, and its descriptor."""

    tables: dict[str, pd.DataFrame]
    descriptor: dict[str, Any]

    def cpu_kinds(self, study: str | None = None) -> dict[str, int]:
        """Kind of CPU -> how many runs ran on it, of one study or of the package (its
        descriptor's cpu_kinds; {} in a package older than 1.2, which has none)."""
        kinds = self.descriptor["drlbench"].get("cpu_kinds", {})
        return dict(kinds.get("runs", {}) if study is None else kinds.get("studies", {}).get(study, {}))


def read_package(path: str | Path) -> Package:
    """Every resource of the package whose descriptor is `path` (a datapackage.json, or its
    directory), as the DataFrames that were written."""
    path = Path(path)
    if path.is_dir():
        path = path / DESCRIPTOR
    descriptor = json.loads(path.read_text())
    tables = {resource["name"]: outputs.read_table(path.parent / resource["path"]) for resource in descriptor["resources"]}
    return Package(tables, descriptor)


def score_matrices(package: Package, study: str, library: str | None = None) -> tuple[dict[str, np.ndarray], list[str]]:
    """rliable's input: {arm: (runs, tasks) array of normalized final scores} for one study (one
    library's tasks, or all), tasks in the returned order, each task's runs in seed order.

    rliable needs the same number of runs on every task; where tasks have unequal runs (partial
    results, a failed seed), each arm keeps its first n runs of every task, n the fewest any of
    its tasks has, and drops the rest: its IQM is then over fewer runs than the report's, which
    pools every run."""
    scores = package.tables["scores"]
    scores = scores[(scores["study"] == study) & ((scores["library"] == library) if library else True)]
    tasks = sorted(dict.fromkeys(scores["library"] + "/" + scores["task"]))
    matrices = {}
    for arm, rows in scores.groupby("arm", sort=False):
        per_task = [rows[(rows["library"] + "/" + rows["task"]) == task].sort_values("seed")["score"].to_numpy(np.float64) for task in tasks]
        n = min(map(len, per_task))
        matrices[str(arm)] = np.stack([values[:n] for values in per_task], axis=1)
    return matrices, tasks
