# The SLURM test's run over several allocations (tests/jobs/test_slurm_cluster.py), merged over config.yaml:
# one a2c run on gym/hopper, four long epochs, in the `short` partition of tests/slurm/cluster.sh
# (MaxTime 1 minute), so that training stops itself inside an epoch before each allocation ends
# and its job requeues itself. The test sets epoch_steps from this machine's measured speed, so
# that training needs about four allocations.
select_studies: [general]
cluster: {max_runtime: 1, checkpoint_every: 0.25, stop_before: 0.25}
protocol: {eval_envs: 2}
studies:
  general:
    environments: [gym/hopper]
    algorithms: [a2c]
    variants: [default]
    variants_for: {}
    seeds: 1
    epochs: 4
    epoch_steps: 32768
