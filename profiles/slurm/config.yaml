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
# A job killed by its time limit, a preemption or a node failure is submitted again, asking for
# `attempt` times its runtime (workflow/rules/common.smk); training resumes from its checkpoint.
retries: 2
rerun-incomplete: true
show-failed-logs: true
# Finished training is never rerun for an edited script or a new software environment, only for a
# changed spec (params) or inputs; see docs/cluster.md.
rerun-triggers: [mtime, params, input]
latency-wait: 60           # shared file systems show a job's outputs late
