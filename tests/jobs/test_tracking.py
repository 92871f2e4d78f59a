"""W&B tracking (drlbench.jobs.tracking), in W&B's offline mode (no network here): off, it does
nothing and imports nothing; on, a run's W&B run holds its name, group and identity, and the
evaluation means at each point's step, read back from the offline run's `.wandb` file with
wandb's own reader (`wandb leet inspect --json`). A SIGKILLed run's W&B run resumes under the
same id, and the training steps between its checkpoint and the kill show twice against
`global_step`: what W&B had synced of the killed process stays (its steps only increase, so no
purge_step can replace it), then the resumed process logs those steps again."""

import importlib.util
import json
import os
import re
import subprocess
import sys
import tomllib

import numpy as np
import pandas as pd
import pytest
from helpers import ROOT, outputs, spec_of

from drlbench.jobs import live, tracking
from drlbench.plan import runs
from drlbench.plan.studies import plan_of

needs_wandb = pytest.mark.skipif(
    importlib.util.find_spec("wandb") is None,
    reason=f"wandb is not installed: {tracking.INSTALL} (CI installs it from envs/test-requirements.txt)",
)
GROUP = "general+network"
#: A training process of the test: spec, directory, group, and "die" to be SIGKILLed at its second
#: checkpoint, once its W&B log holds steps past its first (polled with wandb's own reader).
DRIVER = """
import json, os, signal, subprocess, sys, time
from pathlib import Path
import wandb
from drlbench.jobs import checkpoints, tracking, train
from drlbench.jobs.resume_check import outputs_in
spec, directory, group, die = json.loads(Path(sys.argv[1]).read_text()), Path(sys.argv[2]), sys.argv[3], sys.argv[4] == "die"
save, saved = checkpoints.save, []

def synced_past(step):
    read = [sys.executable, "-m", "wandb", "leet", "inspect", "--json", wandb.run.settings.sync_file]
    found = subprocess.run(read, capture_output=True, text=True).stdout.splitlines()
    return any(r["type"] == "history" and r["history"]["item"].get("global_step", 0) > step for r in map(json.loads, found))

def save_or_die(where, timesteps, *args, **kwargs):
    if die and saved:  # killed before the second checkpoint is written, once W&B holds steps past the first
        deadline = time.monotonic() + 120
        while not synced_past(saved[0]) and time.monotonic() < deadline:
            time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGKILL)
    saved.append(timesteps)
    return save(where, timesteps, *args, **kwargs)

checkpoints.save = save_or_die
train.train(spec, outputs_in(directory), eval_envs=2, keep_snapshots="all", checkpoint_dir=directory / "checkpoints", wandb_group=group)
"""


def test_off_it_does_nothing_and_imports_no_wandb(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "wandb", None)  # an import of it would raise
    with tracking.tracked({"key": "k"}, tmp_path, environ={}) as run:
        assert run is None
    with tracking.tracked({"key": "k"}, tmp_path, environ={tracking.PROJECT_VARIABLE: ""}) as run:
        assert run is None


def test_on_without_wandb_it_names_the_install(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "wandb", None)
    with pytest.raises(ImportError, match=re.escape(tracking.INSTALL)) as raised:
        with tracking.tracked({"key": "k"}, tmp_path, environ={tracking.PROJECT_VARIABLE: "p"}):
            pass
    assert tracking.PROJECT_VARIABLE in str(raised.value)


def test_the_group_is_the_studies_that_read_the_run_and_the_id_its_keys(config):
    plan = plan_of(config)
    shared = next(key for key in plan.specs if tracking.study_group(config, key).count("+") == 2)
    studies = [label.study for label, key in plan.labels.items() if key == shared]  # config order, each once
    assert tracking.study_group(config, shared) == "+".join(dict.fromkeys(studies))
    assert tracking.study_group(config, "no/such/run") is None
    ids = {tracking.run_id(key) for key in plan.specs}
    assert len(ids) == len(plan.specs) and all(re.fullmatch(r"[0-9a-f]{16}", i) for i in ids)  # W&B ids take no '/'


