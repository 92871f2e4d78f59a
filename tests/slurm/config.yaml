# The SLURM test's configuration (tests/jobs/test_slurm_cluster.py), merged over config.yaml and
# .test/config.yaml: the general study alone, a2c and trpo on gym/hopper, one seed, 30 epochs of
# 128 steps (seconds each), long enough that trpo's run can be cancelled half-way and retried.
select_studies: [general]
studies:
  general:
    environments: [gym/hopper]
    algorithms: [a2c, trpo]
    seeds: 1
    epochs: 30
