"""The pipeline's software stack: the packages whose versions every run's manifest and the
report record."""

from __future__ import annotations

import platform
from importlib import metadata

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
