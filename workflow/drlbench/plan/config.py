"""The configuration: loading, validation, and resolving an algorithm entry.

An algorithm's resolved entry is its registry entry deep-merged with the scaling overrides (when
enabled), then the variant's overrides, then the scaling overrides of that variant. Nothing in
the config is ever evaluated as Python: schedules, noise and activations are looked up in fixed
tables (drlbench.plan.registry), and a class named by its module path is imported, never
evaluated, and accepted only as a subclass of its policy type's Stable-Baselines3 base.
"""

from __future__ import annotations

import copy
import functools
import importlib.util
import math
from collections.abc import Iterator, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from drlbench.plan import software
from drlbench.plan.registry import CLASS_POLICY_TYPES, DEFAULT_POLICY, POLICY_TYPES, REFUSED_CLASSES, STACK_MODULES, class_policy_type, policy_type
from drlbench.plan.thesis import THESIS_LIBRARIES

#: workflow/: the schemas and resources beside the package. The package reads them from its
#: repository, so it runs only installed from a clone in place (`pip install -e .`): check_repository.
WORKFLOW = Path(__file__).resolve().parents[2]
#: The repository: config.yaml, config/ and the Snakefile (what the measuring scripts run).
ROOT = WORKFLOW.parent
SCHEMA_PATH = WORKFLOW / "schemas" / "config.schema.yaml"
#: What the package reads from its repository, beside it: without them nothing can run.
REPOSITORY_FILES = (SCHEMA_PATH, WORKFLOW / "resources")


class RepositoryError(ImportError):
    """The package is not in its repository: the files it reads beside it are missing."""


def check_repository(files: Sequence[Path] = REPOSITORY_FILES) -> None:
    """Raise RepositoryError, naming the missing file and the install that fixes it, where the
    package was installed away from its repository (a wheel, or `pip install .`): it reads
    workflow/schemas/ and workflow/resources/ beside workflow/drlbench/, where only an install in
    place (`pip install -e .`, as the README and envs/benchmark.yaml do) leaves them."""
    missing = [path for path in files if not path.exists()]
    if missing:
        raise RepositoryError(
            f"drlbench reads its repository's files beside the package, and {missing[0]} is not there: the package at "
            f"{Path(__file__).resolve().parents[1]} is not in its repository. Install it in place from a clone of the "
            "repository: `pip install -e .` in the repository's root (README, install)."
        )


check_repository()
#: libyaml's safe loader where PyYAML was built with it: the same data, parsed about 10x faster
#: (every dry run reads the claims file and the schemas).
YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

#: The five per-episode metrics of Section 3.1, as columns of the evaluation table.
METRICS = ("discounted_return", "return", "length", "value_estimate", "entropy")
#: The columns that name a label (a study's view of a run), first in every study table.
LABELS = ("study", "library", "task", "algo", "variant", "seed")
#: The thesis's order of libraries, for figures and tables (drlbench.plan.thesis).
LIBRARY_ORDER = THESIS_LIBRARIES


class ConfigError(ValueError):
    """A configuration problem, with the offending key in the message."""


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
    """Read YAML files and deep-merge them in order, as `snakemake --configfile` does, then fill
    the schema's defaults (fill_defaults) where they make a whole config (every section the
    schema requires). An overlay read alone is returned as written: its filled defaults would
    replace the values of the config it is merged over (an empty `contenders`, say)."""
    config: dict[str, Any] = {}
    for path in paths:
        with open(path) as handle:
            config = deep_merge(config, yaml.load(handle, Loader=YAML_LOADER) or {})
    return fill_defaults(config) if set(_validator().schema["required"]) <= set(config) else config


@functools.cache
def _validator() -> jsonschema.protocols.Validator:
    """The schema's validator that fills defaults as it validates: its `properties` first sets each
    absent property that has a `default:` to a copy of it, then validates them (python-jsonschema's
    FAQ recipe, which Snakemake's validate(config, schema, set_default=True) runs)."""
    with open(SCHEMA_PATH) as handle:
        schema = yaml.load(handle, Loader=YAML_LOADER)
    properties = jsonschema.Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, subschemas, instance, schema):
        if validator.is_type(instance, "object"):
            for name, subschema in subschemas.items():
                if "default" in subschema and name not in instance:
                    instance[name] = copy.deepcopy(subschema["default"])
        yield from properties(validator, subschemas, instance, schema)

    return jsonschema.validators.extend(jsonschema.Draft202012Validator, {"properties": set_defaults})(schema)


