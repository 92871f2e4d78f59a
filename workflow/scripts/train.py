from pathlib import Path

from drlbench.jobs import tracking
from drlbench.jobs.logs import job_log
from drlbench.jobs.train import run_job
from drlbench.plan import runs

with job_log(snakemake.log[0]):
    # The rule declares the manifest alone; the run's other files are written beside it.
    outputs = {name: Path(path) for name, path in runs.run_outputs(snakemake.wildcards.run).items()}
    # Execution settings (protocol.eval_envs, protocol.snapshots, cluster): they change neither the
    # rows nor the run's identity, so they are read here rather than passed as params (a change of
    # them retrains nothing).
    spec = snakemake.params.spec
    # W&B's group, where DRLBENCH_WANDB_PROJECT is set: the studies that read the run (the job
    # plans every study to find them, so not otherwise).
    group = tracking.study_group(snakemake.config, spec["key"]) if tracking.project() else None
    run_job(spec, outputs, snakemake.config["protocol"], snakemake.config["cluster"], group=group)
