# The golden cases (workflow/golden.py, docs/protocol.md's "Golden rows"): the one table they all
# derive from. Each case is one label of a `golden` study over the embedded default (config.yaml):
# an environment, an algorithm and a variant, trained for `steps.total` steps with tiny numbers.
# From these rows alone come the golden study (every case's environment and algorithm), the time
# limit of every environment a case names (`steps.limit`, after the registry's wrappers), and the
# pairs of tests/test_golden.py's switch test (a case that `flips` a switch of another case).
#
# A new algorithm: its row under `algorithms` and a case under `cases`, then
#   python workflow/golden.py --write --case NAME
# and commit the new tables and golden.json. `what` is recorded in golden.json; editing a row of
# an existing case changes its spec, so regenerate it (--write --case NAME) too.

#: Training steps, the evaluation interval, the evaluation budget, and the steps every case's
#: episodes end after at most (a time_limit wrapper): several evaluation episodes count within the
#: budget, and training episodes are truncated.
steps: {total: 256, every: 128, eval_steps: 300, limit: 50}

#: Over config.yaml's protocol (protocol.eval_steps is steps.eval_steps).
protocol: {threads: 1, entropy_samples: 16, entropy_seed: 0, sac_entropy: gaussian}

#: Over config.yaml's variants: the cases' own.
variants:
  bootstrap: {time_limits: bootstrap}
  constant: {hyperparameters: {learning_rate: &a2c_initial 0.01}}   # a2c's initial rate, constant

#: Per algorithm, its tiny numbers as scaling overrides (so that the variants apply on top): (8, 8)
#: networks, few steps per update, and ten times the registry's learning rates: so few steps at
#: the thesis's rates move the policy so little that a switch of the training (time limits, a
#: schedule) changes the rows by less than the tolerance; at these it changes them by far more
#: (tests/test_golden.py checks each switch). TRPO's cg_damping is 0.1 (sb3-contrib's default,
#: Stable Baselines 2's is 0.01): at 0.01 its conjugate gradient amplified another CPU code path's
#: rounding to 4e-4 of the returns.
algorithms:
  a2c:
    hyperparameters: {learning_rate: {schedule: linear, initial: *a2c_initial}, n_steps: 32, policy_kwargs: &on_policy {net_arch: {pi: [8, 8], vf: [8, 8]}}}
  trpo:
    hyperparameters: {learning_rate: 0.0025, n_steps: 128, cg_damping: 0.1, policy_kwargs: *on_policy}
  ppo1:
    hyperparameters: {learning_rate: {schedule: linear, initial: 0.003}, n_steps: 128, batch_size: 32, n_epochs: 2, policy_kwargs: *on_policy}
  ppo2:
    n_envs: 2
    hyperparameters: {learning_rate: 0.003, n_steps: 64, batch_size: 32, n_epochs: 2, policy_kwargs: *on_policy}
  ddpg:
    hyperparameters:
      {learning_rate: 0.001, critic_learning_rate: 0.01, buffer_size: 2048, batch_size: 32, learning_starts: 64, train_freq: 64, gradient_steps: 16,
       policy_kwargs: &off_policy_nets {net_arch: {pi: [8, 8], qf: [8, 8]}}}
  td3:
    hyperparameters: {learning_rate: 0.01, buffer_size: 2048, batch_size: 32, learning_starts: 64, train_freq: 64, gradient_steps: 16, policy_kwargs: *off_policy_nets}
  sac:
    hyperparameters: {learning_rate: 0.003, buffer_size: 2048, batch_size: 32, learning_starts: 64, train_freq: 1, gradient_steps: 1, policy_kwargs: *off_policy_nets}
  tqc:
    hyperparameters:
      {learning_rate: 0.003, buffer_size: 2048, batch_size: 32, learning_starts: 64, train_freq: 1, gradient_steps: 1, policy_kwargs: {net_arch: [8, 8], n_quantiles: 5}}
  crossq:
    hyperparameters: {learning_rate: 0.01, buffer_size: 2048, batch_size: 32, learning_starts: 64, train_freq: 1, gradient_steps: 1, policy_kwargs: *off_policy_nets}
  recurrent_ppo:
    hyperparameters: {learning_rate: 0.003, n_steps: 32, batch_size: 32, n_epochs: 2, policy_kwargs: {net_arch: {pi: [8, 8], vf: [8, 8]}, lstm_hidden_size: 8}}

