from pathlib import Path

from drlbench.jobs.logs import job_log
from drlbench.jobs.train import run_job
from drlbench.plan import runs

with job_log(snakemake.log[0]):
    # The rule declares the manifest alone; the run's other files are written beside it.
    outputs = {name: Path(path) for name, path in runs.run_outputs(snakemake.wildcards.run).items()}
    # Execution settings (protocol.eval_envs, protocol.snapshots, cluster): they change neither the
    # rows nor the run's identity, so they are read here rather than passed as params (a change of
    # them retrains nothing).
    run_job(snakemake.params.spec, outputs, snakemake.config["protocol"], snakemake.config["cluster"])
