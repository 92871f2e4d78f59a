"""Resume, exactly: a run killed at any moment and started again ends with the rows and
parameters of a run that was never interrupted, in each library, on- and off-policy, with
observation normalization on. The kill is a real SIGKILL (or SIGTERM) of a training process."""

import json
import os
import signal
import time

import numpy as np
import pytest
from helpers import assert_same_run, die_after_the_first_checkpoint, outputs, spec_of

from drlbench.jobs import checkpoint_paths, checkpoints, train
from drlbench.jobs.resume_check import KILL_DELAY_S, start, wait_for_checkpoint
from drlbench.plan import runs
from drlbench.store.outputs import read_manifest

pytestmark = pytest.mark.slow


def steps_into_episode(path, spec):
    """How many steps the first training environment's episode had run at a checkpoint (its
    Monitor's reward list): more than 0 means the resume continues an episode."""
    state = checkpoints.read(path, {"run": spec["key"], "spec": runs.spec_digest(spec)})
    kind, rewards = state["objects"]["env0.wrapper0"]["rewards"]  # make_vec_env's Monitor, outermost
    return len(rewards)


@pytest.mark.parametrize("environment", ["gym/hopper", "pybullet/hopper", "dmc/cheetah"])
@pytest.mark.parametrize("algo", ["ppo2", "sac"])
def test_a_run_killed_with_sigkill_resumes_exactly(config, tmp_path, environment, algo):
    killed_and_resumed(spec_of(config, environment, algo), tmp_path)


@pytest.mark.parametrize("algo", ["tqc", "crossq"])
def test_a_contender_killed_with_sigkill_resumes_exactly(config, tmp_path, algo):
    """The contenders' classes, from their config entries alone (TQC's quantile critics and
    target; CrossQ's batch renormalization statistics and policy delay), on smaller networks."""
    spec = spec_of(config, "gym/hopper", algo)
    spec["identity"]["algorithm"]["hyperparameters"]["policy_kwargs"]["net_arch"] = {"pi": [64, 64], "qf": [64, 64]}
    spec["identity"]["evaluation"]["eval_steps"] = 1000  # CrossQ stands longer than 300 steps within 1024: a whole episode must fit
    killed_and_resumed(spec, tmp_path)


def test_recurrent_ppo_killed_with_sigkill_resumes_exactly(config, tmp_path):
    """RecurrentPPO: the training environments' LSTM states between two rollouts, which SB3's own
    save leaves out, are in the checkpoint (without them the resumed rollout starts from zero)."""
    spec = spec_of(config, "gym/hopper", "recurrent_ppo")
    spec["identity"]["algorithm"]["hyperparameters"]["policy_kwargs"] = {"lstm_hidden_size": 32, "net_arch": [32]}
    killed_and_resumed(spec, tmp_path)


def killed_and_resumed(spec, tmp_path):
    plain = outputs(tmp_path / "plain")
    train.train(spec, plain, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "plain" / "checkpoints")
    assert not (tmp_path / "plain" / "checkpoints").exists()  # removed once the run is complete

    killed = tmp_path / "killed"
    process = start(spec, killed)
    wait_for_checkpoint(process, killed, timeout=300)
    time.sleep(KILL_DELAY_S)
    process.send_signal(signal.SIGKILL)
    assert process.wait() == -signal.SIGKILL
    assert not any(path.exists() for name, path in outputs(killed).items() if name != "snapshots")
    ((boundary, path),) = checkpoint_paths.finished_checkpoints(killed / "checkpoints")  # only the latest is kept
    assert steps_into_episode(path, spec) > 0

    train.train(spec, outputs(killed), eval_envs=2, keep_snapshots="all", checkpoint_dir=killed / "checkpoints")
    assert_same_run(spec, plain, outputs(killed))
    assert not (killed / "checkpoints").exists()
    assert read_manifest(outputs(killed)["manifest"])["execution"]["resumed_at"] == [boundary]


