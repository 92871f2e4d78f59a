"""Watching a run learn: its TensorBoard event files, read back with TensorBoard's own reader,
hold the evaluation rows' means at each evaluation point's step (float32, as add_scalar stores),
Stable-Baselines3's own scalars and the run's identity; after a SIGKILL and a resume each step
shows once; the curve so far is there for the status command while the run trains."""

import json
import signal
import time

import numpy as np
import pandas as pd
import pytest
from helpers import assert_same_run, outputs, spec_of

from drlbench.jobs import checkpoint_paths, live, train
from drlbench.jobs.resume_check import KILL_DELAY_S, start, wait_for_checkpoint
from drlbench.plan import runs

pytestmark = pytest.mark.slow


def scalars(directory):
    """{tag: [(step, value), ...]} as TensorBoard shows the run in `directory` (its purges applied)."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    accumulator = EventAccumulator(str(directory), size_guidance={"scalars": 0, "tensors": 0})
    accumulator.Reload()
    tags = accumulator.Tags()
    found = {tag: [(event.step, event.value) for event in accumulator.Scalars(tag)] for tag in tags["scalars"]}
    try:
        hparams = set(accumulator.PluginTagToContent("hparams"))
    except KeyError:  # no summary of that plugin
        hparams = set()
    return found, hparams


def assert_curve_is_the_rows(found, evaluation, spec):
    points = runs.Schedule.from_data(spec["schedule"]).points()
    for tag, column in live.EVALUATION_SCALARS.items():
        means = pd.to_numeric(evaluation[column], errors="coerce").astype("float64").groupby(evaluation["timesteps"]).mean()
        if means.isna().all():  # entropy of a deterministic policy
            assert tag not in found
            continue
        assert [step for step, _ in found[tag]] == points, tag
        np.testing.assert_allclose([value for _, value in found[tag]], means.loc[points].to_numpy(), rtol=1e-6, err_msg=tag)
    counts = evaluation.groupby("timesteps").size()
    assert found[live.EPISODES_TAG] == [(step, float(counts.loc[step])) for step in points]


@pytest.mark.parametrize("algo", ["ppo2", "sac"])
def test_the_event_files_hold_the_protocols_numbers_at_each_point_and_sb3s_own(config, tmp_path, algo):
    spec = spec_of(config, "gym/hopper", algo)
    out = outputs(tmp_path)
    train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "checkpoints")
    found, hparams = scalars(tmp_path / "tensorboard")
    assert_curve_is_the_rows(found, pd.read_parquet(out["evaluation"]), spec)
    assert "time/fps" in found and any(tag.startswith("train/") for tag in found)  # SB3's, at its own cadence
    assert "_hparams_/session_start_info" in hparams  # the identity, in the hyperparameters view
    hyper = live.hyperparameters(spec)
    assert hyper["run"] == spec["key"] and hyper["algorithm.class"] == spec["identity"]["algorithm"]["class"] and hyper["seed"] == 0
    assert not (tmp_path / "checkpoints").exists()  # curve.json went with the checkpoints


@pytest.mark.parametrize("algo", ["ppo2", "sac"])
def test_after_a_sigkill_and_a_resume_each_step_shows_once(config, tmp_path, algo):
    spec = spec_of(config, "gym/hopper", algo)
    killed = tmp_path / "killed"
    process = start(spec, killed)
    wait_for_checkpoint(process, killed, timeout=300)
    time.sleep(KILL_DELAY_S)
    process.send_signal(signal.SIGKILL)
    process.wait()
    ((boundary, _),) = checkpoint_paths.finished_checkpoints(killed / "checkpoints")
    curve = live.read_curve(killed / "checkpoints")  # what the status command reads while the run trains
    assert curve["run"] == spec["key"] and curve["points"][0]["timesteps"] == 0 and curve["points"][-1]["timesteps"] >= boundary
    assert curve["total_steps"] == spec["schedule"]["total_steps"]

    train.train(spec, outputs(killed), eval_envs=2, keep_snapshots="all", checkpoint_dir=killed / "checkpoints")
    found, _ = scalars(killed / "tensorboard")
    for tag, values in found.items():
        steps = [step for step, _ in values]
        assert steps == sorted(set(steps)), f"{tag}: {steps}"  # none twice, none going backwards
    assert_curve_is_the_rows(found, pd.read_parquet(outputs(killed)["evaluation"]), spec)
    assert len(list((killed / "tensorboard").glob("events.out.tfevents.*"))) == 2  # one file a process

    plain = outputs(tmp_path / "plain")
    train.train(spec, plain, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "plain" / "checkpoints")
    assert_same_run(spec, plain, outputs(killed))  # the event files changed no row


def test_a_run_trained_from_step_0_starts_its_event_files_anew(config, tmp_path):
    spec = spec_of(config, "gym/hopper", "ppo2")
    stale = tmp_path / "tensorboard" / "events.out.tfevents.0.elsewhere.1.0"
    stale.parent.mkdir()
    stale.write_bytes(b"an earlier run's")
    train.train(spec, outputs(tmp_path), eval_envs=2, keep_snapshots="final", checkpoint_dir=tmp_path / "checkpoints")
    assert not stale.exists() and len(list(stale.parent.glob("events.out.tfevents.*"))) == 1


def test_point_means_leave_out_what_a_deterministic_policy_lacks():
    rows = pd.DataFrame(
        {
            "return": [1.0, 3.0],
            "discounted_return": [0.5, 1.5],
            "length": [10, 30],
            "value_estimate": [2.0, 2.0],
            "entropy": pd.array([None, None], dtype="Float64"),
        }
    )
    assert live.point_means(rows) == {
        "eval/return": 2.0,
        "eval/discounted_return": 1.0,
        "eval/value_estimate": 2.0,
        "eval/length": 20.0,
        "eval/episodes": 2.0,
    }
    assert json.loads(json.dumps(live.hyperparameters({"key": "k", "identity": {"a": {"b": [1, 2]}, "c": None}}))) == {"run": "k", "a.b": "[1, 2]", "c": "null"}
