"""Where a run stands, from fabricated files: a half-finished tiny matrix counted by hand."""

import json
import os
import subprocess
import sys
import time

import pandas as pd
import pytest
from helpers import ROOT

from drlbench.jobs import checkpoint_paths, live
from drlbench.jobs.status import core_hours_left, curve_table, run_states, status_table, status_text
from drlbench.plan import runs
from drlbench.plan.config import fill_defaults
from drlbench.plan.studies import plan_of

EPOCH = 1024


@pytest.fixture
def tiny(config):
    """a2c and td3 on gym/hopper, 3 seeds, 4 epochs; `short` reads td3's first 2 epochs."""
    base = {"environments": ["gym/hopper"], "variants": ["default"], "seeds": 3}
    config["protocol"]["epoch_steps"] = EPOCH
    config["studies"] = {
        "long": base | {"algorithms": ["a2c", "td3"], "epochs": 4},
        "short": base | {"algorithms": ["td3"], "epochs": 2},
    }
    fill_defaults(config)  # studies written by hand: their defaults, as loading fills them
    return config, plan_of(config)


def key(plan, algo, seed):
    return next(k for label, k in plan.labels.items() if (label.study, label.algo, label.seed) == ("long", algo, seed))


def checkpoint(root, run, epochs=(), heartbeat_age=None, failure=None):
    directory = checkpoint_paths.checkpoint_dir(run, root)
    directory.mkdir(parents=True)
    for epoch in epochs:
        checkpoint_paths.checkpoint_at(directory, epoch * EPOCH).mkdir()
    (directory / f".epoch-{9 * EPOCH:010d}.tmp").mkdir()  # half-written: never counted
    if heartbeat_age is not None:
        path = checkpoint_paths.heartbeat_path(directory)
        path.write_text(json.dumps({"host": "node1", "pid": 1, "slurm_job_id": "42"}))
        os.utime(path, (time.time() - heartbeat_age,) * 2)
    if failure is not None:
        checkpoint_paths.failure_path(directory).write_text(json.dumps(failure | {"timesteps": 0, "time": "now"}))


@pytest.fixture
def half_finished(tiny, tmp_path):
    """td3 0 finished; td3 1 running at epoch 2; td3 2 stopped by SIGTERM at epoch 3; a2c 0 stale
    at epoch 1; a2c 1 failed at epoch 1; a2c 2 killed before its first checkpoint."""
    config, plan = tiny
    manifest = tmp_path / runs.run_outputs(key(plan, "td3", 0))["manifest"]
    manifest.parent.mkdir(parents=True)
    manifest.write_text("{}")
    checkpoint(tmp_path, key(plan, "td3", 1), epochs=[1, 2], heartbeat_age=5)
    checkpoint(tmp_path, key(plan, "td3", 2), epochs=[3], heartbeat_age=600, failure={"error": "terminated", "signal": "SIGTERM"})
    checkpoint(tmp_path, key(plan, "a2c", 0), epochs=[1], heartbeat_age=600)
    checkpoint(tmp_path, key(plan, "a2c", 1), epochs=[1], heartbeat_age=600, failure={"error": "ValueError: NaN in actor\nmore", "signal": None})
    checkpoint(tmp_path, key(plan, "a2c", 2), heartbeat_age=600)
    return config, plan, run_states(plan, tmp_path)


def test_states(half_finished):
    _, plan, states = half_finished
    got = {(algo, seed): (states[key(plan, algo, seed)].state, states[key(plan, algo, seed)].timesteps) for algo in ("a2c", "td3") for seed in range(3)}
    assert got == {
        ("td3", 0): ("finished", 4 * EPOCH),
        ("td3", 1): ("running", 2 * EPOCH),
        ("td3", 2): ("resumable", 3 * EPOCH),
        ("a2c", 0): ("resumable", EPOCH),
        ("a2c", 1): ("failed", EPOCH),
        ("a2c", 2): ("failed", None),
    }
    assert states[key(plan, "a2c", 1)].note == "ValueError: NaN in actor"


def test_counts_points_and_core_hours_by_hand(half_finished):
    config, plan, states = half_finished
    table = status_table(config, plan, states, {k: 10.0 for k in plan.specs}).set_index("study")
    long, short, every = table.loc["long"], table.loc["short"], table.loc["all (distinct runs)"]
    assert [long[s] for s in ("runs", "finished", "running", "resumable", "failed", "not started")] == [6, 1, 1, 2, 2, 0]
    assert [short[s] for s in ("runs", "finished", "running", "resumable", "failed", "not started")] == [3, 1, 1, 1, 0, 0]
    # long: 5 points per run; finished 5, running 3 (0, 1, 2), SIGTERM 4, stale 2, failed 2, killed 0
    assert (long["points done"], long["points"]) == (5 + 3 + 4 + 2 + 2 + 0, 30)
    # short: 3 points per td3 run: finished 3, running 3, SIGTERM at epoch 3 has all 3
    assert (short["points done"], short["points"]) == (9, 9)
    assert (every["points done"], every["points"]) == (16, 30)  # one schedule per run: the long one
    # 10 core-hours a run x steps left / 4 epochs: 0 + 5 + 2.5 + 7.5 + 7.5 + 10
    assert long["core-hours left"] == pytest.approx(32.5)
    assert short["core-hours left"] == pytest.approx(7.5)
    assert every["core-hours left"] == pytest.approx(32.5)
    assert core_hours_left(float("nan"), 8, states[key(plan, "a2c", 2)]) != core_hours_left(float("nan"), 8, states[key(plan, "a2c", 2)])


