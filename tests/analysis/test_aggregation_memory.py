"""The aggregates at a tenth of the thesis's size (480 runs, 2.2 million episode rows) stay far
below the few GB of a login node, so that a regression in memory fails here rather than there.
The peak is the kernel's high-water mark of the child's resident memory (VmHWM: ru_maxrss would
carry over the forking test process's own peak through exec): an address-space cap (prlimit
--as) would count the 2.4 GB the imports reserve but never touch."""

import json
import subprocess
import sys

import pytest
from helpers import ROOT

pytestmark = pytest.mark.slow

#: MB. The aggregates of the general and normalization studies at a tenth of the thesis's size
#: in one process: 330 MB here (970 MB with the pandas aggregation of before, which held every row).
CAP_MB = 600

CHILD = """
import json, os, sys
from drlbench.analysis.aggregation import aggregate_study
from drlbench.plan import runs
from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.studies import plan_of, study_steps

config = load_config(*sys.argv[2:])
config["studies"] = selected_studies(config)
plan = plan_of(config)
os.chdir(sys.argv[1])
for study in ("general", "normalization"):
    keys = [key for key in plan.keys_of(study) if os.path.exists(runs.run_outputs(key)["manifest"])]
    epoch_steps, total = study_steps(config, study)
    files = {name: [runs.run_outputs(key)[name] for key in keys] for name in ("evaluation", "manifest")}
    aggregate_study(plan.index(study), files["evaluation"], epoch_steps, total // epoch_steps, True, files["manifest"])
hwm = next(line for line in open("/proc/self/status") if line.startswith("VmHWM:"))
print(json.dumps({"runs": len(keys), "peak_mb": int(hwm.split()[1]) / 1024}))
"""


def test_the_aggregates_of_a_tenth_of_the_thesis_stay_under_the_cap(tmp_path):
    from benchmarks.synthetic import fabricate

    configs = [str(ROOT / "config.yaml"), str(ROOT / "config" / "thesis.yaml")]
    rows = fabricate(tmp_path, configs, 0.1)
    assert rows > 2_000_000
    result = subprocess.run([sys.executable, "-c", CHILD, str(tmp_path), *configs], capture_output=True, text=True, check=True)
    measured = json.loads(result.stdout.splitlines()[-1])
    assert measured["runs"] > 0
    assert measured["peak_mb"] < CAP_MB, f"{measured['peak_mb']:.0f} MB at a tenth of the thesis's size (cap {CAP_MB} MB)"
