import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench.logs import job_log  # noqa: E402
from drlbench.training import train  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    outputs = {name: Path(path) for name, path in snakemake.output.items()}  # noqa: F821
    # Execution settings: they change neither the rows nor the run's identity, so they are read
    # here rather than passed as params (a change of them retrains nothing).
    protocol = snakemake.config["protocol"]  # noqa: F821
    train(snakemake.params.spec, outputs, eval_envs=protocol["eval_envs"], keep_snapshots=protocol["snapshots"])  # noqa: F821
