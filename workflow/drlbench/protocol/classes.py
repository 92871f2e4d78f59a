"""The algorithm classes of the registry, and the values their models run with, looked up without
importing them (and torch) until a value is not in the config."""

from __future__ import annotations

import functools
import importlib
import inspect
from collections.abc import Mapping
from typing import Any

from drlbench.plan.registry import ALGORITHM_CLASSES


@functools.cache
def algorithm_class(name: str) -> type:
    if name not in ALGORITHM_CLASSES:
        raise ValueError(f"unknown algorithm class {name!r}; allowed: {list(ALGORITHM_CLASSES)}")
    module, _, cls = name.rpartition(".")
    return getattr(importlib.import_module(module), cls)


def hyperparameter(algorithm: Mapping[str, Any], name: str) -> Any:
    """The value a model of this resolved algorithm entry runs with: the config's, else the
    class's own default (read off its signature, never a default of ours)."""
    if name in algorithm["hyperparameters"]:
        return algorithm["hyperparameters"][name]
    cls = algorithm_class(algorithm["class"])
    for klass in cls.__mro__:
        if "__init__" in vars(klass):
            parameter = inspect.signature(klass.__init__).parameters.get(name)
            if parameter is not None and parameter.default is not inspect.Parameter.empty:
                return parameter.default
    raise KeyError(f"{algorithm['class']} has no hyperparameter {name!r}")
