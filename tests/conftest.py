import copy
from pathlib import Path

import pytest

from drlbench.config import load_config
from drlbench.studies import Label, identity_of

ROOT = Path(__file__).resolve().parent.parent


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


def identity(config, environment, algo, variant="default", seed=0, study="general"):
    """The identity of one label of `study` (which need not list it)."""
    library, task = environment.split("/")
    return identity_of(config, Label(study, library, task, algo, variant, seed))
