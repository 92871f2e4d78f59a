"""Finished runs stay finished: every run key and every train job's params (its spec) of the
default, `.test` and thesis configurations, byte for byte against the snapshot taken before the
cluster work (issue 26) began. A change here retrains the thesis; if one is meant, rewrite the
snapshot with `DRLBENCH_WRITE_RUN_SNAPSHOT=1 python -m pytest tests/plan/test_run_keys_snapshot.py`
and say why in the commit."""

import gzip
import hashlib
import json
import os

import pytest
from helpers import ROOT

from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.runs import canonical_json
from drlbench.plan.studies import plan_of

SNAPSHOT = ROOT / "tests" / "data" / "run_specs.json.gz"
CONFIGURATIONS = {
    "default": ["config.yaml"],
    "test": ["config.yaml", ".test/config.yaml"],
    "thesis": ["config.yaml", "config/thesis.yaml"],
}


def specs_of(files):
    """{run key: SHA-256 of the train rule's `spec` param, as canonical JSON} for a configuration."""
    config = load_config(*(ROOT / name for name in files))
    config["studies"] = selected_studies(config)
    plan = plan_of(config)
    return {key: hashlib.sha256(canonical_json(spec).encode()).hexdigest() for key, spec in sorted(plan.specs.items())}


@pytest.mark.parametrize("name", sorted(CONFIGURATIONS))
def test_run_keys_and_train_params_are_unchanged(name):
    current = specs_of(CONFIGURATIONS[name])
    if os.environ.get("DRLBENCH_WRITE_RUN_SNAPSHOT") == "1":
        stored = json.loads(gzip.decompress(SNAPSHOT.read_bytes())) if SNAPSHOT.exists() else {}
        stored[name] = current
        SNAPSHOT.write_bytes(gzip.compress(json.dumps(stored, indent=0, sort_keys=True).encode(), mtime=0))
    snapshot = json.loads(gzip.decompress(SNAPSHOT.read_bytes()))[name]
    assert sorted(current) == sorted(snapshot), (
        f"run keys moved: {sorted(set(current) ^ set(snapshot))[:5]} ({len(set(current) - set(snapshot))} new, {len(set(snapshot) - set(current))} gone)"
    )
    changed = [key for key in snapshot if current[key] != snapshot[key]]
    assert not changed, f"{len(changed)} train jobs' params changed, e.g. {changed[:3]}"
    assert len(current) > 0
