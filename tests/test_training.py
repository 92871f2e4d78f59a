"""Training under the protocol: evaluating at the epoch boundaries does not change training."""

import pandas as pd
import pytest
import torch
from stable_baselines3 import PPO, SAC

from drlbench import training
from drlbench.config import Run, run_spec


class NoEvaluation:
    """Stands in for the Evaluator: records the epochs it was called at, runs nothing."""

    def __init__(self, spec):
        self.timing, self.epochs = [], []

    def __call__(self, epoch, policy):
        self.epochs.append(epoch)
        self.timing.append({"epoch": epoch, "timesteps": 0, "eval_wall_s": 0.0, "eval_cpu_s": 0.0, "episodes": 1})
        return pd.DataFrame({"return": [0.0]})

    def episodes(self):
        return pd.DataFrame({"epoch": self.epochs})

    def close(self):
        pass


def run(config, algo, directory):
    spec = run_spec(config, Run("general", "gym", "hopper", algo, "default", 0))
    names = ("snapshots", "final", "hyperparameters", "training", "training_episodes", "evaluation")
    out = {name: directory / name for name in names}
    training.train(spec, out, threads=1)
    return out


@pytest.mark.parametrize("algo, cls", [("ppo1", PPO), ("sac", SAC)])
def test_evaluation_does_not_perturb_training(config, tmp_path, monkeypatch, algo, cls):
    config["protocol"].update(epoch_steps=512, eval_steps=300)
    config["studies"]["general"]["epochs"] = 2
    config["scaling"]["algorithms"]["sac"]["hyperparameters"]["learning_starts"] = 100
    evaluated = run(config, algo, tmp_path / "evaluated")
    monkeypatch.setattr(training, "Evaluator", NoEvaluation)
    plain = run(config, algo, tmp_path / "plain")
    pd.testing.assert_frame_equal(
        pd.read_parquet(evaluated["training_episodes"]), pd.read_parquet(plain["training_episodes"])
    )
    a = cls.load(evaluated["final"] / "model.zip").policy.state_dict()
    b = cls.load(plain["final"] / "model.zip").policy.state_dict()
    assert all(torch.equal(a[key], b[key]) for key in a)
    assert pd.read_parquet(plain["evaluation"])["epoch"].tolist() == [0, 1, 2]  # boundaries, epoch 0 first
    timing = pd.read_parquet(evaluated["training"])
    assert timing["timesteps"].tolist() == [0, 512, 1024]
    assert timing["train_cpu_s"].isna().tolist() == [True, False, False]
