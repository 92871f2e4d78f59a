"""The pipeline through a real SLURM cluster, one node on this machine (tests/slurm/cluster.sh):
`snakemake --executor slurm --workflow-profile profiles/slurm` on a tiny configuration
(tests/slurm/config.yaml) to the report, with one training job's process killed half-way
(SIGKILL), which Snakemake's retry runs again; every run then has its manifest.

Not `scancel`: sacct then reports "CANCELLED by <uid>", which snakemake-executor-plugin-slurm
2.8.0 does not match against its failure states, so it waits on the job forever (a time limit's
TIMEOUT and a node's NODE_FAIL it does match).

Runs only with DRLBENCH_SLURM_TEST=1 (it installs SLURM with apt-get and needs root); .ci/run
sets it where the machine allows. DRLBENCH_SLURM_VENV names a virtual environment that already
has envs/requirements.txt and envs/slurm-requirements.txt; otherwise one is made (about a minute),
unless this interpreter's has the plugin already."""

import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import ROOT

from drlbench.jobs import layout
from drlbench.jobs.status import run_states
from drlbench.plan import runs
from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.studies import plan_of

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
    directory = layout.checkpoint_dir(victim, repo)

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
        killed = None
        deadline = time.monotonic() + KILL_WAIT_SECONDS
        while process.poll() is None and time.monotonic() < deadline:
            if layout.finished_checkpoints(directory):  # half-way: its first checkpoint is on disk
                killed = job_of(victim, layout.heartbeat_path(directory))
                if killed and kill_training(killed):
                    break
                killed = None
            time.sleep(0.2)
        process.wait()
    output = (repo / "snakemake.out").read_text()
    print(f"SLURM run: {time.monotonic() - start:.0f} s, the training process of job {killed} killed")
    assert process.returncode == 0, output[-6000:]
    assert killed, f"never caught {victim} half-way:\n{output[-6000:]}"

    states = sh("sacct", "-n", "-X", "-P", "-o", "JobID,State,Account")
    assert f"{killed}|FAILED" in states, states
    assert all(line.endswith("|" + cluster["ACCOUNT"]) for line in states.splitlines()), states  # the profile's $SBATCH_ACCOUNT
    assert "Trying to restart job" in output or "attempt" in output.lower(), output[-6000:]
    assert (repo / "results/report/report.html").exists()
    for key in plan.specs:
        assert (repo / runs.run_outputs(key)["manifest"]).exists(), key
    # The retry resumed from the checkpoint rather than starting again (the trainer's resume code).
    assert "resuming from checkpoint at step" in log.read_text(), log.read_text()[-3000:]
    assert not (repo / layout.CHECKPOINTS_DIR).exists() or not any((repo / layout.CHECKPOINTS_DIR).rglob("epoch-*"))
    assert {state.state for state in run_states(plan, repo).values()} == {"finished"}
    assert "Read in" in sh(python, "workflow/status.py", "--configfile", *CONFIGS[1:], cwd=repo)  # the command, on the same files
