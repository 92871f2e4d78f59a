"""The algorithm classes a config names by module path, and the values their models run with.

A class is imported by its path, never evaluated, and accepted only as a subclass of
Stable-Baselines3's `BaseAlgorithm` and of its policy type's base (drlbench.plan.registry), and
not of a class the registry refuses. Its policy is a name of the class's `policy_aliases` or a
policy class by its path, imported alike. Looking one up imports its library (and torch): the
plan reads none of this."""

from __future__ import annotations

import functools
import importlib
import inspect
from collections.abc import Iterator, Mapping
from importlib import metadata
from typing import Any

from drlbench.plan import software
from drlbench.plan.registry import DEFAULT_POLICY, POLICY_TYPES, REFUSED_CLASSES, policy_type_name


class AlgorithmClassError(ValueError):
    """A class that cannot be imported, or is not what its entry says; the message names it."""


def _import(path: str, what: str = "algorithm class") -> Any:
    module, _, name = path.rpartition(".")
    try:
        imported = importlib.import_module(module)
    except ModuleNotFoundError as error:
        raise AlgorithmClassError(f"{what} {path!r}: module {error.name!r} is not installed on this machine ({error})") from error
    try:
        return getattr(imported, name)
    except AttributeError:
        raise AlgorithmClassError(f"{what} {path!r}: module {module!r} has no {name!r}") from None


def _name(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def policy_of(algorithm: Mapping[str, Any]) -> str | type:
    """The policy a model of this resolved entry is built with: a name of its class's
    policy_aliases as it stands, or the class a module path names, imported."""
    policy = algorithm.get("policy", DEFAULT_POLICY)
    return _import(policy, "policy class") if "." in policy else policy


def accepted_policy(cls: type) -> type:
    """The policy class every policy of `cls` derives from: the nearest common base of its
    policy_aliases' classes (SAC's SACPolicy, RecurrentPPO's RecurrentActorCriticPolicy)."""
    from stable_baselines3.common.policies import BasePolicy

    aliases = list(cls.policy_aliases.values())
    if not aliases:
        return BasePolicy
    return next(base for base in aliases[0].__mro__ if all(issubclass(alias, base) for alias in aliases))


def _reads_dicts(policy: type) -> bool:
    """Whether a policy reads dict observations (MultiInputPolicy's CombinedExtractor)."""
    from stable_baselines3.common.torch_layers import CombinedExtractor

    parameter = inspect.signature(policy.__init__).parameters.get("features_extractor_class")
    return parameter is not None and parameter.default is CombinedExtractor


def _policy_errors(key: str, where: str, cls: type, algorithm: Mapping[str, Any]) -> Iterator[str]:
    """The entry's policy against what its class accepts."""
    policy = algorithm.get("policy", DEFAULT_POLICY)
    at = f"config key '{key}.policy'{where}: {policy!r}{' (the default)' if 'policy' not in algorithm else ''}"
    accepted = accepted_policy(cls)
    if "." not in policy:
        if policy not in cls.policy_aliases:
            yield (
                f"{at} is not a policy {algorithm['class']} takes; it takes: {', '.join(cls.policy_aliases)}, "
                f"or a subclass of {_name(accepted)} by its module path"
            )
            return
        policy_class = cls.policy_aliases[policy]
    else:
        try:
            policy_class = _import(policy, "policy class")
        except AlgorithmClassError as error:
            yield f"config key '{key}.policy'{where}: {error}"
            return
        if not (isinstance(policy_class, type) and issubclass(policy_class, accepted)):
            yield f"{at} is not a subclass of {_name(accepted)}, the policy {algorithm['class']} builds"
            return
    if _reads_dicts(policy_class):
        # The evaluation batches flat arrays, and every environment entry gives them (dm_control's flattened).
        yield f"{at} reads dict observations (CombinedExtractor); the protocol's environments and its evaluation give flat arrays"


@functools.cache
def algorithm_class(path: str) -> type:
    """The class a config's `class` names, checked to be a BaseAlgorithm subclass."""
    from stable_baselines3.common.base_class import BaseAlgorithm

    cls = _import(path)
    if not (isinstance(cls, type) and issubclass(cls, BaseAlgorithm)):
        raise AlgorithmClassError(f"algorithm class {path!r} is not a subclass of stable_baselines3's BaseAlgorithm")
    return cls


def constructor_parameters(cls: type) -> dict[str, inspect.Parameter]:
    """The keyword arguments `cls(...)` takes: its __init__'s, and its bases' through **kwargs."""
    found: dict[str, inspect.Parameter] = {}
    for klass in cls.__mro__:
        if "__init__" not in vars(klass):
            continue
        parameters = inspect.signature(klass.__init__).parameters
        for name, parameter in parameters.items():
            if parameter.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY) and name != "self":
                found.setdefault(name, parameter)
        if not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values()):
            break
    return found


