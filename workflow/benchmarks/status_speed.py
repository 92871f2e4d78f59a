"""How long `python workflow/status.py --configfile config/thesis.yaml` takes half-way through:
half of the thesis's runs finished, a fifth with a checkpoint (of which a fifth running and a
tenth failed), fabricated in a temporary directory. Prints the median wall time of 3."""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from drlbench.jobs import checkpoint_paths
from drlbench.plan import runs
from drlbench.plan.config import ROOT, load_config, selected_studies
from drlbench.plan.studies import plan_of


def fabricate(root: Path, keys: list[str]) -> None:
    for i, key in enumerate(keys):
        if i % 2 == 0:
            manifest = root / runs.run_outputs(key)["manifest"]
            manifest.parent.mkdir(parents=True)
            manifest.write_text("{}")
        elif i % 5 == 1:
            directory = checkpoint_paths.checkpoint_dir(key, root)
            (directory / "snapshots").mkdir(parents=True)
            checkpoint_paths.checkpoint_at(directory, 32768 * (i % 50)).mkdir()
            beat = checkpoint_paths.heartbeat_path(directory)
            beat.write_text(json.dumps({"host": "node", "pid": i, "slurm_job_id": str(i)}))
            if i % 25 != 1:
                os.utime(beat, (time.time() - 3600,) * 2)
            if i % 50 == 11:
                checkpoint_paths.failure_path(directory).write_text(json.dumps({"error": "RuntimeError", "signal": None, "timesteps": 0, "time": ""}))


def main() -> None:
    config = load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")
    config["studies"] = selected_studies(config)
    keys = list(plan_of(config).specs)
    with tempfile.TemporaryDirectory() as tmp:
        fabricate(Path(tmp), keys)
        command = [sys.executable, str(ROOT / "workflow" / "status.py"), "--configfile", str(ROOT / "config" / "thesis.yaml"), "--directory", tmp]
        times = []
        for _ in range(3):
            started = time.perf_counter()
            output = subprocess.run(command, capture_output=True, text=True, check=True).stdout
            times.append(time.perf_counter() - started)
    print(output)
    print(f"{len(keys)} runs; wall s: median {statistics.median(times):.1f}, all {' '.join(f'{t:.1f}' for t in times)}")


if __name__ == "__main__":
    main()
