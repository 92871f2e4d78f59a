"""The tests' fixtures: the shipped configurations (helpers.py holds the shared functions)."""

import copy

import pytest
from helpers import ROOT

from drlbench.plan.config import load_config


@pytest.fixture(scope="session")
def default_config():
    return load_config(ROOT / "config.yaml")


@pytest.fixture(scope="session")
def thesis_config():
    return load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")


@pytest.fixture
def config(default_config):
    """A fresh copy of the embedded default, safe to mutate."""
    return copy.deepcopy(default_config)
