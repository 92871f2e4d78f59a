"""A local workflow killed while it trains, unlocked and started again, as a user whose terminal
died would: the training process the killed Snakemake left running keeps its run (stopped with
SIGSTOP until the new job is seen waiting, so that it cannot finish first), the new job waits for
it touching nothing, and the run is trained once, by one process.
tests/jobs/test_slurm_cluster.py does the same through SLURM."""

import os
import signal
import subprocess
import sys
import time

import pytest
from helpers import ROOT, assert_same_run, outputs

from drlbench.jobs import checkpoint_paths, live
from drlbench.plan import runs
from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.studies import plan_of
from drlbench.store.outputs import read_manifest

pytestmark = pytest.mark.slow

OVERLAY = """
select_studies: [general]
protocol: {eval_envs: 2}
studies:
  general:
    environments: [gym/hopper]
    algorithms: [a2c]
    variants: [default]
    variants_for: {}
    seeds: 1
    epochs: 6
    epoch_steps: 2048
"""


def snakemake(workdir, overlay, *args):
    configs = [str(ROOT / "config.yaml"), str(overlay)]
    return [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir), "--configfile", *configs, *args]


def test_a_killed_workflow_started_again_trains_each_run_once(tmp_path):
    overlay = tmp_path / "one_run.yaml"
    overlay.write_text(OVERLAY)
    config = load_config(ROOT / "config.yaml", overlay)
    config["studies"] = selected_studies(config)
    ((key, spec),) = plan_of(config).specs.items()
    workdir = tmp_path / "work"
    workdir.mkdir()
    manifest = runs.run_outputs(key)["manifest"]
    directory = workdir / checkpoint_paths.checkpoint_dir(key)

    first = subprocess.Popen(snakemake(workdir, overlay, "--cores", "1", manifest), cwd=workdir, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 600
    while not checkpoint_paths.finished_checkpoints(directory):
        assert first.poll() is None and time.monotonic() < deadline, "the first workflow never reached a checkpoint"
        time.sleep(0.2)
    first.send_signal(signal.SIGKILL)  # Snakemake alone: its training process goes on, orphaned
    first.wait()
    holder = read_manifest(checkpoint_paths.writers_dir(directory) / "00000001.json")["pid"]
    os.kill(holder, signal.SIGSTOP)  # alive, and held still until the new job is seen waiting for it
    try:
        subprocess.run(snakemake(workdir, overlay, "--unlock"), cwd=workdir, check=True, capture_output=True)
        again = subprocess.Popen(
            snakemake(workdir, overlay, "--cores", "1", manifest), cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        logs = workdir / live.allocation_logs_dir(key)
        deadline = time.monotonic() + 600
        while not any(f"the run is held by pid {holder}" in log.read_text() for log in logs.glob("*.log")):
            assert again.poll() is None and time.monotonic() < deadline, "the new job never waited for the live writer"
            time.sleep(0.2)
    finally:
        os.kill(holder, signal.SIGCONT)
    output, _ = again.communicate(timeout=1200)
    assert again.returncode == 0, output[-3000:]
    (waited,) = [log.read_text() for log in logs.glob("*.log") if "held by" in log.read_text()]
    assert "finished meanwhile by the process this one waited for" in waited and "resuming" not in waited, waited[-3000:]
    execution = read_manifest(workdir / manifest)["execution"]
    assert execution["resumed_at"] == [] and len(execution["allocations"]) == 1  # one process trained it, from step 0

    one_go = outputs(tmp_path / "one_go")
    from drlbench.jobs.train import train

    train(spec, one_go, eval_envs=2, keep_snapshots=config["protocol"]["snapshots"], checkpoint_dir=tmp_path / "one_go" / "checkpoints")
    assert_same_run(spec, one_go, {name: workdir / path for name, path in runs.run_outputs(key).items()})
    assert not directory.exists()
