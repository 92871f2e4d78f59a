# The SLURM test's single run (tests/jobs/test_slurm_cluster.py: adoption, an injected read error, a
# held job, a drained node, an association's limit), merged over config.yaml and .test/config.yaml:
# one a2c run on gym/hopper of two epochs of 128 steps (seconds); the tests that need it longer set
# epochs and epoch_steps in an overlay of their own from this machine's measured speed.
select_studies: [general]
studies:
  general:
    environments: [gym/hopper]
    algorithms: [a2c]
    variants: [default]
    variants_for: {}
    seeds: 1
    epochs: 2
