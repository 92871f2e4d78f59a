"""A run finished before the package was split into layers (tests/data/before_layers: the final
model, normalizer and manifest of an embedded-default DDPG run, written by commit acd08d2) keeps
its key, and its files load: they pickle the old module paths (drlbench.sb2, drlbench.models),
which drlbench._moved maps onto the new ones."""

import json
from pathlib import Path

import numpy as np
from stable_baselines3.common.vec_env import VecNormalize

from drlbench.plan import runs
from drlbench.protocol.models import algorithm_class, make_training_env
from drlbench.protocol.sb2.ddpg import DDPG

DATA = Path(__file__).parent / "data" / "before_layers"


def test_a_finished_run_keeps_its_key():
    manifest = json.loads((DATA / "manifest.json").read_text())
    assert runs.run_key(manifest["identity"]) == manifest["key"] == "Hopper-v4/DDPG-4d9d6d9eeb/0"


def test_a_finished_runs_model_and_normalizer_load_and_act():
    identity = json.loads((DATA / "manifest.json").read_text())["identity"]
    cls = algorithm_class(identity["algorithm"]["class"])
    assert cls is DDPG
    model = cls.load(DATA / "model.zip", device="cpu")
    env = VecNormalize.load(str(DATA / "vecnormalize.pkl"), make_training_env(identity).venv)
    assert type(env).__module__ == "drlbench.protocol.models"  # pickled as drlbench.models.FlooredVecNormalize
    action, _ = model.predict(env.normalize_obs(env.reset()), deterministic=True)
    assert action.shape == (1, 3) and np.isfinite(action).all()
