# The thesis's scale: `snakemake --configfile config/thesis.yaml` (on a cluster). Merged over
# config.yaml, whose registry already holds Table 3.1 and whose general study already holds the
# captions' normalization choices. This restores the protocol's numbers (Section 3.1: epochs of
# 32768 steps, 16384 evaluation steps, 25 seeds), runs the three studies of Chapter 4 at full
# size with the port and contenders studies beside them, and turns the miniature's scaling off.
# `snakemake --cores 1 plan --configfile config/thesis.yaml` prints the runs, steps, core-hours
# and disk this takes (docs/cluster.md holds a copy, checked against the planner).
protocol:
  epoch_steps: 32768
  eval_steps: 16384
  eval_envs: 16
  snapshots: {every: 10}   # every 10th evaluation point and the last (their disk, and all of them: `snakemake plan`)
studies:
  general:                 # Section 4.1, Figures 4.1-4.19
    environments: &all_twelve
      [gym/hopper, gym/walker, gym/cheetah, gym/ant,
       pybullet/hopper, pybullet/walker, pybullet/cheetah, pybullet/ant,
       dmc/hopper, dmc/walker, dmc/cheetah, dmc/ant]
    seeds: 25
    epochs: 100
  normalization:           # Section 4.2, Figures 4.20-4.31 (see its note in config.yaml)
    environments: *all_twelve
    algorithms: [a2c, trpo, ppo1, ppo2]
    seeds: 25
    epoch_steps: 16384
    epochs: 350
  network:                 # Section 4.3, Figures 4.32-4.34
    environments: [gym/hopper, gym/cheetah, gym/ant]
    algorithms: [ddpg, td3, sac]
    seeds: 25
    epochs: 100
  contenders:              # beyond the thesis: TQC and CrossQ against the seven (the general study's runs, seeds 0-9)
    environments: *all_twelve
    # 10 seeds, not 25: on one CPU thread CrossQ and TQC train far fewer steps per second than
    # the seven (the throughput table), so even at 10 seeds their runs cost more core-hours than
    # all the rest of the plan together (`snakemake plan`; tests/test_docs_numbers.py checks it).
    seeds: 10
    epochs: 100
  port:                    # beyond the thesis: Stable Baselines 2.10 against Stable-Baselines3
    environments: [gym/hopper, gym/cheetah, dmc/cheetah]   # terminations; Gym's fixed horizon; shimmy's truncation
    algorithms: [a2c, trpo, ppo1, ppo2, ddpg, td3, sac]
    seeds: 25
    epochs: 100
scaling:
  enabled: false
statistics:
  last_fraction: 0.1      # "the later epochs": the last 10 of 100 epochs (general, network, port), 35 of 350 (normalization)
