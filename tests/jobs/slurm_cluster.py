"""What the tests on the real SLURM cluster share (tests/jobs/test_slurm_cluster.py and
test_slurm_cluster_kinds.py): their marks, the cluster, the interpreter and the repository copies
as fixtures, and the helpers that submit, query and wait. Not a test module: no test module
imports another."""

import copy
import os
import shutil
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest
from helpers import ROOT

from drlbench.plan import runs
from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.studies import plan_of

#: The marks of every test on the real cluster: `pytestmark = MARKS` in each module.
MARKS = [
    pytest.mark.cluster,
    pytest.mark.slow,
    pytest.mark.skipif(
        os.environ.get("DRLBENCH_SLURM_TEST") != "1",
        reason="the SLURM test installs and starts a cluster as root: set DRLBENCH_SLURM_TEST=1 to run it",
    ),
]


#: Upper bounds only, so that nothing can hang: the whole run takes about two minutes.
SNAKEMAKE_SECONDS = 1200


def sh(*command, **kwargs):
    return subprocess.run(command, check=True, capture_output=True, text=True, **kwargs).stdout


def snakemake_slurm(python, partition, account, configs, *extra):
    env = os.environ | {"SBATCH_ACCOUNT": account, "SBATCH_PARTITION": partition}
    command = [python, "-m", "snakemake", "--executor", "slurm", "--workflow-profile", "profiles/slurm", "--jobs", "2"]
    command += ["--slurm-init-seconds-before-status-checks", "2", "--seconds-between-status-checks", "2", "--configfile", *configs, *extra]
    return command, env


def steps_per_second(spec, tmp_path):
    """This machine's training speed for the run's algorithm and task, from a short run's timing rows."""
    from drlbench.jobs.train import train

    short = copy.deepcopy(spec)
    short["schedule"] = runs.Schedule.of([(8192, 8192)]).as_data()
    out = {name: tmp_path / "calibration" / file for name, file in runs.OUTPUTS.items()}
    train(short, out, eval_envs=2, keep_snapshots="final", checkpoint_dir=tmp_path / "calibration" / "checkpoints")
    return 8192 / pd.read_parquet(out["training"])["train_wall_s"].iloc[1]


#: What an allocation of one minute trains: less its start (the job's Snakemake, imports, the checkpoint's restore)
#: and cluster.stop_before; measured: 37 s on the 2-core AMD EPYC (22 December 2026).
TRAINED_PER_ALLOCATION_S = 35


def sbatch(*arguments):
    return sh("sbatch", "--parsable", "--output", "/dev/null", *arguments).strip().split(";")[0]


def wait_until(condition, seconds=120):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.5)
    raise AssertionError(f"not within {seconds} s")


#: The single a2c run of tests/slurm/one_run.yaml; the tests below add an overlay of their own.
ONE_RUN = ["config.yaml", ".test/config.yaml", "tests/slurm/one_run.yaml"]


def copy_repo(destination):
    """The working tree's files that git tracks or would track (not those it ignores), copied."""
    names = sh("git", "ls-files", "-z", "--cached", "--others", "--exclude-standard", cwd=ROOT).split("\0")
    for name in names:
        if name and (ROOT / name).is_file():
            (destination / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, destination / name)
    return destination


def planned(repo, configs):
    """(config, plan, key, spec) of the configs' single run."""
    config = load_config(*(Path(repo) / name for name in configs))
    config["studies"] = selected_studies(config)
    plan = plan_of(config)
    ((key, spec),) = plan.specs.items()
    return config, plan, key, spec


def epoch_steps_for(rate, seconds):
    """Epochs of about `seconds` of training here, in whole rollouts of a2c's (32 steps, as above)."""
    return max(1, round(rate * seconds / 32)) * 32


#: Job ids probed past the newest listed: sacct lists no job cancelled before it started except by
#: its id (tests/slurm/recorded/drained-two-jobs-held-cancelled.txt).
PROBED_JOBS = 200


def accounted(first, fields):
    """sacct's rows (fields) of the jobs first, first + 1, ... first + PROBED_JOBS - 1, by id."""
    ids = ",".join(str(job) for job in range(first, first + PROBED_JOBS))
    return [line.split("|") for line in sh("sacct", "-X", "-P", "-n", "-j", ids, "-o", fields).splitlines()]


def newest_job():
    """The highest job id the controller or the accounting knows (0 for none): jobs after it are a
    test's own."""
    listed = sh("sacct", "-X", "-P", "-n", "-a", "-S", "2000-01-01", "-o", "JobIdRaw").split() + sh("squeue", "-h", "--states=all", "-o", "%i").split()
    newest = max((int(job) for job in listed), default=0)
    return max([newest, *(int(row[0]) for row in accounted(newest + 1, "JobIdRaw"))])


def stop_test_jobs(process, after):
    """A test's cleanup: its Snakemake killed if it still runs, and every job after job `after` cancelled."""
    if process is not None and process.poll() is None:
        process.kill()
        process.wait()
    mine = [job for job in sh("squeue", "-h", "-o", "%i").split() if int(job) > after]
    if mine:
        subprocess.run(["scancel", *mine])


def queued(job):
    """(state, reason) of a job in squeue, or None where it no longer lists it."""
    line = sh("squeue", "-h", "--states=all", "-j", job, "-o", "%T|%r").strip()
    return tuple(line.split("|", 1)) if line else None


def start_snakemake(python, cluster, repo, configs, out, *extra, env=None):
    """Snakemake through the cluster, its output to `out`: the Popen (killed by the caller if need be)."""
    command, environment = snakemake_slurm(python, cluster["PARTITION"], cluster["ACCOUNT"], configs, *extra)
    with open(out, "w") as handle:
        return subprocess.Popen(command, cwd=repo, env=environment | (env or {}), stdout=handle, stderr=subprocess.STDOUT), command, environment


def finish(process, out, seconds=SNAKEMAKE_SECONDS):
    """Wait for a Snakemake started by start_snakemake (killed past `seconds`): its output."""
    try:
        process.wait(timeout=seconds)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    return Path(out).read_text()
