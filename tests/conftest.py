import copy
from pathlib import Path

import pytest

from drlbench.config import load_config

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def default_config():
    return load_config(ROOT / "config.yaml")


@pytest.fixture
def config(default_config):
    """A fresh copy of the embedded default, safe to mutate."""
    return copy.deepcopy(default_config)
