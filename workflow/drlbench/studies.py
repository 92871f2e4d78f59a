"""Studies are indexes over runs.

A study names environments, algorithms, variants (per environment and algorithm where
`variants_for` says so), seeds, and an epoch length and count. Each combination is a label
(study, library, task, algo, variant, seed); each label maps onto the run that computes it
(drlbench.runs). Two labels with the same resolved configuration map onto one run, and a study
that needs the first epochs of a longer run reads them from it, unless the algorithm's schedule
depends on the total length. The distinct runs, with the union of the evaluation points every
study needs from them, are the training jobs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

import pandas as pd

from drlbench import io, runs
from drlbench.config import LABELS, epoch_steps_of, resolve_algorithm, seeds_of, variants_of
from drlbench.evaluation import EPISODE_COLUMNS
from drlbench.metrics import aggregate
from drlbench.policies import has_sampled_entropy
from drlbench.registry import depends_on_total_steps


@dataclass(frozen=True)
class Label:
    study: str
    library: str
    task: str
    algo: str
    variant: str
    seed: int

    @property
    def environment(self) -> str:
        return f"{self.library}/{self.task}"


def labels_of(config: Mapping[str, Any], study_name: str | None = None) -> list[Label]:
    """Every label of one study (or of all), in config order."""
    labels = []
    for name, study in config["studies"].items():
        if study_name is not None and name != study_name:
            continue
        for env in study["environments"]:
            library, task = env.split("/")
            for algo in study["algorithms"]:
                for variant in variants_of(study, env, algo):
                    labels.extend(Label(name, library, task, algo, variant, seed) for seed in seeds_of(study))
    return labels


def study_steps(config: Mapping[str, Any], study_name: str) -> tuple[int, int]:
    """(epoch_steps, total training steps) of a study."""
    study = config["studies"][study_name]
    epoch_steps = epoch_steps_of(config, study)
    return epoch_steps, study["epochs"] * epoch_steps


def identity_of(config: Mapping[str, Any], label: Label) -> dict[str, Any]:
    """The resolved configuration that changes a label's rows (see drlbench.runs)."""
    algorithm = resolve_algorithm(config, label.algo, label.variant)
    protocol = config["protocol"]
    entry = config["environments"][label.environment]
    evaluation = {"eval_steps": protocol["eval_steps"]}
    if has_sampled_entropy(algorithm["class"]):
        evaluation |= {"entropy_samples": protocol["entropy_samples"], "entropy_seed": protocol["entropy_seed"]}
    identity = {
        "environment": {"id": entry["id"], "wrappers": entry.get("wrappers", [])},
        "algorithm": algorithm,
        "evaluation": evaluation,
        "threads": protocol["threads"],
        "seed": label.seed,
    }
    if depends_on_total_steps(algorithm):
        identity["total_steps"] = study_steps(config, label.study)[1]
    return identity


@dataclass
class Plan:
    """labels: label -> run key; specs: run key -> runs.run_spec (identity and schedule)."""

    labels: dict[Label, str] = field(default_factory=dict)
    specs: dict[str, dict[str, Any]] = field(default_factory=dict)

    def keys_of(self, study: str) -> list[str]:
        """The distinct runs a study reads, in label order."""
        return list(dict.fromkeys(key for label, key in self.labels.items() if label.study == study))

    def index(self, study: str) -> pd.DataFrame:
        """The study's index: one row per label, with its run key."""
        rows = [label.__dict__ | {"run": key} for label, key in self.labels.items() if label.study == study]
        return pd.DataFrame(rows, columns=[*LABELS, "run"])


def plan_of(config: Mapping[str, Any]) -> Plan:
    """Every label of every study mapped onto its run; every run with its schedule."""
    plan = Plan()
    identities: dict[str, dict[str, Any]] = {}
    requests: dict[str, set[tuple[int, int]]] = {}
    for label in labels_of(config):
        identity = identity_of(config, label)
        key = runs.run_key(identity)
        plan.labels[label] = key
        identities.setdefault(key, identity)
        requests.setdefault(key, set()).add(study_steps(config, label.study))
    for key, identity in identities.items():
        plan.specs[key] = runs.run_spec(key, identity, runs.Schedule.of(sorted(requests[key])))
    return plan


