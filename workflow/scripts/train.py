from pathlib import Path

from drlbench.jobs.logs import job_log
from drlbench.jobs.train import train

with job_log(snakemake.log[0]):
    outputs = {name: Path(path) for name, path in snakemake.output.items()}
    # Execution settings: they change neither the rows nor the run's identity, so they are read
    # here rather than passed as params (a change of them retrains nothing).
    protocol = snakemake.config["protocol"]
    train(snakemake.params.spec, outputs, eval_envs=protocol["eval_envs"], keep_snapshots=protocol["snapshots"])
