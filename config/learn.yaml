# See it learn: one task, the thesis's hyperparameters and networks (no scaling), SAC at three
# seeds and PPO2 at five; how long `snakemake --cores 2` takes, per machine and date, is in
# docs/performance.md. Over config.yaml:
#   snakemake --cores 2 --configfile config.yaml config/learn.yaml
# Its results go to results/ beside the embedded default's; the runs are keyed by what they
# are, so neither overwrites the other.
#
# The protocol of Section 3.1 with smaller numbers: epochs of 4096 training steps (thesis:
# 32768), after each the greedy policy evaluated over 4096 steps (thesis: 16384; a longer budget
# than the thesis's half epoch, so that several episodes count once the policy stays up).
# The algorithms, steps and seeds were chosen by measurement on the 2-core Intel Xeon,
# 17 December 2026 (docs/performance.md, its table and history of that day): SAC with the
# thesis's (400, 300) networks, 24576 steps, 3 seeds; PPO2 with its (32, 32), 65536 steps,
# 5 seeds (its untrained policies' returns vary so much between seeds that 3 seeds left its
# clear gain short of significance). TD3 and TRPO learned too, but not significantly at 3 seeds
# in that first run.
protocol:
  epoch_steps: 4096
  eval_steps: 4096
  eval_envs: 4
select_studies: [learning, learning_on_policy]
studies:
  learning:
    title: See it learn, off-policy (Gym Hopper, the thesis's hyperparameters)
    note: >-
      Does SAC learn on a laptop, in minutes? Gym Hopper, the thesis's hyperparameters and
      (400, 300) networks, three seeds, 6 epochs of 4096 steps (24576 steps, 0.75% of the
      thesis's 3276800). It starts learning after the thesis's random warm-up (learning_starts:
      10000 steps), so the curve is flat until then.
    environments: [gym/hopper]
    algorithms: [sac]
    variants: [default]
    seeds: 3
    epochs: 6
    figures: {one_per_metric: true}
  learning_on_policy:
    title: See it learn, on-policy (Gym Hopper, the thesis's hyperparameters)
    note: >-
      PPO2 needs more steps and costs less per step: 8 epochs of 8192 steps (65536 steps, 32
      updates of 2048 samples), the thesis's hyperparameters and (32, 32) networks, input
      normalization as the thesis's Gym Hopper figures (Figure 4.1), five seeds.
    environments: [gym/hopper]
    algorithms: [ppo2]
    variants: [normalized]
    epoch_steps: 8192
    seeds: 5
    epochs: 8
    figures: {one_per_metric: true}
scaling:
  enabled: false
statistics:
  published_study: learning
  last_fraction: 0.3      # "the later epochs": the last 2 of 6 (learning) and 2 of 8 (learning_on_policy)