def study_rows(index: pd.DataFrame, rows: pd.DataFrame, epoch_steps: int, epochs: int) -> pd.DataFrame:
    """A study's view of its runs' evaluation rows: the rows at its epoch boundaries
    (timesteps = epoch x epoch_steps, epoch 0..epochs), labelled through its index.

    index: (labels..., run); rows: (run, timesteps, ...). Returns labels, run, epoch, timesteps,
    then the rows' other columns; labels whose run has no rows are absent."""
    at_boundary = (rows["timesteps"] % epoch_steps == 0) & (rows["timesteps"] <= epochs * epoch_steps)
    rows = rows[at_boundary]
    labelled = index.merge(rows, on="run", how="inner", validate="many_to_many")
    labelled.insert(len(index.columns), "epoch", (labelled["timesteps"] // epoch_steps).astype("int64"))
    return labelled.sort_values([*LABELS, "epoch"], kind="stable").reset_index(drop=True)


def study_timing(index: pd.DataFrame, timing: pd.DataFrame, epoch_steps: int, epochs: int) -> pd.DataFrame:
    """Per label and epoch: the training time of the epoch (the sum over the run's evaluation
    intervals inside it; NaN at epoch 0) and that boundary's evaluation time.

    timing: (run, timesteps, train_wall_s, train_cpu_s, eval_wall_s, eval_cpu_s, episodes), one
    row per evaluation point of the run, train times for the interval since the previous point."""
    timing = timing[timing["timesteps"] <= epochs * epoch_steps].copy()
    timing["epoch"] = -(-timing["timesteps"] // epoch_steps)  # the epoch an interval ends in
    train = timing.groupby(["run", "epoch"])[["train_wall_s", "train_cpu_s"]].sum(min_count=1).reset_index()
    boundary = timing[timing["timesteps"] % epoch_steps == 0][["run", "epoch", "timesteps", "eval_wall_s", "eval_cpu_s", "episodes"]]
    per_run = boundary.merge(train, on=["run", "epoch"], how="left")
    labelled = index.merge(per_run, on="run", how="inner")
    columns = [*LABELS, "run", "epoch", "timesteps", "train_wall_s", "train_cpu_s", "eval_wall_s", "eval_cpu_s", "episodes"]
    return labelled[columns].sort_values([*LABELS, "epoch"], kind="stable").reset_index(drop=True)


def aggregate_study(
    index_records: list[dict[str, Any]], evaluation: list[str], training: list[str], epoch_steps: int, epochs: int
) -> dict[str, pd.DataFrame]:
    """A study's tables from its runs' files (all of them, or the finished ones): its index with
    a `finished` flag per label, its episodes, their aggregate, and the timing per epoch."""
    index = pd.DataFrame(index_records, columns=[*LABELS, "run"]).astype({"seed": "int64"})
    rows = io.read_tables(evaluation) if evaluation else pd.DataFrame(columns=["run", "timesteps", *EPISODE_COLUMNS])
    timing = io.read_tables(training) if training else pd.DataFrame(
        columns=["run", "timesteps", "train_wall_s", "train_cpu_s", "eval_wall_s", "eval_cpu_s", "episodes"]
    )
    index["finished"] = index["run"].isin(set(rows["run"]))
    episodes = study_rows(index[[*LABELS, "run"]], rows.astype({"timesteps": "int64"}), epoch_steps, epochs)
    return {
        "index": index,
        "episodes": episodes,
        "aggregate": aggregate(episodes),
        "timing": study_timing(index[[*LABELS, "run"]], timing.astype({"timesteps": "int64"}), epoch_steps, epochs),
    }
