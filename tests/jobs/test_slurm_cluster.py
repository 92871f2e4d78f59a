"""The pipeline through a real SLURM cluster, one node on this machine (tests/slurm/cluster.sh):

- `snakemake --executor slurm --workflow-profile profiles/slurm` on a tiny configuration
  (tests/slurm/config.yaml) to the report, with one training job's process killed half-way
  (SIGKILL) and another job cancelled with `scancel` (which snakemake-executor-plugin-slurm 2.8.0
  alone would wait on for ever: drlbench.jobs.slurm), both retried; every run then has its
  manifest;
- a run whose training needs several allocations of a partition with a one-minute MaxTime
  (tests/slurm/long.yaml): it stops itself before each allocation ends and requeues its job, and
  its rows and parameters are those of the same run trained in one go; no job asks for more than
  the partition allows, and a limit above the partition's is refused before anything is submitted;
- the states the plugin misses (cancelled, preempted, pending for a reason that cannot change),
  recognized from the real squeue's and sacct's words.

Runs only with DRLBENCH_SLURM_TEST=1 (it installs SLURM with apt-get and needs root); .ci/run
sets it where the machine allows. DRLBENCH_SLURM_VENV names a virtual environment that already
has envs/requirements.txt and envs/slurm-requirements.txt; otherwise one is made (about a minute),
unless this interpreter's has the plugin already."""

import copy
import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from helpers import ROOT, assert_same_run

from drlbench.jobs import checkpoint_paths, slurm
from drlbench.jobs.status import run_states
from drlbench.plan import runs
from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.studies import plan_of
from drlbench.store.outputs import read_manifest

pytestmark = [
    pytest.mark.cluster,
    pytest.mark.slow,
    pytest.mark.skipif(
        os.environ.get("DRLBENCH_SLURM_TEST") != "1",
        reason="the SLURM test installs and starts a cluster as root: set DRLBENCH_SLURM_TEST=1 to run it",
    ),
]

CONFIGS = ["config.yaml", ".test/config.yaml", "tests/slurm/config.yaml"]
#: Upper bounds only, so that nothing can hang: the whole run takes about two minutes.
SNAKEMAKE_SECONDS = 1200
KILL_WAIT_SECONDS = 600


def sh(*command, **kwargs):
    return subprocess.run(command, check=True, capture_output=True, text=True, **kwargs).stdout


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    state = tmp_path_factory.mktemp("slurm")
    script = ROOT / "tests" / "slurm" / "cluster.sh"
    try:
        out = subprocess.run(["timeout", "-s", "KILL", "600", "bash", str(script), "start", str(state)], capture_output=True, text=True)
        if out.returncode != 0:
            logs = "\n".join(f"--- {p.name}\n{p.read_text()[-2000:]}" for p in sorted((state / "log").glob("*.log")))
            raise AssertionError(f"cluster.sh start failed ({out.returncode}):\n{out.stdout}\n{out.stderr}\n{logs}")
        settings = dict(item.split("=", 1) for item in out.stdout.strip().splitlines()[-1].split())
        yield settings
    finally:
        subprocess.run(["timeout", "-s", "KILL", "120", "bash", str(script), "stop", str(state)])