def test_the_extra_and_the_test_requirements_pin_one_wandb():
    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]["wandb"]
    tests = [line.split("#")[0].strip() for line in (ROOT / "envs" / "test-requirements.txt").read_text().splitlines()]
    assert extra == [next(line for line in tests if line.startswith("wandb=="))]


#: A W&B run of a handful of scalars, ended by an exception, in a directory without WANDB_DIR.
ENDED_BY_AN_EXCEPTION = """
from pathlib import Path
from torch.utils.tensorboard import SummaryWriter
from drlbench.jobs import tracking
try:
    with tracking.tracked({"key": "Hopper-v4/PPO2-0/0", "identity": {"seed": 0}}, Path("tb")):
        writer = SummaryWriter("tb")
        for step in (0, 10, 20):
            writer.add_scalar("eval/return", step / 10, step)
        writer.close()
        raise KeyboardInterrupt
except KeyboardInterrupt:
    pass
"""


@needs_wandb
def test_without_wandb_dir_it_writes_under_results_and_an_exception_ends_it_failed(tmp_path):
    environ = {k: v for k, v in os.environ.items() if k != "WANDB_DIR"} | {"WANDB_MODE": "offline", tracking.PROJECT_VARIABLE: "drlbench-test"}
    done = subprocess.run([sys.executable, "-c", ENDED_BY_AN_EXCEPTION], cwd=tmp_path, env=environ, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    (run_dir,) = (tmp_path / tracking.WANDB_ROOT / "wandb").glob("offline-run-*")
    kept = records(run_dir)
    assert [r["history"]["item"]["global_step"] for r in kept if r["type"] == "history"] == [0, 10, 20]
    assert [r["exit"]["exit_code"] for r in kept if r["type"] == "exit"] == [1]


def records(run_dir):
    """The records of a W&B run directory's `.wandb` file, as wandb's own reader prints them."""
    read = subprocess.run([sys.executable, "-m", "wandb", "leet", "inspect", "--json", str(run_dir)], capture_output=True, text=True, check=True)
    return [json.loads(line) for line in read.stdout.splitlines() if line.strip()]


def segments(wandb_dir):
    """Each training process's W&B run directory under WANDB_DIR as (its run record, its history
    items, its exit record or None), in the order the processes started."""
    found = []
    for run_dir in (wandb_dir / "wandb").glob("offline-run-*"):
        kept = records(run_dir)
        (run,) = [r["run"] for r in kept if r["type"] == "run"]
        exits = [r["exit"] for r in kept if r["type"] == "exit"]
        found.append((run, [r["history"]["item"] for r in kept if r["type"] == "history"], exits[0] if exits else None))
    return sorted(found, key=lambda segment: segment[0]["start_time"])


def train_tracked(spec, directory, die=False):
    """Train `spec` in a process of its own (DRIVER), its outputs in `directory`; `die`: SIGKILLed
    at its second checkpoint (and checked to be)."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "spec.json").write_text(json.dumps(spec))
    done = subprocess.run(
        [sys.executable, "-c", DRIVER, str(directory / "spec.json"), str(directory), GROUP, "die" if die else "live"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == (-9 if die else 0), done.stderr[-3000:]


@pytest.fixture
def offline(tmp_path, monkeypatch):
    """W&B offline, writing under tmp_path/wandb-dir, with tracking on; returns that directory."""
    monkeypatch.setenv("WANDB_MODE", "offline")
    monkeypatch.setenv("WANDB_DIR", str(tmp_path / "wandb-dir"))
    monkeypatch.setenv(tracking.PROJECT_VARIABLE, "drlbench-test")
    # W&B's own setting (x_transaction_log_flush_interval, 15 s unless set): how much of what it
    # synced a SIGKILLed offline process loses; short here so that the test waits seconds.
    monkeypatch.setenv("WANDB__TRANSACTION_LOG_FLUSH_INTERVAL", "0.5")
    (tmp_path / "wandb-dir").mkdir()
    return tmp_path / "wandb-dir"


def evaluation_means(evaluation, points):
    return pd.to_numeric(evaluation["return"]).astype("float64").groupby(evaluation["timesteps"]).mean().loc[points].to_numpy()


@needs_wandb
@pytest.mark.slow
def test_a_tracked_run_holds_its_name_group_identity_and_evaluation_points(config, tmp_path, offline):
    spec = spec_of(config, "gym/hopper", "ppo2")
    train_tracked(spec, tmp_path / "run")
    ((run, history, ended),) = segments(offline)
    assert (run["display_name"], run["run_group"], run["run_id"], run["project"]) == (spec["key"], GROUP, tracking.run_id(spec["key"]), "drlbench-test")
    assert {k: v for k, v in run["config"]["update"].items() if k != "_wandb"} == json.loads(json.dumps(live.hyperparameters(spec)))
    points = runs.Schedule.from_data(spec["schedule"]).points()
    returns = [(item["global_step"], item["eval/return"]) for item in history if "eval/return" in item]
    assert [step for step, _ in returns] == points
    np.testing.assert_allclose([value for _, value in returns], evaluation_means(pd.read_parquet(outputs(tmp_path / "run")["evaluation"]), points), rtol=1e-6)
    assert any("train/value_loss" in item for item in history) and ended["exit_code"] == 0  # SB3's own scalars too
    assert not list((tmp_path / "run").glob("**/wandb"))  # under WANDB_DIR alone: W&B's own settings pass through


@needs_wandb
@pytest.mark.slow
def test_a_resumed_runs_wandb_curve_shows_the_steps_past_its_checkpoint_twice(config, tmp_path, offline):
    """The process SIGKILLed past its first checkpoint (at the first evaluation point) and the one
    that resumes from it write one W&B run (the same id), each process a segment. Against
    global_step: the killed process's rows past the checkpoint, as far as W&B had synced them
    (all but the last step it saw: W&B completes a row when a later step shows), stay; the resumed
    process's rows start right after the checkpoint, so those steps show twice, with the same
    values (the resume is exact) but for time/* and the first resumed row's train/* (SB3 logs an
    update at the next rollout's dump: the killed process had). The evaluation points show once
    each: every point is checkpointed as soon as it is written."""
    spec = spec_of(config, "gym/hopper", "ppo2")
    points = runs.Schedule.from_data(spec["schedule"]).points()
    checkpoint = points[1]
    train_tracked(spec, tmp_path / "run", die=True)
    train_tracked(spec, tmp_path / "run")
    (killed, killed_rows, killed_exit), (resumed, resumed_rows, resumed_exit) = segments(offline)
    assert killed["run_id"] == resumed["run_id"] == tracking.run_id(spec["key"]) and killed["resume"] and resumed["resume"]
    assert killed_exit is None and resumed_exit["exit_code"] == 0  # the killed process never finished its W&B run

    killed_steps, resumed_steps = [row["global_step"] for row in killed_rows], [row["global_step"] for row in resumed_rows]
    twice = [step for step in killed_steps if step > checkpoint]
    assert twice and max(twice) < points[2]  # synced past the checkpoint, short of the point it died at
    assert resumed_steps[0] == min(twice) and set(twice) <= set(resumed_steps)  # logged again from the checkpoint on
    curve = killed_steps + resumed_steps  # what W&B shows against global_step, segment after segment
    assert sorted(step for step in set(curve) if curve.count(step) == 2) == twice
    first, again = {row["global_step"]: row for row in killed_rows}, {row["global_step"]: row for row in resumed_rows}
    for step in twice:  # the same values (an exact resume) but for time/*, each process's own clock
        shared = {key for key in first[step].keys() & again[step].keys() if not key.startswith(("_", "time/"))}
        assert "rollout/ep_rew_mean" in shared and all(first[step][key] == again[step][key] for key in shared), step
    # SB3 logs an update's train/* at the next rollout's dump: the resumed process's first dump has none.
    assert not any(key.startswith("train/") for key in again[twice[0]]) and all("train/value_loss" in again[step] for step in twice[1:])

    returns = [row["global_step"] for row in killed_rows + resumed_rows if "eval/return" in row]
    assert returns == points  # each evaluation point once
    np.testing.assert_allclose(
        [row["eval/return"] for row in killed_rows + resumed_rows if "eval/return" in row],
        evaluation_means(pd.read_parquet(outputs(tmp_path / "run")["evaluation"]), points),
        rtol=1e-6,
    )
