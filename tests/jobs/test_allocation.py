"""A run trained over several allocations: training stops itself before an allocation ends, at a
checkpoint inside an epoch, and the run resumed in the next allocations ends with the rows and
parameters of a run trained in one go; checkpoints inside an epoch change no row; an allocation
that gets nowhere does not requeue itself for ever. The allocation's end is simulated here (the
SLURM test, tests/jobs/test_slurm_cluster.py, runs it through a real partition's time limit)."""

import json
from dataclasses import dataclass

import pandas as pd
import pytest
from helpers import assert_same_run, outputs, spec_of

from drlbench.jobs import checkpoint_paths, status, train
from drlbench.jobs.allocation import Allocation, AllocationEnds, continue_in_next
from drlbench.store.outputs import read_manifest

pytestmark = pytest.mark.slow


@dataclass
class EndsAtRollout(Allocation):
    """An allocation that ends at its `rollouts`-th rollout start (training asks once per rollout start)."""

    rollouts: int = 0
    seen: int = 0

    def ends_within(self, seconds):
        self.seen += 1
        return self.seen >= self.rollouts


#: Rollout starts after which each allocation ends: both inside an epoch (512 steps; PPO2's rollouts are 128 steps, SAC's 1).
STOPS = {"ppo2": (6, 3), "sac": (600, 300)}


@pytest.mark.parametrize("environment, algo", [("gym/hopper", "ppo2"), ("gym/hopper", "sac"), ("pybullet/hopper", "sac"), ("dmc/cheetah", "sac")])
def test_a_run_over_three_allocations_is_the_run_trained_in_one_go(config, tmp_path, environment, algo):
    spec = spec_of(config, environment, algo)
    plain = outputs(tmp_path / "plain")
    train.train(spec, plain, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "plain" / "checkpoints")

    out, directory = outputs(tmp_path / "split"), tmp_path / "split" / "checkpoints"
    stopped_at = []
    for rollouts in STOPS[algo]:
        with pytest.raises(AllocationEnds) as stopped:
            train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory, allocation=EndsAtRollout(rollouts=rollouts))
        assert stopped.value.progressed
        ((steps, path),) = checkpoint_paths.finished_checkpoints(directory)
        assert path.name.startswith("step-") and steps % 512 and steps == stopped.value.timesteps  # inside an epoch
        assert json.loads(checkpoint_paths.failure_path(directory).read_text())["continues"] is True
        stopped_at.append(steps)
        assert not out["manifest"].exists()
    assert stopped_at == sorted(stopped_at) and len(set(stopped_at)) == 2
    train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    assert_same_run(spec, plain, out)
    manifest = read_manifest(out["manifest"])
    assert manifest["execution"]["resumed_at"] == stopped_at
    # The timing rows sum each epoch's training over its allocations: every one is measured.
    training = pd.read_parquet(out["training"])
    assert training["train_wall_s"].iloc[1:].notna().all() and (training["train_wall_s"].iloc[1:] > 0).all()


def test_checkpoints_inside_every_epoch_change_no_row(config, tmp_path):
    spec = spec_of(config, "gym/hopper", "ppo2")
    plain = outputs(tmp_path / "plain")
    train.train(spec, plain, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "plain" / "checkpoints")
    saved = []
    save = train.checkpoints.save

    def counted(*args, **kwargs):
        saved.append(args[1])
        return save(*args, **kwargs)

    train.checkpoints.save = counted
    try:
        every = outputs(tmp_path / "every")
        train.train(
            spec, every, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "every" / "checkpoints", allocation=Allocation(checkpoint_every=0)
        )
    finally:
        train.checkpoints.save = save
    assert saved == list(range(128, 1536, 128))  # at every rollout start inside training
    assert_same_run(spec, plain, every)


def test_a_stopped_run_is_resumable_in_the_status_command(config, tmp_path):
    spec = spec_of(config, "gym/hopper", "ppo2")
    root = tmp_path
    directory = checkpoint_paths.checkpoint_dir(spec["key"], root)
    with pytest.raises(AllocationEnds):
        train.train(spec, outputs(tmp_path / "out"), eval_envs=2, keep_snapshots="all", checkpoint_dir=directory, allocation=EndsAtRollout(rollouts=6))
    state = status.run_state(spec["key"], spec["schedule"]["total_steps"], root)
    assert (state.state, state.timesteps) == ("resumable", 640)
    assert "allocation" in state.note


def test_an_allocation_that_trains_nothing_does_not_requeue(config, tmp_path):
    spec = spec_of(config, "gym/hopper", "ppo2")
    out, directory = outputs(tmp_path / "out"), tmp_path / "checkpoints"
    with pytest.raises(AllocationEnds):
        train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory, allocation=EndsAtRollout(rollouts=3))
    with pytest.raises(AllocationEnds) as stopped:  # resumed, and its allocation ends at once
        train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory, allocation=EndsAtRollout(rollouts=1))
    assert not stopped.value.progressed
    assert json.loads(checkpoint_paths.failure_path(directory).read_text())["continues"] is False
    requeued = []
    job = Allocation(job_id="17")
    job.requeue = lambda: requeued.append(True)
    with pytest.raises(RuntimeError, match="trained nothing past the checkpoint it resumed from: raise cluster.max_runtime"):
        continue_in_next(job, stopped.value, None)
    assert not requeued
