"""A dry run of the thesis configuration with a damaged finished run on disk: the run is listed
among the jobs to run, and no file changes; only the workflow's main process looks for damage."""

import json
import os
import subprocess
import sys

import pytest
from helpers import ROOT

from drlbench.plan import runs

pytestmark = pytest.mark.slow

CONFIGS = [ROOT / "config.yaml", ROOT / "config" / "thesis.yaml"]


def tree_state(root):
    return {path: (path.stat().st_size, path.stat().st_mtime_ns) for path in root.rglob("*")}


def train_jobs(result):
    for line in (result.stdout + result.stderr).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == "train" and parts[1].isdigit():
            return int(parts[1])
    raise AssertionError(result.stdout[-3000:] + result.stderr[-3000:])


def test_a_dry_run_lists_a_damaged_run_and_changes_no_file(thesis_config, tmp_path):
    from drlbench.plan.studies import plan_of

    plan = plan_of(thesis_config)
    key = next(iter(plan.specs))
    manifest = tmp_path / runs.run_outputs(key)["manifest"]
    manifest.parent.mkdir(parents=True)
    manifest.write_text(json.dumps({"key": key, "files": {"evaluation.parquet": 10}}))  # a finished run, its table gone
    os.utime(manifest, ns=(10**18, 10**18))
    before = tree_state(tmp_path / "results")
    command = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path), "--configfile", *map(str, CONFIGS)]
    result = subprocess.run([*command, "-n", "--quiet", "rules"], capture_output=True, text=True, cwd=tmp_path, check=True)
    said = result.stdout + result.stderr
    assert f"{runs.run_dir(key)}: evaluation.parquet is missing; it is trained again (its manifest would be set aside)" in said
    assert train_jobs(result) == len(plan.specs)  # the damaged run among them
    assert tree_state(tmp_path / "results") == before