def _filled_errors(config: dict[str, Any]) -> list[jsonschema.ValidationError]:
    """What the schema refuses of `config`, its defaults filled in place as it validates, and the
    one default that is not the schema's: a study's title is its name."""
    errors = list(_validator().iter_errors(config))
    studies = config.get("studies")
    if isinstance(studies, dict):
        for name, study in studies.items():
            if isinstance(study, dict):
                study.setdefault("title", name)
    return errors


def fill_defaults(config: dict[str, Any]) -> dict[str, Any]:
    """Fill in, in place and where the key is absent, every default the schema states (its
    `default:` keys: an environment's kwargs and wrappers, a study's variants_for, contenders,
    contrast, note and figures, an algorithm's variants, scaling's overrides, `partial`) and a
    study's title (its name); return the config. Any part of a config may be filled (a rule's
    params hold a few sections), and an invalid one as far as it goes: check_config reports what
    is wrong. Idempotent. What depends on another key is never filled (an overlay merged after
    loading would not reach it): a study's epoch_steps (epoch_steps_of), an entry's threads,
    scale_like and policy, figures.groups, select_studies."""
    _filled_errors(config)
    return config


def with_defaults(config: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of (part of) a config with its defaults filled: what a rule's script reads, whose
    params hold the config as written (workflow/rules/common.smk, config_read_by)."""
    return fill_defaults(copy.deepcopy(dict(config)))


def _key(path: Iterator[Any]) -> str:
    parts = []
    for part in path:
        parts.append(f"[{part}]" if isinstance(part, int) else f".{part}")
    return "".join(parts).lstrip(".") or "<top level>"


#: Keys a configuration may still carry from before a rename: the schema refuses them, and the
#: message says what replaced them.
RENAMED_KEYS = {
    ("statistics", "last_epochs"): "statistics.last_epochs, one k for every study, was replaced by statistics.last_fraction, "
    "a fraction of each study's epochs: its later epochs are its last max(1, round(last_fraction x epochs)); the thesis's 10 of 100 is 0.1",
}


#: Constructor arguments that are not hyperparameters: the protocol passes each (models.build_model),
#: and the message says where it is set instead ({key}: the entry's config key).
NOT_HYPERPARAMETERS = {
    "policy": f"the policy is not a hyperparameter: set it as {{key}}.policy (default {DEFAULT_POLICY})",
    "env": "the environment is not a hyperparameter: it is an entry of the `environments` section, and a study's `environments` name those it runs",
    "seed": "the seed is not a hyperparameter: a study's `seeds` give each run its seed",
    "device": "the device is not a hyperparameter: every run is on the CPU, as the protocol sets",
}


def _misplaced_errors(config: Mapping[str, Any]) -> list[str]:
    """policy, env, seed or device among an entry's hyperparameters, each with where it belongs."""
    try:
        entries = list(_entries_with_class(config))
    except (KeyError, AttributeError, TypeError):  # a malformed section: the schema's messages name it
        return []
    return [
        f"config key '{key}.hyperparameters.{name}': {NOT_HYPERPARAMETERS[name].format(key=key)}"
        for key, entry in entries
        if isinstance(entry, Mapping) and isinstance(entry.get("hyperparameters"), Mapping)
        for name in entry["hyperparameters"]
        if name in NOT_HYPERPARAMETERS
    ]


def _schema_errors(config: dict[str, Any]) -> list[str]:
    """What the schema refuses, each naming its key; fills the defaults as it validates."""
    messages = []
    for error in sorted(_filled_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        key = _key(error.absolute_path)
        message = error.message
        if error.validator == "enum":
            message = f"{error.instance!r} is not allowed; allowed values: {error.validator_value}"
        if error.validator == "type" and error.validator_value == "boolean" and isinstance(error.instance, str):
            message += f" (Snakemake's --config reads only True and False as booleans: {key}=True)"
        if error.validator == "additionalProperties" and isinstance(error.instance, Mapping):
            path = tuple(map(str, error.absolute_path))
            message += "".join(f"; {hint}" for (*parent, name), hint in RENAMED_KEYS.items() if tuple(parent) == path and name in error.instance)
        messages.append(f"config key '{key}': {message}")
    return messages + _misplaced_errors(config)


def _unknown(key: str, value: Any, allowed: Any) -> str:
    return f"config key '{key}': unknown {value!r}; allowed values: {sorted(allowed)}"


def seeds_of(study: Mapping[str, Any]) -> list[int]:
    seeds = study["seeds"]
    return list(range(seeds)) if isinstance(seeds, int) else list(seeds)


def epoch_steps_of(config: Mapping[str, Any], study: Mapping[str, Any]) -> int:
    """A study's epoch length: its own `epoch_steps`, else the protocol's (never filled in: an
    overlay that changes protocol.epoch_steps changes every study that states none)."""
    return study.get("epoch_steps", config["protocol"]["epoch_steps"])


def last_k_of(config: Mapping[str, Any], study: Mapping[str, Any]) -> int:
    """k of a study's "later epochs": its last max(1, round(statistics.last_fraction x epochs))
    epochs, halves rounded up, in exact arithmetic on the fraction as written (0.1 of the thesis's
    100 epochs: 10; of 350: 35)."""
    scaled = Fraction(str(config["statistics"]["last_fraction"])) * study["epochs"]
    return max(1, math.floor(scaled + Fraction(1, 2)))


def last_k_epochs(epoch: int, last_k: int) -> list[int]:
    """The later epochs' window ending at `epoch`: its last `last_k` epochs of training (epoch 0,
    before training, never counts). The comparisons and the claims read this one window."""
    return list(range(max(1, epoch - last_k + 1), epoch + 1))


def variants_of(study: Mapping[str, Any], environment: str, algo: str) -> list[str]:
    """The variants a study runs for one environment and algorithm: `variants_for` where it
    names them, else the study's `variants`."""
    return study["variants_for"].get(environment, {}).get(algo, study["variants"])


def resolve_algorithm(config: Mapping[str, Any], algo: str, variant: str) -> dict[str, Any]:
    """The algorithm's registry entry with scaling (if enabled), the variant, and the entry's own
    overrides for that variant merged in. An entry's `scale_like: other` takes other's scaling
    overrides instead of its own; it says how to scale, not what runs, so it leaves the entry."""
    entry = dict(config["algorithms"][algo])
    own = entry.pop("variants").get(variant, {})
    scaled_as = entry.pop("scale_like", algo)
    scaling = config["scaling"]
    if scaling["enabled"]:
        entry = deep_merge(entry, scaling["algorithms"].get(scaled_as, {}))
    entry = deep_merge(deep_merge(entry, config["variants"][variant]), own)
    if scaling["enabled"]:
        entry = deep_merge(entry, scaling["variants"].get(variant, {}))
    return entry


def rollout_steps(algorithm: Mapping[str, Any]) -> int | None:
    """Environment steps between two updates, which an epoch must be a multiple of; None where
    the entry does not state its n_steps (on-policy) or train_freq (off-policy): the plan reads no
    class's defaults (that would import torch), so the check asks for the value to be stated."""
    value = algorithm["hyperparameters"].get("n_steps" if policy_type(algorithm).on_policy else "train_freq")
    return None if value is None else value * algorithm["n_envs"]


def selected_studies(config: Mapping[str, Any]) -> dict[str, Any]:
    """The studies to run: those `select_studies` names (a config overlay cannot delete a study,
    so selecting is how one runs alone), else all (a default of every study there is when asked,
    never filled: an overlay may add studies)."""
    names = config.get("select_studies", list(config["studies"]))
    return {name: config["studies"][name] for name in names}


def _entries_with_class(config: Mapping[str, Any]) -> Iterator[tuple[str, Mapping[str, Any]]]:
    """(key, entry) for every algorithm entry and override, each of which may name a class."""
    for name, algorithm in config["algorithms"].items():
        yield f"algorithms.{name}", algorithm
        for variant, override in algorithm["variants"].items():
            yield f"algorithms.{name}.variants.{variant}", override
    yield from ((f"variants.{name}", override) for name, override in config["variants"].items())
    for field in ("algorithms", "variants"):
        yield from ((f"scaling.{field}.{name}", override) for name, override in config["scaling"][field].items())


def _class_errors(key: str, entry: Mapping[str, Any]) -> list[str]:
    """A class is named by its module path, found without importing it (the full check, which
    imports it, runs before the first training job: drlbench.protocol.algorithm_classes.check_algorithms)."""
    errors = []
    name = entry.get("class")
    if name is not None:
        package = name.partition(".")[0]
        if importlib.util.find_spec(package) is None:
            errors.append(f"config key '{key}.class': {name!r}: no module {package!r} is installed here (install the package that defines the class)")
        elif package not in STACK_MODULES and software.distribution_of(name) is None:
            errors.append(
                f"config key '{key}.class': {name!r}: no installed distribution provides package {package!r}, so its runs could not "
                "record its version; install it as a package (pip install -e DIR for one of your own)"
            )
        if name in REFUSED_CLASSES:
            errors.append(f"config key '{key}.class': {name} cannot run through the protocol: {REFUSED_CLASSES[name]}")
        elif class_policy_type(name) is None and "policy_type" not in entry:
            errors.append(
                f"config key '{key}.class': {name!r} is not a class of the registry's table ({sorted(CLASS_POLICY_TYPES)}); "
                f"for a class of your own, state its policy_type, one of {sorted(POLICY_TYPES)}: what its value estimate and entropy are"
            )
    stated = entry.get("policy_type")
    if stated is not None and stated not in POLICY_TYPES:
        errors.append(_unknown(f"{key}.policy_type", stated, POLICY_TYPES))
    elif stated is not None and name is not None and class_policy_type(name) not in (None, stated):
        errors.append(f"config key '{key}.policy_type': {stated!r}, but {name} is of policy type {class_policy_type(name)!r}")
    return errors


def _names_errors(config: Mapping[str, Any]) -> list[str]:
    errors = []
    low, high = config["statistics"]["run_percentiles"]
    if low >= high:
        errors.append(f"config key 'statistics.run_percentiles': {low} is not below {high}")
    if config["statistics"]["published_study"] not in config["studies"]:
        errors.append(_unknown("statistics.published_study", config["statistics"]["published_study"], config["studies"]))
    for index, name in enumerate(config.get("select_studies", [])):
        if name not in config["studies"]:
            errors.append(_unknown(f"select_studies[{index}]", name, config["studies"]))
    for key, entry in _entries_with_class(config):
        errors.extend(_class_errors(key, entry))
    for name, algorithm in config["algorithms"].items():
        for variant in algorithm["variants"]:
            if variant not in config["variants"]:
                errors.append(_unknown(f"algorithms.{name}.variants.{variant}", variant, config["variants"]))
        like = algorithm.get("scale_like")
        if like is not None and (like not in config["algorithms"] or like == name):
            allowed = [other for other in config["algorithms"] if other != name]
            errors.append(_unknown(f"algorithms.{name}.scale_like", like, allowed) + " (another algorithm, whose scaling.algorithms overrides it takes)")
    for field, registry in (("algorithms", config["algorithms"]), ("variants", config["variants"])):
        for name in config["scaling"][field]:
            if name not in registry:
                errors.append(_unknown(f"scaling.{field}.{name}", name, registry))
    libraries = {name.split("/")[0] for name in config["environments"]}
    for study_name, study in config["studies"].items():
        prefix = f"studies.{study_name}"
        for index, env in enumerate(study["environments"]):
            if env not in config["environments"]:
                if env.split("/")[0] not in libraries:
                    errors.append(_unknown(f"{prefix}.environments[{index}]", env, [f"{lib}/..." for lib in libraries]) + " (unknown library)")
                else:
                    errors.append(_unknown(f"{prefix}.environments[{index}]", env, config["environments"]))
        for field, registry in (("algorithms", config["algorithms"]), ("variants", config["variants"])):
            for index, name in enumerate(study[field]):
                if name not in registry:
                    errors.append(_unknown(f"{prefix}.{field}[{index}]", name, registry))
        for index, algo in enumerate(study["contenders"]):
            if algo not in study["algorithms"]:
                errors.append(_unknown(f"{prefix}.contenders[{index}]", algo, study["algorithms"]))
        if len(study["contrast"]) == 1:
            errors.append(f"config key '{prefix}.contrast': {study['contrast']}: name two of the study's variants (first - second), or none")
        for index, variant in enumerate(study["contrast"]):
            if variant not in study["variants"]:
                errors.append(_unknown(f"{prefix}.contrast[{index}]", variant, study["variants"]))
        for env, by_algo in study["variants_for"].items():
            if env not in config["environments"]:  # registered but not studied: unused
                errors.append(_unknown(f"{prefix}.variants_for.{env}", env, config["environments"]))
            for algo, variants in by_algo.items():
                if algo not in config["algorithms"]:  # registered but not studied: unused
                    errors.append(_unknown(f"{prefix}.variants_for.{env}.{algo}", algo, config["algorithms"]))
                for index, variant in enumerate(variants):
                    if variant not in config["variants"]:
                        errors.append(_unknown(f"{prefix}.variants_for.{env}.{algo}[{index}]", variant, config["variants"]))
        for env in study["environments"]:
            if env in config["environments"] and env not in config["statistics"]["reference_scores"]:
                errors.append(
                    f"config key 'statistics.reference_scores.{env}': no entry for {env} (study {study_name}), the score that "
                    "normalizes to 1 in the aggregates across tasks; add one: statistics: {reference_scores: "
                    f"{{{env}: {{score: <a published return on this task>, source: <where it is published>}}}}}}"
                )
        for group, algos in study["figures"].get("groups", {}).items():
            for index, algo in enumerate(algos):
                if algo not in config["algorithms"]:  # registered but not studied: left out of the figure
                    errors.append(_unknown(f"{prefix}.figures.groups.{group}[{index}]", algo, config["algorithms"]))
    return errors


def _divisibility_errors(config: Mapping[str, Any]) -> list[str]:
    # The studies that run: a preset that selects its own may change the protocol's epoch under the others.
    return [error for study_name in selected_studies(config) for error in study_step_errors(config, study_name)]


def study_step_errors(config: Mapping[str, Any], study_name: str) -> list[str]:
    """Why a study's epochs would not end on its algorithms' update boundaries, each naming the
    values to change (none: it can run)."""
    errors = []
    study = config["studies"][study_name]
    epoch_steps = epoch_steps_of(config, study)
    key = f"studies.{study_name}.epoch_steps" if "epoch_steps" in study else "protocol.epoch_steps"
    checked = set()
    for env in study["environments"]:
        for algo in study["algorithms"]:
            for variant in variants_of(study, env, algo):
                if (algo, variant) in checked:
                    continue
                checked.add((algo, variant))
                algorithm = resolve_algorithm(config, algo, variant)
                steps = rollout_steps(algorithm)
                name = "n_steps" if policy_type(algorithm).on_policy else "train_freq"
                if steps is None:
                    errors.append(
                        f"config key 'algorithms.{algo}.hyperparameters': {algo} ({variant}) states neither n_steps (on-policy) "
                        "nor train_freq (off-policy); state it, so that every epoch can be checked to end on an update boundary"
                    )
                elif epoch_steps % steps:
                    multiple = steps * -(-epoch_steps // steps)
                    errors.append(
                        f"config key '{key}': {epoch_steps} (study {study_name}) is not a multiple of "
                        f"{algo} ({variant})'s rollout of {steps} steps ({name} x n_envs), so epochs would not end on an update "
                        f"boundary: set {key} to a multiple of {steps} (such as {multiple}), or {algo}'s {name} to a divisor of {epoch_steps} "
                        f"(algorithms.{algo}.hyperparameters.{name})"
                    )
    return errors


def _cluster_errors(cluster: Mapping[str, Any]) -> list[str]:
    """An allocation must leave time to train between its start and the stop before its end."""
    if cluster["stop_before"] >= cluster["max_runtime"]:
        return [
            f"config key 'cluster.stop_before': {cluster['stop_before']} minutes is not less than cluster.max_runtime "
            f"({cluster['max_runtime']} minutes): every allocation would stop before it trains"
        ]
    return []


def check_config(config: dict[str, Any]) -> None:
    """Raise ConfigError naming every bad key (schema first, then cross-references, then step
    counts). Fills the defaults in place as it validates (fill_defaults), as Snakemake's
    validate(config, schema, set_default=True) does: a config built or merged after loading is
    complete once checked."""
    errors = _schema_errors(config) or _names_errors(config) or _divisibility_errors(config) or _cluster_errors(config["cluster"])
    if errors:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(errors))


def spans(numbers: Sequence[int]) -> str:
    """Sorted integers as ranges, for messages and captions: [0, 1, 2, 5] -> '0-2, 5'."""
    runs: list[list[int]] = []
    for n in numbers:
        if runs and n == runs[-1][1] + 1:
            runs[-1][1] = n
        else:
            runs.append([n, n])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in runs)
