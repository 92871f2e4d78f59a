"""The pipeline's software stack: the packages whose versions every run's manifest and the
report record."""

from __future__ import annotations

import functools
import platform
from importlib import metadata

from drlbench.plan.registry import STACK_MODULES

PACKAGES = (
    "torch",
    "stable-baselines3",
    "sb3-contrib",
    "gymnasium",
    "mujoco",
    "pybullet",
    "pybullet-envs-gymnasium",
    "dm-control",
    "shimmy",
    "snakemake",
    "numpy",
    "pandas",
    "pyarrow",
    "scipy",
    "matplotlib",
    "seaborn",
)


def versions() -> dict[str, str]:
    """Python's version and each package's, "not installed" where it is missing."""
    found = {"python": platform.python_version()}
    for package in PACKAGES:
        try:
            found[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            found[package] = "not installed"
    return found


@functools.cache
def _distributions() -> dict[str, list[str]]:
    return metadata.packages_distributions()


def distribution_of(class_path: str) -> str | None:
    """The installed distribution that provides a class's top-level package (None where none does)."""
    names = _distributions().get(class_path.partition(".")[0])
    return names[0] if names else None


def package_of(class_path: str) -> dict[str, str] | None:
    """{name, version} of the distribution a class outside the stack comes from, read from its
    metadata without importing it: part of its runs' identity, so that another version of a
    user's package makes other runs. None for the stack's classes (every manifest records the
    stack's versions). The config check has made sure that a distribution provides it."""
    if class_path.partition(".")[0] in STACK_MODULES:
        return None
    distribution = distribution_of(class_path)
    if distribution is None:  # the config check names this first, with the key
        raise LookupError(f"no installed distribution provides package {class_path.partition('.')[0]!r} of {class_path!r}")
    return {"name": distribution, "version": metadata.version(distribution)}
