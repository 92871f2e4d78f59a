"""The configuration: validation, and its expansion into runs.

A run is one training job: (study, library, task, algo, variant, seed). Its resolved
configuration is the algorithm's registry entry, deep-merged with the scaling overrides (when
enabled) and then the variant's overrides. Nothing in the config is ever evaluated as Python:
classes, schedules, noise and activations are looked up in fixed tables (drlbench.registry).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Mapping

import jsonschema
import yaml

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "config.schema.yaml"

#: The five per-episode metrics of Section 3.1, as columns of the evaluation table.
METRICS = ("discounted_return", "return", "length", "value_estimate", "entropy")


class ConfigError(ValueError):
    """A configuration problem, with the offending key in the message."""


@dataclass(frozen=True)
class Run:
    study: str
    library: str
    task: str
    algo: str
    variant: str
    seed: int

    @property
    def environment(self) -> str:
        return f"{self.library}/{self.task}"

    @property
    def path(self) -> str:
        """Directory of the run under results/runs/, one level per wildcard."""
        return f"{self.study}/{self.library}/{self.task}/{self.algo}/{self.variant}/{self.seed}"


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """Return base updated by override, recursing into mappings (lists and scalars replace)."""
    merged = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def load_config(*paths: str | Path) -> dict[str, Any]:
    """Read YAML files and deep-merge them in order, as `snakemake --configfile` does."""
    config: dict[str, Any] = {}
    for path in paths:
        with open(path) as handle:
            config = deep_merge(config, yaml.safe_load(handle) or {})
    return config


def _key(path: Iterator[Any]) -> str:
    parts = []
    for part in path:
        parts.append(f"[{part}]" if isinstance(part, int) else f".{part}")
    return "".join(parts).lstrip(".") or "<top level>"


def _schema_errors(config: Mapping[str, Any]) -> list[str]:
    with open(SCHEMA_PATH) as handle:
        schema = yaml.safe_load(handle)
    validator = jsonschema.Draft202012Validator(schema)
    messages = []
    for error in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        key = _key(error.absolute_path)
        message = error.message
        if error.validator == "enum":
            message = f"{error.instance!r} is not allowed; allowed values: {error.validator_value}"
        messages.append(f"config key '{key}': {message}")
    return messages


def _unknown(key: str, value: Any, allowed: Any) -> str:
    return f"config key '{key}': unknown {value!r}; allowed values: {sorted(allowed)}"


def seeds_of(study: Mapping[str, Any]) -> list[int]:
    seeds = study["seeds"]
    return list(range(seeds)) if isinstance(seeds, int) else list(seeds)


def resolve_algorithm(config: Mapping[str, Any], algo: str, variant: str) -> dict[str, Any]:
    """The algorithm's registry entry with scaling (if enabled) and the variant merged in."""
    entry = config["algorithms"][algo]
    scaling = config["scaling"]
    if scaling["enabled"]:
        entry = deep_merge(entry, scaling.get("algorithms", {}).get(algo, {}))
    return deep_merge(entry, config["variants"][variant])


def rollout_steps(algorithm: Mapping[str, Any]) -> int | None:
    """Environment steps between two updates, which an epoch must be a multiple of."""
    hyper = algorithm["hyperparameters"]
    from drlbench.registry import is_on_policy  # imports stable_baselines3 lazily

    if is_on_policy(algorithm["class"]):
        return hyper.get("n_steps", 2048) * algorithm["n_envs"]
    return hyper.get("train_freq", 1) * algorithm["n_envs"]


def _semantic_errors(config: Mapping[str, Any]) -> list[str]:
    from drlbench.registry import ALGORITHM_CLASSES

    errors = []
    protocol = config["protocol"]
    for name, algorithm in config["algorithms"].items():
        if algorithm["class"] not in ALGORITHM_CLASSES:
            errors.append(_unknown(f"algorithms.{name}.class", algorithm["class"], ALGORITHM_CLASSES))
    for algo in config["scaling"].get("algorithms", {}):
        if algo not in config["algorithms"]:
            errors.append(_unknown(f"scaling.algorithms.{algo}", algo, config["algorithms"]))
    libraries = {name.split("/")[0] for name in config["environments"]}
    for study_name, study in config["studies"].items():
        for index, env in enumerate(study["environments"]):
            key = f"studies.{study_name}.environments[{index}]"
            if env not in config["environments"]:
                library = env.split("/")[0]
                if library not in libraries:
                    errors.append(_unknown(key, env, [f"{lib}/..." for lib in libraries]) + " (unknown library)")
                else:
                    errors.append(_unknown(key, env, config["environments"]))
        for field, registry in (("algorithms", config["algorithms"]), ("variants", config["variants"])):
            for index, name in enumerate(study[field]):
                if name not in registry:
                    errors.append(_unknown(f"studies.{study_name}.{field}[{index}]", name, registry))
    if errors:
        return errors
    for study_name, study in config["studies"].items():
        for algo in study["algorithms"]:
            for variant in study["variants"]:
                algorithm = resolve_algorithm(config, algo, variant)
                steps = rollout_steps(algorithm)
                if protocol["epoch_steps"] % steps:
                    errors.append(
                        f"config key 'protocol.epoch_steps': {protocol['epoch_steps']} is not a multiple of "
                        f"{algo} ({variant})'s rollout of {steps} steps (n_steps or train_freq times n_envs), "
                        "so epochs would not end on an update boundary"
                    )
    return errors


def check_config(config: Mapping[str, Any]) -> None:
    """Raise ConfigError naming every bad key (schema first, then cross-references)."""
    errors = _schema_errors(config)
    if not errors:
        errors = _semantic_errors(config)
    if errors:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(errors))


def runs_of(config: Mapping[str, Any], study_name: str | None = None) -> list[Run]:
    """Every run of one study (or of all studies), in config order."""
    runs = []
    for name, study in config["studies"].items():
        if study_name is not None and name != study_name:
            continue
        for env in study["environments"]:
            library, task = env.split("/")
            for algo in study["algorithms"]:
                for variant in study["variants"]:
                    for seed in seeds_of(study):
                        runs.append(Run(name, library, task, algo, variant, seed))
    return runs


def run_spec(config: Mapping[str, Any], run: Run) -> dict[str, Any]:
    """Everything a run needs, as plain data: written next to its outputs."""
    return {
        "run": {
            "study": run.study,
            "library": run.library,
            "task": run.task,
            "algo": run.algo,
            "variant": run.variant,
            "seed": run.seed,
        },
        "epochs": config["studies"][run.study]["epochs"],
        "protocol": dict(config["protocol"]),
        "environment": dict(config["environments"][run.environment]),
        "algorithm": resolve_algorithm(config, run.algo, run.variant),
    }