def test_unmeasured_runs_are_counted_not_summed(half_finished):
    config, plan, states = half_finished
    hours = {k: 10.0 for k in plan.specs} | {key(plan, "a2c", 2): float("nan")}
    row = status_table(config, plan, states, hours).set_index("study").loc["long"]
    assert (row["core-hours left"], row["unmeasured"]) == (pytest.approx(22.5), 1)


def test_lists_name_runs_points_and_errors(half_finished):
    config, plan, states = half_finished
    text = status_text(config, plan, states, {k: 1.0 for k in plan.specs}, limit=1)
    assert "## Failed (2, the first 1)" in text and "## Resumable (2, the first 1)" in text and "## Running (1)" in text
    assert f"- {key(plan, 'a2c', 1)}: newest checkpoint 1/4 (1024 steps): ValueError: NaN in actor" in text
    assert key(plan, "a2c", 2) not in text  # beyond the limit


def test_a_fresh_heartbeat_wins_over_an_old_failure(tiny, tmp_path):
    _, plan = tiny
    run = key(plan, "a2c", 0)
    checkpoint(tmp_path, run, epochs=[2], heartbeat_age=0, failure={"error": "ValueError", "signal": None})
    assert run_states(plan, tmp_path)[run].state == "running"


def test_a_fresh_heartbeat_of_a_dead_process_on_this_host_is_not_running(tiny, tmp_path):
    """A job SIGKILLed since its last beat: its heartbeat is fresh for up to two minutes, but its
    process is gone, which this host can tell."""
    import socket

    _, plan = tiny
    run = key(plan, "a2c", 0)
    checkpoint(tmp_path, run, epochs=[2], heartbeat_age=0)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True, check=True)
    beat = {"host": socket.gethostname(), "pid": int(dead.stdout), "slurm_job_id": None}
    checkpoint_paths.heartbeat_path(checkpoint_paths.checkpoint_dir(run, tmp_path)).write_text(json.dumps(beat))
    assert run_states(plan, tmp_path)[run].state == "resumable"
    beat["pid"] = os.getpid()  # alive
    checkpoint_paths.heartbeat_path(checkpoint_paths.checkpoint_dir(run, tmp_path)).write_text(json.dumps(beat))
    assert run_states(plan, tmp_path)[run].state == "running"


def test_command_reads_only(half_finished, tmp_path):
    _, plan, _ = half_finished
    overlay = tmp_path / "overlay.yaml"  # the general study at the tiny matrix's epochs, 5 of them
    overlay.write_text(f"protocol: {{epoch_steps: {EPOCH}}}\nstudies: {{general: {{epochs: 5}}}}\n")
    command = [sys.executable, str(ROOT / "workflow" / "status.py"), "--directory", str(tmp_path), "--select-studies", "general", "--configfile", str(overlay)]
    before = sorted(p for p in tmp_path.rglob("*"))
    result = subprocess.run(command, capture_output=True, text=True, check=True)
    assert "| all (distinct runs) |" in result.stdout and "Read in" in result.stdout
    # The general study's td3 runs on gym/hopper are the tiny matrix's: the same identity
    assert f"- {key(plan, 'td3', 1)}: newest checkpoint 2/5 (2048 steps): on node1, pid 1, SLURM job 42" in result.stdout
    assert sorted(p for p in tmp_path.rglob("*")) == before  # no lock, no log, nothing written


def test_a_running_run_shows_its_last_return_progress_and_expected_end(half_finished, tmp_path):
    config, plan, _ = half_finished
    running = key(plan, "td3", 1)
    now = 1_800_000_000.0
    curve = {
        "run": running,
        "total_steps": 4 * EPOCH,
        "steps_per_second": 16.0,
        "time": now,
        "points": [{"timesteps": 0, "eval/return": 10.0}, {"timesteps": 2 * EPOCH, "eval/return": 123.45, "eval/episodes": 3.0}],
    }
    (checkpoint_paths.checkpoint_dir(running, tmp_path) / live.CURVE).write_text(json.dumps(curve))
    text = status_text(config, plan, run_states(plan, tmp_path), {k: 1.0 for k in plan.specs}, root=tmp_path)
    end = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(now + 2 * EPOCH / 16.0))  # 2048 steps left at 16 a second
    assert f"- {running}: newest checkpoint 2/4 ({2 * EPOCH} steps): " in text
    assert f"return 123.5 at step {2 * EPOCH}, {2 * EPOCH}/{4 * EPOCH} steps (50%), expected end {end}" in text
    table = curve_table(running, 4 * EPOCH, tmp_path)
    assert (
        table.splitlines()[0]
        == f"# {running}: 2 evaluation points of {4 * EPOCH} steps, from {checkpoint_paths.checkpoint_dir(running, tmp_path) / live.CURVE} ("
        + text.split("; ")[-1].split("\n")[0]
        + ")"
    )
    assert table.splitlines()[2].split() == ["|", "timesteps", "|", "return", "|", "episodes", "|"] and "|   123.45 |" in table


def test_a_finished_runs_curve_is_its_evaluation_rows_means(tiny, tmp_path):
    config, plan = tiny
    finished = key(plan, "a2c", 0)
    path = tmp_path / runs.run_outputs(finished)["evaluation"]
    path.parent.mkdir(parents=True)
    rows = pd.DataFrame(
        {"timesteps": [0, 0, 1024], "return": [1.0, 3.0, 5.0], "discounted_return": [1.0, 1.0, 2.0], "length": [1, 3, 5], "value_estimate": [0.0, 0.0, 1.0]}
    )
    rows.assign(entropy=pd.array([None] * 3, dtype="Float64")).to_parquet(path)
    table = curve_table(finished, 4 * EPOCH, tmp_path)
    assert "(finished)" in table.splitlines()[0]
    assert [line.split("|")[1:3] for line in table.splitlines()[4:]] == [["           0 ", "        2 "], ["        1024 ", "        5 "]]
