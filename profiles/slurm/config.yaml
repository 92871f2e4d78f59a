# The cluster profile: snakemake --executor slurm --workflow-profile profiles/slurm
# (with envs/slurm-requirements.txt installed). A workflow profile given replaces
# profiles/default rather than adding to it, so the default's settings are repeated here.
executor: slurm
jobs: 200                  # jobs queued or running at once
# Account and partition are the user's: Snakemake expands environment variables in resource
# values, so `export SBATCH_ACCOUNT=... SBATCH_PARTITION=...` (sbatch's own variables) sets them,
# or `--default-resources slurm_account=... slurm_partition=...` on the command line.
default-resources:
  slurm_account: $SBATCH_ACCOUNT
  slurm_partition: $SBATCH_PARTITION
# A job that fails (a node failure, an out-of-memory kill, a cancelled or preempted job, one that
# could never start: drlbench.jobs.slurm) is submitted again, up to twice, and training resumes
# from its checkpoint; no attempt asks for more than cluster.max_runtime. A run longer than that
# is not a failure: its job requeues itself before its time limit and goes on in a new allocation
# under the same job id, spending no retry (drlbench.jobs.allocation).
retries: 2
# --requeue on every job, so that a long run's job may requeue itself (and SLURM requeues it after
# a node failure) whatever the cluster's JobRequeue default.
slurm-requeue: true
# A run that fails on every attempt stops the others from nothing: the rest go on.
keep-going: true
rerun-incomplete: true
show-failed-logs: true
# Finished training is never rerun for an edited script or a new software environment, only for a
# changed spec (params) or inputs; see docs/cluster.md.
rerun-triggers: [mtime, params, input]
latency-wait: 60           # shared file systems show a job's outputs late
