"""The fixtures of the tests on the real SLURM cluster (tests/jobs/slurm_cluster.py has their
helpers): the cluster, an interpreter with the SLURM plugin, a fresh copy of the repository, and
this machine's training speed."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import ROOT
from slurm_cluster import ONE_RUN, copy_repo, planned, steps_per_second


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


@pytest.fixture
def fresh_repo(tmp_path):
    """A copy of the repository of this test's own: its results/ and .snakemake/ start empty."""
    return copy_repo(tmp_path / "repo")


@pytest.fixture(scope="module")
def rate(tmp_path_factory):
    """This machine's training steps per second for tests/slurm/one_run.yaml's run."""
    *_, spec = planned(ROOT, ONE_RUN)
    return steps_per_second(spec, tmp_path_factory.mktemp("rate"))
