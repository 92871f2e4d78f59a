"""Training under the protocol: evaluating at the boundaries does not change train_job, a shorter
run is a prefix of a longer one, and a snapshot re-evaluates to the rows training wrote."""

import pandas as pd
import pytest
import torch
from helpers import identity

from drlbench.jobs import snapshots
from drlbench.jobs import train as train_job
from drlbench.plan import runs
from drlbench.plan.runs import Schedule
from drlbench.protocol.algorithm_classes import algorithm_class
from drlbench.store import outputs

pytestmark = pytest.mark.slow

NAMES = tuple(runs.OUTPUTS)


class NoEvaluation:
    """Stands in for the Evaluator: records the points it was called at, runs nothing."""

    def __init__(self, identity, eval_envs):
        self.timing, self.frames = [], []

    def __call__(self, timesteps, policy):
        self.timing.append({"timesteps": timesteps, "eval_wall_s": 0.0, "eval_cpu_s": 0.0, "episodes": 1})
        frame = pd.DataFrame({"timesteps": [timesteps], "return": [0.0]})
        self.frames.append(frame)
        return frame

    def close(self):
        pass


def train(config, algo, directory, total, every, variant="default", keep="all", environment="gym/hopper"):
    run = identity(config, environment, algo, variant)
    spec = runs.run_spec(runs.run_key(run), run, Schedule.of([(every, total)]))
    out = {name: directory / name for name in NAMES}
    train_job.train(spec, out, eval_envs=2, keep_snapshots=keep)
    return out


def tables(out, name="evaluation"):
    return pd.read_parquet(out[name])


@pytest.fixture
def small(config):
    config["protocol"].update(eval_steps=300)
    config["scaling"]["algorithms"]["sac"]["hyperparameters"]["learning_starts"] = 100
    return config


@pytest.mark.parametrize("algo", ["ppo1", "sac"])
def test_evaluation_does_not_perturb_training(small, tmp_path, monkeypatch, algo):
    cls = algorithm_class(identity(small, "gym/hopper", algo)["algorithm"]["class"])  # drlbench.protocol.sb2's
    evaluated = train(small, algo, tmp_path / "evaluated", total=1024, every=512)
    monkeypatch.setattr(train_job, "Evaluator", NoEvaluation)
    plain = train(small, algo, tmp_path / "plain", total=1024, every=512)
    pd.testing.assert_frame_equal(tables(evaluated, "training_episodes"), tables(plain, "training_episodes"))
    a = cls.load(evaluated["final"] / "model.zip").policy.state_dict()
    b = cls.load(plain["final"] / "model.zip").policy.state_dict()
    assert all(torch.equal(a[key], b[key]) for key in a)
    assert tables(plain)["timesteps"].tolist() == [0, 512, 1024]  # the points, 0 first
    timing = tables(evaluated, "training")
    assert timing["timesteps"].tolist() == [0, 512, 1024]
    assert timing["train_cpu_s"].isna().tolist() == [True, False, False]


def test_a_shorter_run_is_a_prefix_of_a_longer_one(small, tmp_path):
    """What lets a study read another's first epochs: trpo's rows do not depend on the length."""
    short = train(small, "trpo", tmp_path / "short", total=1024, every=512)
    long = train(small, "trpo", tmp_path / "long", total=2048, every=512)
    prefix = tables(long)[lambda t: t["timesteps"] <= 1024].drop(columns="run")
    pd.testing.assert_frame_equal(tables(short).drop(columns="run"), prefix)


def test_a_linear_schedule_is_not_a_prefix(small, tmp_path):
    """Why a2c's length is part of its identity: its learning rate anneals over the total."""
    short = train(small, "a2c", tmp_path / "short", total=1024, every=512)
    long = train(small, "a2c", tmp_path / "long", total=2048, every=512)
    after = lambda t: t[t["timesteps"] == 1024]["return"].tolist()
    assert after(tables(short)) != after(tables(long))
    assert tables(short)[lambda t: t["timesteps"] == 0]["return"].tolist() == tables(long)[lambda t: t["timesteps"] == 0]["return"].tolist()


@pytest.mark.parametrize("algo", ["ddpg", "sac", "ppo2"])
def test_snapshots_reevaluate_to_the_rows_training_wrote(small, tmp_path, algo):
    """A snapshot holds the weights (no target networks, no optimizer) and the frozen
    normalization statistics: DDPG has its own floored normalizer, SAC's entropy is sampled
    (the squashed estimate), ppo2 is normalized."""
    small["protocol"]["sac_entropy"] = "squashed"
    out = train(small, algo, tmp_path, total=1024, every=512, variant="normalized" if algo == "ppo2" else "default", keep={"every": 2})
    manifest = outputs.read_manifest(out["manifest"])
    assert sorted(int(t) for t in manifest["snapshot_bytes"]) == [0, 1024]  # every 2nd point and the last
    state = snapshots.load_snapshot(out["snapshots"] / "0000001024.pt")
    assert not any("_target." in name for name in state["policy"])
    assert (state["observation_normalization"] is None) == (algo == "sac")
    again = snapshots.reevaluate(manifest["identity"], out["snapshots"])
    written = tables(out)
    written = written[written["timesteps"].isin([0, 1024])].drop(columns="run").reset_index(drop=True)
    pd.testing.assert_frame_equal(again, written)