@pytest.fixture(scope="module")
def python(tmp_path_factory):
    """An interpreter with the pinned stack and the SLURM plugin."""
    given = os.environ.get("DRLBENCH_SLURM_VENV")
    if given:
        return str(Path(given) / "bin" / "python")
    if importlib.util.find_spec("snakemake_executor_plugin_slurm"):
        return sys.executable
    venv = tmp_path_factory.mktemp("venv")
    subprocess.run(["timeout", "-s", "KILL", "1200", sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run(
        [
            "timeout",
            "-s",
            "KILL",
            "1200",
            str(venv / "bin" / "pip"),
            "install",
            "-q",
            "-r",
            str(ROOT / "envs" / "requirements.txt"),
            "-r",
            str(ROOT / "envs" / "slurm-requirements.txt"),
        ],
        check=True,
    )
    return str(venv / "bin" / "python")


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    """The repository's tracked files, copied: the run writes results/ and .snakemake/ there."""
    copy = tmp_path_factory.mktemp("repo")
    for name in sh("git", "ls-files", "-z", cwd=ROOT).split("\0"):
        if name and (ROOT / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    return copy


def job_of(key, heartbeat):
    """The SLURM job id training `key`: from its checkpoint heartbeat, else from squeue (the
    plugin puts the job's wildcards in its comment)."""
    try:
        data = json.loads(heartbeat.read_text())
        for name, value in data.items():
            if "slurm" in name.lower() and value:
                return str(value)
    except (OSError, ValueError, AttributeError):
        pass
    digest = key.split("/")[1].rpartition("-")[2]
    for line in sh("squeue", "-h", "-o", "%i %k").splitlines():
        job, _, comment = line.partition(" ")
        if digest in comment:
            return job
    return None


def training_pid(job):
    """The pid of the job's training process (the train rule's script), or None."""
    for line in sh("scontrol", "listpids", job).splitlines()[1:]:
        pid = int(line.split()[0])
        try:
            if b"train.py" in Path(f"/proc/{pid}/cmdline").read_bytes():
                return pid
        except OSError:
            continue
    return None


def kill_training(job):
    """SIGKILL the job's training process (the train rule's script), as the OOM killer would."""
    for line in sh("scontrol", "listpids", job).splitlines()[1:]:
        pid = int(line.split()[0])
        try:
            if b"train.py" in Path(f"/proc/{pid}/cmdline").read_bytes():
                os.kill(pid, signal.SIGKILL)
                return pid
        except (OSError, ProcessLookupError):
            continue
    return None


def test_slurm_run_survives_a_killed_job(cluster, python, repo):
    config = load_config(*(ROOT / name for name in CONFIGS))
    config["studies"] = selected_studies(config)
    plan = plan_of(config)
    victim = next(key for key in plan.specs if "/TRPO-" in key)
    log = repo / runs.LOGS_DIR / f"{victim}.log"
    directory = checkpoint_paths.checkpoint_dir(victim, repo)
    cancelled_key = next(key for key in plan.specs if "/A2C-" in key)
    cancelled_directory = checkpoint_paths.checkpoint_dir(cancelled_key, repo)

    env = os.environ | {"SBATCH_ACCOUNT": cluster["ACCOUNT"], "SBATCH_PARTITION": cluster["PARTITION"]}
    command = [
        "timeout",
        "-s",
        "KILL",
        str(SNAKEMAKE_SECONDS),
        python,
        "-m",
        "snakemake",
        "--executor",
        "slurm",
        "--workflow-profile",
        "profiles/slurm",
        "--jobs",
        "2",
        "--slurm-init-seconds-before-status-checks",
        "2",
        "--seconds-between-status-checks",
        "2",
        "--configfile",
        *CONFIGS,
    ]
    start = time.monotonic()
    with open(repo / "snakemake.out", "w") as out:
        process = subprocess.Popen(command, cwd=repo, env=env, stdout=out, stderr=subprocess.STDOUT)
        killed = cancelled = None
        deadline = time.monotonic() + KILL_WAIT_SECONDS
        while process.poll() is None and time.monotonic() < deadline and not (killed and cancelled):
            if not killed and checkpoint_paths.finished_checkpoints(directory):  # half-way: its first checkpoint is on disk
                killed = job_of(victim, checkpoint_paths.heartbeat_path(directory))
                if not (killed and kill_training(killed)):
                    killed = None
            if not cancelled and checkpoint_paths.finished_checkpoints(cancelled_directory):
                cancelled = job_of(cancelled_key, checkpoint_paths.heartbeat_path(cancelled_directory))
                if cancelled:
                    sh("scancel", cancelled)
            time.sleep(0.2)
        process.wait()
    output = (repo / "snakemake.out").read_text()
    print(f"SLURM run: {time.monotonic() - start:.0f} s, the training process of job {killed} killed, job {cancelled} cancelled")
    assert process.returncode == 0, output[-6000:]
    assert killed, f"never caught {victim} half-way:\n{output[-6000:]}"
    assert cancelled, f"never caught {cancelled_key} half-way:\n{output[-6000:]}"

    states = sh("sacct", "-n", "-X", "-P", "-o", "JobID,State,Account")
    assert f"{killed}|FAILED" in states, states
    assert f"{cancelled}|CANCELLED by 0" in states, states
    assert f"SLURM job {cancelled} cancelled" in output, output[-6000:]  # seen as failed, then retried
    assert all(line.endswith("|" + cluster["ACCOUNT"]) for line in states.splitlines()), states  # the profile's $SBATCH_ACCOUNT
    assert "Trying to restart job" in output or "attempt" in output.lower(), output[-6000:]
    assert (repo / "results/report/report.html").exists()
    for key in plan.specs:
        assert (repo / runs.run_outputs(key)["manifest"]).exists(), key
    # The retry resumed from the checkpoint rather than starting again (the trainer's resume code).
    assert "resuming from checkpoint at step" in log.read_text(), log.read_text()[-3000:]
    assert not (repo / checkpoint_paths.CHECKPOINTS_DIR).exists() or not any((repo / checkpoint_paths.CHECKPOINTS_DIR).rglob("epoch-*"))
    assert {state.state for state in run_states(plan, repo).values()} == {"finished"}
    assert "Read in" in sh(python, "workflow/status.py", "--configfile", *CONFIGS[1:], cwd=repo)  # the command, on the same files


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


#: Training the long run is to take about this many allocations of tests/slurm/long.yaml's one minute.
ALLOCATIONS = 4
#: What an allocation of one minute trains: less its start (the job's Snakemake, imports, the checkpoint's restore)
#: and cluster.stop_before; measured: 37 s on the 2-core AMD EPYC (22 December 2026).
TRAINED_PER_ALLOCATION_S = 35


def test_a_run_longer_than_the_partition_allows_is_trained_over_allocations_exactly(cluster, python, repo, tmp_path):
    overlay = repo / "tests" / "slurm" / "long.yaml"
    configs = ["config.yaml", "tests/slurm/long.yaml"]

    def plan_now():
        config = load_config(*(repo / name for name in configs))
        config["studies"] = selected_studies(config)
        return config, plan_of(config)

    config, plan = plan_now()
    (key,) = plan.specs
    rate = steps_per_second(plan.specs[key], tmp_path)
    epochs = config["studies"]["general"]["epochs"]
    epoch_steps = max(1, round(rate * ALLOCATIONS * TRAINED_PER_ALLOCATION_S / epochs / 32)) * 32  # a2c's rollouts: 32 steps
    text = overlay.read_text()
    overlay.write_text(text.replace("epoch_steps: 32768", f"epoch_steps: {epoch_steps}"))
    config, plan = plan_now()
    (key,) = plan.specs
    spec = plan.specs[key]
    print(f"{rate:.0f} training steps/s here: {epochs} epochs of {epoch_steps} steps")

    # A limit over the partition's: refused before anything is submitted, naming both.
    jobs_before = sh("sacct", "-n", "-X", "-P", "-o", "JobID")
    (repo / "over.yaml").write_text("cluster: {max_runtime: 5}\n")
    command, env = snakemake_slurm(python, cluster["SHORT"], cluster["ACCOUNT"], [*configs, "over.yaml"])
    refused = subprocess.run(["timeout", "-s", "KILL", "300", *command], cwd=repo, env=env, capture_output=True, text=True)
    assert refused.returncode != 0
    assert "'cluster.max_runtime' is 5 minutes, but partition 'short' (MaxTime) allows at most 1 min" in refused.stdout + refused.stderr, refused.stderr[-3000:]
    assert sh("sacct", "-n", "-X", "-P", "-o", "JobID") == jobs_before

    # The same run in one go, beside the cluster's (its own directory, this machine's second core).
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(spec))
    one_go = {name: tmp_path / "one_go" / file for name, file in runs.OUTPUTS.items()}
    reference = subprocess.Popen(
        [sys.executable, "-c", ONE_GO, str(spec_file), json.dumps({k: str(v) for k, v in one_go.items()}), str(tmp_path / "one_go" / "checkpoints")],
        stderr=subprocess.PIPE,
        text=True,
    )
    command, env = snakemake_slurm(python, cluster["SHORT"], cluster["ACCOUNT"], configs, "--until", "train")
    start = time.monotonic()
    done = subprocess.run(["timeout", "-s", "KILL", str(SNAKEMAKE_SECONDS), *command], cwd=repo, env=env, capture_output=True, text=True)
    seconds = time.monotonic() - start
    assert reference.wait(timeout=SNAKEMAKE_SECONDS) == 0, reference.stderr.read()[-3000:]
    output = done.stdout + done.stderr
    assert done.returncode == 0, output[-6000:]

    out = {name: repo / runs.run_outputs(key)[name] for name in runs.OUTPUTS}
    manifest = read_manifest(out["manifest"])
    resumed = manifest["execution"]["resumed_at"]
    print(f"SLURM run over {len(resumed) + 1} allocations in {seconds:.0f} s, resumed at steps {resumed}")
    assert len(resumed) >= 2, (resumed, output[-3000:])  # three allocations at least
    assert any(steps % epoch_steps for steps in resumed)  # stopped inside an epoch
    assert_same_run(spec, one_go, out)
    assert "Trying to restart" not in output  # continuing spent no retry
    # Every allocation was the same SLURM job, requeued: none was a retry's new submission.
    allocations = manifest["execution"]["allocations"]
    assert [a["from_step"] for a in allocations] == [0, *resumed]
    assert len({a["slurm_job_id"] for a in allocations}) == 1 and allocations[0]["slurm_job_id"] is not None

    accounted = [line.split("|") for line in sh("sacct", "-n", "-X", "-P", "-o", "JobID,Partition,TimelimitRaw,State").splitlines()]
    ours = [row for row in accounted if row[1] == cluster["SHORT"]]
    assert ours and all(int(row[2]) <= 1 for row in ours), accounted  # no job asked for more than the partition's minute
    assert {state.state for state in run_states(plan, repo).values()} == {"finished"}


ONE_GO = """
import json, sys
from pathlib import Path
from drlbench.jobs.train import train
spec, out = json.loads(Path(sys.argv[1]).read_text()), json.loads(sys.argv[2])
train(spec, {k: Path(v) for k, v in out.items()}, eval_envs=2, keep_snapshots="all", checkpoint_dir=Path(sys.argv[3]))
"""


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


def test_the_states_the_plugin_misses_are_recognized_on_a_real_cluster(cluster):
    """squeue's and sacct's own words for a cancelled job, a preempted one and one whose request
    exceeds its partition's MaxTime, through drlbench.jobs.slurm.ended_jobs (the executor hook's
    query)."""
    name = "drlbench-states"
    account = ["-A", cluster["ACCOUNT"], "-J", name]
    try:
        never = sbatch(*account, "-p", cluster["SHORT"], "--time=5", "--wrap", "sleep 300")
        low = sbatch(*account, "-p", cluster["PARTITION"], "-c", "2", "--wrap", "sleep 300")
        wait_until(lambda: "RUNNING" in sh("squeue", "-h", "-j", low, "-o", "%T"))
        sbatch("-A", cluster["ACCOUNT"], "-J", "drlbench-urgent", "-p", cluster["URGENT"], "-c", "2", "--wrap", "sleep 1")
        cancelled = sbatch(*account, "-p", cluster["PARTITION"], "--wrap", "sleep 300")
        sh("scancel", cancelled)
        endings = wait_until(lambda: (found := slurm.ended_jobs(name, [never, low, cancelled])) and len(found) == 3 and found)
        assert "PartitionTimeLimit" in endings[never].reason and endings[never].cancel
        assert "preempted" in endings[low].reason
        assert "cancelled" in endings[cancelled].reason and not endings[cancelled].cancel
    finally:
        subprocess.run(["scancel", "-n", name])