def test_sigterm_stops_at_once_and_leaves_a_resumable_checkpoint(config, tmp_path):
    spec = spec_of(config, "gym/hopper", "sac")
    stopped = tmp_path / "stopped"
    process = start(spec, stopped)
    wait_for_checkpoint(process, stopped, timeout=300)
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=60) != 0
    assert "TrainingStopped" in process.stderr.read()
    assert not any(path.exists() for path in outputs(stopped).values())  # no declared output, not even a partial one
    directory = stopped / "checkpoints"
    failure = json.loads(checkpoint_paths.failure_path(directory).read_text())
    ((boundary, path),) = checkpoint_paths.finished_checkpoints(directory)
    assert failure["signal"] == "SIGTERM" and failure["timesteps"] == boundary
    meta = json.loads((path / "meta.json").read_text())
    # The replay buffer's filled part only: one row per step taken, not the 100000 preallocated.
    assert np.load(path / "replay" / "observations.npy", mmap_mode="r").shape[0] == boundary == meta["timesteps"]
    assert os.stat(checkpoint_paths.heartbeat_path(directory)).st_mtime < time.time() - checkpoint_paths.HEARTBEAT_STALE_SECONDS

    train.train(spec, outputs(stopped), eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    plain = outputs(tmp_path / "plain")
    train.train(spec, plain, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "plain" / "checkpoints")
    assert_same_run(spec, plain, outputs(stopped))


def test_a_damaged_checkpoint_is_named_set_aside_and_the_run_starts_over(config, tmp_path, monkeypatch):
    spec = spec_of(config, "gym/hopper", "ppo2")
    directory = tmp_path / "damaged" / "checkpoints"
    path = die_after_the_first_checkpoint(spec, outputs(tmp_path / "damaged"), directory, monkeypatch)
    state = path / "state.pkl"
    size = state.stat().st_size
    state.write_bytes(state.read_bytes()[: size // 2])  # truncated, as by a full disk

    identification = checkpoints.identification(spec)
    with pytest.raises(checkpoints.CheckpointError, match=rf"checkpoint {path}: state.pkl is \d+ bytes, \d+ written"):
        checkpoints.read(path, identification)
    state.write_bytes(b"\x80garbage" + bytes(size - 8))  # the right size, read whole, not unpickled
    with pytest.raises(checkpoints.CheckpointError, match=rf"checkpoint {path} cannot be unpickled"):
        checkpoints.read(path, identification)
    with pytest.raises(checkpoints.CheckpointError, match="belongs to another run or identity"):
        checkpoints.read(path, dict(identification, identity="0" * 64))

    warnings = []
    assert checkpoints.latest(directory, identification, discard=warnings.append) is None
    (aside,) = checkpoint_paths.set_aside_dir(directory).iterdir()
    assert len(warnings) == 1 and str(path) in warnings[0] and "set aside" in warnings[0] and not path.exists()
    assert aside.name == f"{path.name.partition('-')[2]}-{path.name}" and (aside / "state.pkl").read_bytes()[:8] == b"\x80garbage"
    train.train(spec, outputs(tmp_path / "damaged"), eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    plain = outputs(tmp_path / "plain")
    train.train(spec, plain, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "plain" / "checkpoints")
    assert_same_run(spec, plain, outputs(tmp_path / "damaged"))


def test_a_checkpoint_that_no_longer_fits_the_code_is_left_in_place_and_named(config, tmp_path, monkeypatch):
    """A restore that fails, or an ImportError unpickling, is a change of code, not damage: the
    job fails naming it, and the checkpoint stays for the code that can read it."""
    spec = spec_of(config, "gym/hopper", "ppo2")
    out, directory = outputs(tmp_path / "run"), tmp_path / "run" / "checkpoints"
    path = die_after_the_first_checkpoint(spec, out, directory, monkeypatch)
    boundary = checkpoint_paths.checkpoint_steps(path.name)

    def unfit(model, state):
        raise ValueError("a changed network")

    monkeypatch.setattr(checkpoints, "restore", unfit)
    with pytest.raises(checkpoints.WrittenByOtherCode, match=rf"checkpoint {path} could not be restored \(ValueError: a changed network\)"):
        train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    monkeypatch.undo()

    def moved(handle):
        raise ModuleNotFoundError("No module named 'my_agents_v1'")

    monkeypatch.setattr(checkpoints.cloudpickle, "load", moved)
    with pytest.raises(checkpoints.WrittenByOtherCode, match=r"written by other code: unpickling it raised ModuleNotFoundError"):
        train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    monkeypatch.undo()
    assert checkpoint_paths.finished_checkpoints(directory) == [(boundary, path)] and not out["manifest"].exists()
    assert not checkpoint_paths.set_aside_dir(directory).exists()
    train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    assert read_manifest(out["manifest"])["execution"]["resumed_at"] == [boundary]