def hyperparameter(algorithm: Mapping[str, Any], name: str) -> Any:
    """The value a model of this resolved algorithm entry runs with: the config's, else the
    class's own default (read off its signature, never a default of ours)."""
    if name in algorithm["hyperparameters"]:
        return algorithm["hyperparameters"][name]
    parameter = constructor_parameters(algorithm_class(algorithm["class"])).get(name)
    if parameter is not None and parameter.default is not inspect.Parameter.empty:
        return parameter.default
    raise KeyError(f"{algorithm['class']} has no hyperparameter {name!r}")


def check_installed_package(algorithm: Mapping[str, Any]) -> None:
    """On the machine that runs a job: the class's package at the version, and for one installed
    from source with the source digest (drlbench.plan.software.package_of), its identity names."""
    recorded = algorithm.get("package")
    if recorded is None:
        return
    try:
        installed = metadata.version(recorded["name"])
    except metadata.PackageNotFoundError:
        raise AlgorithmClassError(f"algorithm class {algorithm['class']!r}: package {recorded['name']!r} is not installed on this machine") from None
    if installed != recorded["version"]:
        raise AlgorithmClassError(
            f"algorithm class {algorithm['class']!r}: the run's identity names {recorded['name']} {recorded['version']}, but this machine has {installed}"
        )
    if "source" in recorded and (here := software.source_digest(recorded["name"], algorithm["class"].partition(".")[0])) != recorded["source"]:
        raise AlgorithmClassError(
            f"algorithm class {algorithm['class']!r}: the run's identity names {recorded['name']}'s source {recorded['source'][:12]}..., but its source "
            f"on this machine is {here[:12]}... (edited since the run was planned, or another copy): plan again, so that the edit makes new runs"
        )


def entry_errors(key: str, algorithm: Mapping[str, Any], variant: str = "default") -> Iterator[str]:
    """What is wrong with one resolved entry (config key `key`, as `variant` resolves it),
    importing its class: the class (not a refused one), its policy type's base, its policy, and
    every hyperparameter against the constructor's arguments."""
    where = "" if variant == "default" else f" (variant {variant})"
    try:
        cls = algorithm_class(algorithm["class"])
    except AlgorithmClassError as error:
        yield f"config key '{key}.class'{where}: {error}"
        return
    for refused, reason in REFUSED_CLASSES.items():
        try:
            refused_class = _import(refused)
        except AlgorithmClassError:  # its library is not installed, so neither is a subclass
            continue
        if issubclass(cls, refused_class):
            through = "" if cls is refused_class else f" (a subclass of {refused})"
            yield f"config key '{key}.class'{where}: {algorithm['class']}{through} cannot run through the protocol: {reason}"
            return
    type_name = policy_type_name(algorithm)
    base_path = POLICY_TYPES[type_name].base
    base = _import(base_path)
    if not issubclass(cls, base):
        yield f"config key '{key}.class'{where}: {algorithm['class']} is of policy type {type_name!r}, whose algorithms derive from {base_path}; it does not"
    for other, entry in POLICY_TYPES.items():  # a type within this one (RecurrentPPO is an OnPolicyAlgorithm): its view
        narrower = _import(entry.base)
        if other != type_name and narrower is not base and issubclass(narrower, base) and issubclass(cls, narrower):
            yield f"config key '{key}.policy_type'{where}: {algorithm['class']} derives from {entry.base}, whose policy type is {other!r}; state that one"
    yield from _policy_errors(key, where, cls, algorithm)
    accepted = constructor_parameters(cls)
    for name in algorithm["hyperparameters"]:
        if name not in accepted:
            yield (
                f"config key '{key}.hyperparameters.{name}'{where}: {algorithm['class']}'s constructor takes no {name!r}; "
                f"it takes: {', '.join(n for n in accepted if n not in ('policy', 'env'))}"
            )


def check_algorithms(entries: Mapping[tuple[str, str], Mapping[str, Any]]) -> None:
    """Raise AlgorithmClassError naming every bad entry; entries: (algo, variant) -> resolved
    entry. Run before the first training job (the train rule's onstart)."""
    errors = [error for (algo, variant), entry in entries.items() for error in entry_errors(f"algorithms.{algo}", entry, variant)]
    if errors:
        raise AlgorithmClassError("invalid algorithm entries:\n  " + "\n  ".join(errors))
