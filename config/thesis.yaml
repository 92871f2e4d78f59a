# The thesis's scale: `snakemake --configfile config/thesis.yaml` (on a cluster). Merged over
# config.yaml: the registry there already holds Table 3.1; this restores the protocol's numbers
# (Section 3.1: epochs of 32768 steps, 16384 evaluation steps, 100 epochs, 25 seeds) and turns
# the miniature's scaling off. 7 algorithms x 12 environments x 25 seeds = 2100 training runs.
protocol:
  epoch_steps: 32768
  eval_steps: 16384
  eval_envs: 16
studies:
  general:
    environments: [gym/hopper, gym/walker, gym/cheetah, gym/ant,
                   pybullet/hopper, pybullet/walker, pybullet/cheetah, pybullet/ant,
                   dmc/hopper, dmc/walker, dmc/cheetah, dmc/ant]
    algorithms: [a2c, trpo, ppo1, ppo2, ddpg, td3, sac]
    variants: [default]
    seeds: 25
    epochs: 100
scaling:
  enabled: false
