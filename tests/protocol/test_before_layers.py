"""A run finished before the package was split into layers (tests/data/before_layers: the final
model, normalizer and manifest of an embedded-default DDPG run, written by commit acd08d2) keeps
its key, and its files load: they pickle the old module paths (drlbench.sb2, drlbench.models),
which drlbench._moved maps onto the new ones."""

import json
import shutil

import numpy as np
import pandas as pd
import pytest
from helpers import ROOT
from stable_baselines3.common.vec_env import VecNormalize

from drlbench.jobs.train import train
from drlbench.plan import runs
from drlbench.protocol.algorithm_classes import algorithm_class
from drlbench.protocol.models import make_training_env
from drlbench.protocol.sb2.ddpg import DDPG
from drlbench.store.outputs import read_manifest

DATA = ROOT / "tests" / "data" / "before_layers"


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


@pytest.mark.slow
def test_a_checkpoint_written_before_the_layers_resumes_to_the_same_rows(tmp_path):
    # tests/data/before_layers/checkpoint: a tiny DDPG run (Hopper, 512-step epochs, 1536 steps)
    # trained by commit acd08d2, its checkpoint at step 1024 and the rows that run finished with.
    # Its state.pkl pickles drlbench.sb2.ddpg and drlbench.sb2.optim objects.
    source = DATA / "checkpoint"
    spec = json.loads((source / "spec.json").read_text())
    directory = tmp_path / "checkpoints"
    shutil.copytree(source / "epoch-0000001024", directory / "epoch-0000001024")
    shutil.copytree(source / "snapshots", directory / "snapshots")
    out = {name: tmp_path / "out" / file for name, file in runs.OUTPUTS.items()}
    train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    assert read_manifest(out["manifest"])["execution"]["resumed_at"] == [1024]
    for name in ("evaluation", "training_episodes"):
        before, after = pd.read_parquet(source / f"{name}.parquet"), pd.read_parquet(out[name])
        # Exact on the machine that wrote them; other CPUs round the resumed epoch's floats otherwise.
        pd.testing.assert_frame_equal(before, after, check_exact=False, rtol=1e-5)
