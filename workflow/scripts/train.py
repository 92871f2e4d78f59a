from pathlib import Path

from drlbench.jobs.logs import job_log
from drlbench.jobs.train import train
from drlbench.plan import runs

with job_log(snakemake.log[0]):
    # The rule declares the manifest alone; the run's other files are written beside it.
    outputs = {name: Path(path) for name, path in runs.run_outputs(snakemake.wildcards.run).items()}
    # Execution settings: they change neither the rows nor the run's identity, so they are read
    # here rather than passed as params (a change of them retrains nothing).
    protocol = snakemake.config["protocol"]
    train(snakemake.params.spec, outputs, eval_envs=protocol["eval_envs"], keep_snapshots=protocol["snapshots"])