#: The cases, in the order they are listed and checked. Every algorithm class runs on some library,
#: every library with an on-policy and an off-policy class. `protocol`: the case's overrides of the
#: protocol above. `flips: {switch: NAME, of: CASE}`: this case differs from CASE by that switch
#: alone, so that their rows must differ by far more than the tolerance.
cases:
  a2c-gym: {environment: gym/hopper, algo: a2c, variant: default, what: "stable_baselines3.A2C, TensorFlow's RMSProp, 'linear' learning rate, time limits terminal"}
  a2c-normalized-gym:
    {environment: gym/hopper, algo: a2c, variant: normalized, what: "A2C with observation normalization (VecNormalize, clip 10)",
     flips: {switch: "input normalization", of: a2c-gym}}
  a2c-constant-gym:
    {environment: gym/hopper, algo: a2c, variant: constant, what: "A2C with a constant learning rate: the 'linear' schedule's switch",
     flips: {switch: "the 'linear' schedule", of: a2c-gym}}
  trpo-gym: {environment: gym/hopper, algo: trpo, variant: default, what: drlbench.protocol.sb2.TRPO}
  trpo-sb3-gym: {environment: gym/hopper, algo: trpo, variant: sb3, what: "sb3_contrib.TRPO, time limits bootstrapped"}
  ppo1-gym: {environment: gym/hopper, algo: ppo1, variant: default, what: "drlbench.protocol.sb2.PPO1, 'linear' learning rate and clip range"}
  ppo1-sb3-gym: {environment: gym/hopper, algo: ppo1, variant: sb3, what: "stable_baselines3.PPO (PPO1's sb3 variant)"}
  ppo2-gym: {environment: gym/hopper, algo: ppo2, variant: default, what: "drlbench.protocol.sb2.PPO2, 2 training environments"}
  ddpg-gym: {environment: gym/hopper, algo: ddpg, variant: default, what: "drlbench.protocol.sb2.DDPG with SB2 DDPG's own floored normalizer"}
  ddpg-sb3-gym: {environment: gym/hopper, algo: ddpg, variant: sb3, what: "drlbench.protocol.ddpg_two_rates.DDPG with VecNormalize and a random warm-up"}
  td3-gym: {environment: gym/hopper, algo: td3, variant: default, what: drlbench.protocol.sb2.TD3}
  td3-sb3-gym: {environment: gym/hopper, algo: td3, variant: sb3, what: stable_baselines3.TD3}
  sac-gym: {environment: gym/hopper, algo: sac, variant: default, what: "drlbench.protocol.sb2.SAC, entropy of the Gaussian before the tanh (sac_entropy: gaussian)"}
  sac-squashed-gym:
    {environment: gym/hopper, algo: sac, variant: default, what: "drlbench.protocol.sb2.SAC, Monte-Carlo entropy after the tanh (sac_entropy: squashed)",
     protocol: {sac_entropy: squashed}, flips: {switch: "SAC's entropy", of: sac-gym}}
  sac-sb3-gym: {environment: gym/hopper, algo: sac, variant: sb3, what: stable_baselines3.SAC}
  tqc-gym: {environment: gym/hopper, algo: tqc, variant: default, what: "sb3_contrib.TQC: the kept quantiles' mean as the value"}
  crossq-gym: {environment: gym/hopper, algo: crossq, variant: default, what: "sb3_contrib.CrossQ: batch renormalization, evaluated in evaluation mode"}
  recurrent_ppo-gym:
    {environment: gym/hopper, algo: recurrent_ppo, variant: default,
     what: "sb3_contrib.RecurrentPPO (MlpLstmPolicy): the actor's LSTM state carried through the evaluation, V(s0) from a zero state"}
  ppo2-pybullet: {environment: pybullet/hopper, algo: ppo2, variant: default, what: drlbench.protocol.sb2.PPO2 on PyBullet}
  td3-pybullet: {environment: pybullet/hopper, algo: td3, variant: default, what: drlbench.protocol.sb2.TD3 on PyBullet}
  a2c-dmc: {environment: dmc/cheetah, algo: a2c, variant: default, what: "A2C on DeepMind Cheetah, time limits terminal (SB2)"}
  a2c-bootstrap-dmc:
    {environment: dmc/cheetah, algo: a2c, variant: bootstrap, what: "the same with time limits bootstrapped (SB3): the time-limit switch",
     flips: {switch: "time limits, on-policy rollout", of: a2c-dmc}}
  sac-dmc: {environment: dmc/cheetah, algo: sac, variant: default, what: "drlbench.protocol.sb2.SAC on DeepMind Cheetah, time limits terminal"}
  sac-bootstrap-dmc:
    {environment: dmc/cheetah, algo: sac, variant: bootstrap, what: "the same with time limits bootstrapped (the replay buffer's timeouts)",
     flips: {switch: "time limits, replay buffer", of: sac-dmc}}
