# The test configuration (the snakemake-workflows convention): every study of config.yaml, with
# fewer runs and steps than the embedded default, merged over config.yaml. CI runs it through tests/test_pipeline.py; to run it by hand:
#   snakemake --cores 2 --configfile config.yaml .test/config.yaml --directory .test
protocol: {epoch_steps: 128, eval_steps: 1000, eval_envs: 4}
studies:
  general:
    environments: [gym/hopper, dmc/cheetah]
    algorithms: [a2c, trpo, ddpg, sac]
    seeds: 2
    epochs: 2
  contenders:              # TQC and CrossQ against the general study's runs on one task
    environments: [gym/hopper]
    algorithms: [a2c, trpo, ddpg, sac, tqc, crossq]
    seeds: 2
    epochs: 2
  normalization:           # 64-step epochs: trpo's runs are the general study's, read at every other point
    environments: [gym/hopper]
    algorithms: [a2c, trpo]
    epoch_steps: 64
    epochs: 6
    seeds: 2
  network:                 # big = the general study's runs
    environments: [gym/hopper]
    algorithms: [ddpg, sac]
    seeds: 2
    epochs: 2
  port:                    # both arms of the off-policy and on-policy rows whose updates differ most
    environments: [dmc/cheetah]
    algorithms: [trpo, sac]
    seeds: 1
    epochs: 2
scaling:
  algorithms:
    trpo: {hyperparameters: {n_steps: 64}}
    sac: {hyperparameters: {learning_starts: 32}}
    ddpg: {hyperparameters: {train_freq: 64, gradient_steps: 32}}
    tqc: {hyperparameters: {learning_starts: 32, policy_kwargs: {net_arch: [64, 64]}}}
    crossq: {hyperparameters: {learning_starts: 32, policy_kwargs: {net_arch: {pi: [64, 64], qf: [256, 256]}}}}
