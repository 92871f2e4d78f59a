"""Studies are indexes over runs.

A study names environments, algorithms, variants (per environment and algorithm where
`variants_for` says so), seeds, and an epoch length and count. Each combination is a label
(study, library, task, algo, variant, seed); each label maps onto the run that computes it
(drlbench.plan.runs). Two labels with the same resolved configuration map onto one run, and a study
that needs the first epochs of a longer run reads them from it, unless the algorithm's schedule
depends on the total length. The distinct runs, with the union of the evaluation points every
study needs from them, are the training jobs.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from drlbench._moved import identity_name
from drlbench.plan import runs, software
from drlbench.plan.config import epoch_steps_of, resolve_algorithm, seeds_of, variants_of
from drlbench.plan.registry import DEFAULT_POLICY, depends_on_total_steps, policy_type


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
    """The resolved configuration that changes a label's rows (see drlbench.plan.runs), with the
    protocol version from version 2 on (runs.with_protocol_version)."""
    algorithm = resolve_algorithm(config, label.algo, label.variant)
    algorithm["class"] = identity_name(algorithm["class"])  # a moved class keeps the path its finished runs were keyed by
    # The run's threads, at the identity's top level where protocol.threads has always been: an
    # entry that leaves them at protocol.threads keeps its runs' keys.
    threads = algorithm.pop("threads", config["protocol"]["threads"])
    if algorithm.get("policy") == DEFAULT_POLICY:  # named or not, the default keeps the runs' keys
        del algorithm["policy"]
    package = software.package_of(algorithm["class"])
    if package is not None:  # a class from outside the stack: its package's version is part of the identity
        algorithm["package"] = package
    protocol = config["protocol"]
    entry = config["environments"][label.environment]
    evaluation = {"eval_steps": protocol["eval_steps"]}
    if policy_type(algorithm).squashed:
        evaluation["sac_entropy"] = protocol["sac_entropy"]
        if protocol["sac_entropy"] == "squashed":
            evaluation |= {"entropy_samples": protocol["entropy_samples"], "entropy_seed": protocol["entropy_seed"]}
    identity = {
        "environment": {"id": entry["id"], "kwargs": entry["kwargs"], "wrappers": entry["wrappers"]},
        "algorithm": algorithm,
        "evaluation": evaluation,
        "threads": threads,
        "seed": label.seed,
    }
    if depends_on_total_steps(algorithm):
        identity["total_steps"] = study_steps(config, label.study)[1]
    return runs.with_protocol_version(identity)


@dataclass
class Plan:
    """labels: label -> run key; specs: run key -> runs.run_spec (identity and schedule)."""

    labels: dict[Label, str] = field(default_factory=dict)
    specs: dict[str, dict[str, Any]] = field(default_factory=dict)

    def keys_of(self, study: str) -> list[str]:
        """The distinct runs a study reads, in label order."""
        if study not in self._keys:
            self._keys[study] = list(dict.fromkeys(key for label, key in self.labels.items() if label.study == study))
        return self._keys[study]

    def __post_init__(self) -> None:
        self._keys: dict[str, list[str]] = {}

    def index(self, study: str) -> list[dict[str, Any]]:
        """The study's index: one record per label (LABELS), with its run key."""
        return [label.__dict__ | {"run": key} for label, key in self.labels.items() if label.study == study]


def plan_of(config: Mapping[str, Any]) -> Plan:
    """Every label of every study mapped onto its run; every run with its schedule."""
    plan = Plan()
    identities: dict[str, dict[str, Any]] = {}
    requests: dict[str, set[tuple[int, int]]] = {}
    # The seeds of a study's environment, algorithm and variant differ only in the seed: their
    # identity is resolved and hashed once (the seed is not in the digest), not per label.
    first: dict[tuple[str, ...], tuple[dict[str, Any], str]] = {}
    for label in labels_of(config):
        group = (label.study, label.environment, label.algo, label.variant)
        if group not in first:
            identity = identity_of(config, label)
            first[group] = identity, runs.configuration_of(runs.run_key(identity))
        identity, configuration = first[group]
        identity, key = identity | {"seed": label.seed}, f"{configuration}/{label.seed}"
        plan.labels[label] = key
        identities.setdefault(key, identity)
        requests.setdefault(key, set()).add(study_steps(config, label.study))
    for key, identity in identities.items():
        plan.specs[key] = runs.run_spec(key, identity, runs.Schedule.of(sorted(requests[key])))
    return plan
