# The embedded default: the thesis ("Benchmarking Deep Reinforcement Learning Algorithms") in
# miniature, to see the whole pipeline work while you wait (`snakemake --cores 2`, minutes on two
# cores: README). The general study runs all 7 algorithm rows on one task of each of the three
# libraries, 2 seeds; the other studies make their point on one task with fewer algorithms, and
# share runs with it. The protocol's numbers are scaled down: every value that differs from the
# thesis's, and what each study leaves out, is listed in the report's scaling table. Learning
# itself takes longer: config/learn.yaml (minutes, per machine: README). The thesis's scale: config/thesis.yaml.
#
# Two parts:
#   WHAT RUNS, first: the studies (environments x algorithms x variants x seeds, for so many
#     epochs), the protocol's numbers, the statistics and the cluster. This is what you edit, or
#     override in an overlay: `snakemake --cores 2 --configfile config.yaml my.yaml`.
#   WHAT EXISTS, below it: the registry of environments, algorithms and variants, which the studies
#     name, and the miniature's scaling. Add a task or an algorithm there, or in an overlay
#     (docs/studies.md).
# A key left out takes its default from workflow/schemas/config.schema.yaml.

# ==============================================================================================
# WHAT RUNS
# ==============================================================================================

# select_studies: [general]   # only these studies (default: all below); or --config select_studies=[general]

# Which runs to make: the three studies of Chapter 4 in miniature, and two beyond the thesis (port,
# contenders). A study is environments x algorithms x variants x seeds for `epochs` epochs;
# `variants_for` names other variants per environment and algorithm. A run that several studies
# need is trained once (drlbench.plan.runs).
studies:
  general:
    title: General benchmark (Section 4.1)
    environments: [gym/hopper, pybullet/hopper, dmc/cheetah]
    algorithms: [a2c, trpo, ppo1, ppo2, ddpg, td3, sac]
    variants: [default]
    # Input normalization per task as the captions of Figures 4.1-4.19 name it; not listed: unnormalized.
    variants_for: &general_variants
      gym/hopper: &on_policy_normalized {a2c: [normalized], trpo: [normalized], ppo1: [normalized], ppo2: [normalized]}
      gym/walker: *on_policy_normalized
      gym/cheetah: *on_policy_normalized
      gym/ant: {a2c: [normalized]}
      pybullet/hopper: {a2c: [normalized], ppo2: [normalized]}
      pybullet/walker: {trpo: [normalized], ppo1: [normalized], ppo2: [normalized]}
      pybullet/cheetah: {a2c: [normalized], trpo: [normalized], ppo1: [normalized]}
      dmc/hopper: *on_policy_normalized
      dmc/walker: *on_policy_normalized
      dmc/cheetah: *on_policy_normalized
      dmc/ant: *on_policy_normalized
    seeds: 2              # a count n means seeds 0..n-1; a list names them
    epochs: 2
    figures: {one_per_metric: true}   # Figures 4.1-4.19: one per task and metric
  normalization:
    title: Input normalization (Section 4.2)
    note: >-
      The thesis trains this study for "350 epochs (5734400 training steps)". Elsewhere an epoch is
      32768 steps ("100 epochs, which corresponds to 3276800 total training steps"), but
      5734400 = 350 x 16384 (= 175 x 32768). Both stated numbers are kept: 350 evaluations over
      5734400 steps, i.e. epochs of 16384 steps in this study. Evaluation points are keyed by
      training steps, so this study's runs at 16384-step epochs and the general study's at
      32768-step epochs share their evaluations.
    environments: [gym/hopper]
    algorithms: [ppo2]    # the miniature's; thesis: the four on-policy rows (config/thesis.yaml)
    variants: [normalized, unnormalized]
    epoch_steps: 128      # half the general study's epoch, as 16384 is of 32768
    epochs: 7             # 896 steps, 1.75 times the general study's, as in the thesis
    seeds: 2
    contrast: [normalized, unnormalized]   # the report's final-epoch difference table
    figures:              # Figures 4.20-4.31: per task, A2C; TRPO; PPO1 and PPO2
      groups: {a2c: [a2c], trpo: [trpo], ppo: [ppo1, ppo2]}
      metrics: [discounted_return, return]
      one_per_metric: false
  network:
    title: Network size (Section 4.3)
    environments: [gym/hopper]
    algorithms: [sac]     # the miniature's; thesis: DDPG and TD3 too
    variants: [small, big]
    seeds: 2
    epochs: 2
    contrast: [big, small]
    figures:              # Figures 4.32-4.34: per task, the three with small and big networks
      groups: {off_policy: [ddpg, td3, sac]}
      metrics: [discounted_return, return]
      one_per_metric: false
  port:
    title: Stable Baselines 2.10 against Stable-Baselines3 (beyond the thesis)
    note: >-
      How much does moving from the thesis's library, Stable Baselines 2.10 (TensorFlow), to
      Stable-Baselines3 change benchmark results? Every algorithm runs in both arms with the same
      seeds, protocol, environments and hyperparameters: `default`, Stable Baselines 2.10's
      behaviour (the thesis configuration), and `sb3`, Stable-Baselines3's own (each algorithm's
      `variants.sb3`: what this pipeline ran before the port). The arms differ by everything the
      mapping table lists for that algorithm, time limits included. Input normalization is each
      algorithm's own (off for the on-policy four, DDPG's own normalizer on). The miniature runs
      the on-policy and the off-policy row whose updates differ most between the arms, on one
      task; the thesis-scale configuration runs all seven on Gym Hopper and Cheetah (which end
      by falling or by their time limit) and DeepMind Cheetah (a fixed horizon that shimmy
      reports as a truncation).
    environments: [pybullet/hopper]
    algorithms: [trpo, sac]
    variants: [default, sb3]
    seeds: 2
    epochs: 2
    contrast: [default, sb3]
    figures:              # one figure per algorithm: both arms
      groups: {a2c: [a2c], trpo: [trpo], ppo1: [ppo1], ppo2: [ppo2], ddpg: [ddpg], td3: [td3], sac: [sac]}
      metrics: [discounted_return, return, value_estimate]
      one_per_metric: false

  contenders:
    title: Contenders beyond the thesis (TQC and CrossQ)
    note: >-
      Two algorithms the thesis did not have, each set against the seven on the general study's
      tasks under the same protocol, seeds and statistics: TQC (truncated quantile critics) and
      CrossQ (batch-renormalized critics without target networks), both from sb3-contrib at its
      documented defaults (the registry's entries). The seven's runs are the general study's. The
      miniature runs one task; config/thesis.yaml runs all twelve with 10 seeds (the general study's
      first ten).
    environments: [gym/hopper]   # the miniature's; thesis: the general study's twelve
    algorithms: [a2c, trpo, ppo1, ppo2, ddpg, td3, sac, tqc, crossq]
    contenders: [tqc, crossq]
    variants: [default]
    variants_for: *general_variants   # the seven as the general study runs them
    seeds: 2
    epochs: 2

# Section 3.1: an epoch is `epoch_steps` training steps (a study may set its own); before training
# and after every epoch the frozen greedy policy is evaluated over `eval_steps` environment steps,
# counting only the episodes that complete within that budget. Thesis: 32768 and 16384.
protocol:
  epoch_steps: 256
  eval_steps: 1000        # at least one DeepMind Control episode (1000 steps) must fit
  eval_envs: 4            # environments stepped side by side in evaluation; the counted episodes do not depend on it
  sac_entropy: gaussian   # SAC's entropy: of the Gaussian before the tanh, which Stable Baselines 2's SAC policy exposes; squashed: after it
  entropy_samples: 64     # Monte-Carlo samples per state for SAC's squashed-Gaussian entropy (sac_entropy: squashed)
  entropy_seed: 0         # seed of those samples (the same samples for every state)
  threads: 1              # torch threads per training job (an algorithm entry's `threads` overrides it); more than one changes the rows of big networks
  snapshots: all          # evaluation points that keep a policy snapshot: all, final, or {every: k}

# Beyond the thesis's intervals (drlbench.analysis, drlbench.analysis.claims): the report's comparisons,
# the thesis's claims tested, and the aggregates across tasks. Every comparison is Welch's
# two-sided t-test over the per-seed values, Holm-corrected within a stated family.
statistics:
  alpha: 0.05             # significance after Holm's correction; also the seeds-needed estimate's level
  power: 0.8              # seeds needed: seeds per arm for the observed difference to be found with this power
  published_study: general   # the study whose runs the published numbers are set beside (Section 4.1's best settings per task)
  last_fraction: 0.5      # "the later epochs": a study's last max(1, round(0.5 x epochs)), per seed their mean: 1 of 2 (general, network, port), 4 of 7 (normalization); thesis scale: 0.1
  bands: [confidence, runs]   # figure bands: the 95% interval of the mean over seeds; the percentile band of the runs
  run_percentiles: [10, 90]
  bootstrap: {resamples: 2000, seed: 0}   # stratified bootstrap: each task's runs resampled on their own
  # Normalized score of a run (the aggregates across tasks): (R - R0) / (R1 - R0), with R its return
  # at the study's final epoch, R0 the mean return at epoch 0 of every run of the study on that
  # environment (its untrained policies, measured), R1 the reference score below.
  reference_scores:
    # Gym: the best 1M-step result per task in the published results the report compares with
    # (Tianshou's README, SAC, MuJoCo v3/v4, 10 seeds, maximum average return over training).
    gym/hopper: {score: 3542.2, source: "Tianshou, SAC, Hopper, 1M steps"}
    gym/walker: {score: 5007.0, source: "Tianshou, SAC, Walker2d, 1M steps"}
    gym/cheetah: {score: 12138.8, source: "Tianshou, SAC, HalfCheetah, 1M steps"}
    gym/ant: {score: 5850.2, source: "Tianshou, SAC, Ant, 1M steps"}
    # PyBullet: the best 1M-step result in Stable-Baselines3's documentation (PyBullet, last evaluation).
    pybullet/hopper: {score: 2429.0, source: "SB3 documentation, TD3, HopperBulletEnv-v0, 1M steps"}
    pybullet/walker: {score: 2184.0, source: "SB3 documentation, SAC, Walker2DBulletEnv-v0, 1M steps"}
    pybullet/cheetah: {score: 2774.0, source: "SB3 documentation, TD3, HalfCheetahBulletEnv-v0, 1M steps"}
    pybullet/ant: {score: 3305.0, source: "SB3 documentation, TD3, AntBulletEnv-v0, 1M steps"}
    # DeepMind Control: rewards lie in [0, 1] over a 1000-step episode, so 1000 is the maximum.
    dmc/hopper: {score: 1000.0, source: "DMC maximum return"}
    dmc/walker: {score: 1000.0, source: "DMC maximum return"}
    dmc/cheetah: {score: 1000.0, source: "DMC maximum return"}
    dmc/ant: {score: 1000.0, source: "DMC maximum return"}

# Execution on a cluster (docs/cluster.md): none of it enters a run's identity, key or the train
# rule's params, so changing it retrains nothing. A train job asks SLURM for at most max_runtime
# minutes on every attempt (checked against the partition's and the QOS's maximum before the first
# submission); a run that needs longer stops itself before its allocation ends and is requeued, as
# often as it needs, resuming exactly from its checkpoint.
cluster:
  max_runtime: 1440       # minutes per allocation: 24 hours, a common partition limit; 48 hours: 2880
  checkpoint_every: 10    # minutes between checkpoints inside an epoch: what a crash can lose at most
  stop_before: 5          # minutes before the allocation's end that training stops, checkpoints and requeues
  held_checks: 45         # status checks (40 s to 3 min apart) a held SLURM job waits before it is cancelled and retried
  cpu_kind_features: []   # SLURM node features naming a CPU kind (e.g. [icelake, zen3]): a run stays on its first node's kind
  cores: 200              # cores at once, and
  jobs: 200               # jobs at once (as profiles/slurm's `jobs:`): what `snakemake plan`'s makespan assumes

# ==============================================================================================
# WHAT EXISTS: the registry. Every detail that changes results lives here, not in code defaults.
# ==============================================================================================

# Table 2.1. `id` is any registered Gymnasium id; `wrappers` come from a fixed list
# (flatten_observation, clip_action, time_limit: {max_episode_steps: N}).
# `fixed_horizon`: episodes always run to the limit, so the episode-length figure is left out.
# `thesis`: the row of Table 2.1, for the report's comparison with what is measured here.
environments:
  # Gym: the v4 tasks, which are the thesis's v3 on the new MuJoCo bindings (Gymnasium's version
  # history, hopper_v5.py: "v4: All MuJoCo environments now use the MuJoCo bindings in mujoco >= 2.1.3"). v5
  # changes dynamics and rewards the thesis did not have: Walker2d's foot friction, no alive
  # bonus on the terminal step (Hopper, Walker2d), Ant's contact forces.
  gym/hopper:
    id: Hopper-v4
    fixed_horizon: false
    thesis: {id: Hopper-v3, obs_dim: 11, act_dim: 3}
  gym/walker:
    id: Walker2d-v4
    fixed_horizon: false
    thesis: {id: Walker2d-v3, obs_dim: 17, act_dim: 6}
  gym/cheetah:
    id: HalfCheetah-v4
    fixed_horizon: true
    thesis: {id: HalfCheetah-v3, obs_dim: 17, act_dim: 6}
  gym/ant:
    id: Ant-v4
    kwargs: {use_contact_forces: false}   # v3 as the thesis ran it (under MuJoCo 2.0 the forces were zero)
    fixed_horizon: false
    thesis:
      id: Ant-v3
      obs_dim: 111
      act_dim: 8
      note: >-
        Ant-v4 without contact forces has 27 observations: Ant-v3's 111 less its 84 contact-force
        entries. Under mujoco-py 2.0, which the thesis ran, those entries and the contact cost
        were always zero (gym issue #1541), so the dynamics, the reward and the other 27 entries
        are the thesis's. use_contact_forces=True gives 111 entries, but the forces are no
        longer zero (and the contact cost is added), so it would not be the thesis's task.
  pybullet/hopper:
    id: HopperBulletEnv-v0
    fixed_horizon: false
    thesis: {id: HopperBulletEnv-v0, obs_dim: 15, act_dim: 3}
  pybullet/walker:
    id: Walker2DBulletEnv-v0
    fixed_horizon: false
    thesis: {id: Walker2DBulletEnv-v0, obs_dim: 22, act_dim: 6}
  pybullet/cheetah:
    id: HalfCheetahBulletEnv-v0
    fixed_horizon: true   # HalfCheetahBulletEnv._isDone returns False: every episode runs to the limit
    thesis: {id: HalfCheetahBulletEnv-v0, obs_dim: 26, act_dim: 6}
  pybullet/ant:
    id: AntBulletEnv-v0
    fixed_horizon: false
    thesis: {id: AntBulletEnv-v0, obs_dim: 28, act_dim: 8}
  dmc/hopper:
    id: dm_control/hopper-hop-v0
    wrappers: [flatten_observation]
    fixed_horizon: true
    thesis: {id: "Hopper; Hop", obs_dim: 15, act_dim: 4}
  dmc/walker:
    id: dm_control/walker-walk-v0
    wrappers: [flatten_observation]
    fixed_horizon: true
    thesis: {id: "Walker; Walk", obs_dim: 24, act_dim: 6}
  dmc/cheetah:
    id: dm_control/cheetah-run-v0
    wrappers: [flatten_observation]
    fixed_horizon: true
    thesis: {id: "Cheetah; Run", obs_dim: 17, act_dim: 6}
  dmc/ant:
    id: dm_control/quadruped-walk-v0
    wrappers: [flatten_observation]
    fixed_horizon: true
    thesis: {id: "Quadruped; Walk", obs_dim: 78, act_dim: 12}

# Table 3.1 and Section 3.2.1, run with Stable Baselines 2.10's behaviour (the thesis's library)
# where Stable-Baselines3 differs; each difference is stated once, with its source lines in both
# code bases, in the report's differences table (drlbench/report/reference.py). Each entry's `variants.sb3` is Stable-Baselines3's own
# behaviour (what this pipeline ran before the port), for the `port` study.
# `class`: a class of stable_baselines3, sb3_contrib, drlbench.protocol.ddpg_two_rates or
#   drlbench.protocol.sb2 (Stable Baselines 2's updates on SB3's structure), by its module path.
# `n_envs`: training environments. `normalize`: observations only, never rewards: true is
#   VecNormalize (clip 10); {clip_obs, min_var} is Stable Baselines 2 DDPG's own normalizer.
# `time_limits`: terminal (Stable Baselines 2's) or bootstrap (SB3's; the differences table).
# `policy`: MlpPolicy unless named: a name of the class's policy_aliases, or a policy class by its module path.
# `hyperparameters`: keyword arguments of the class. Non-numbers are spelled as data:
#   learning_rate or clip_range: {schedule: linear, initial: x}   (x * progress_remaining, Stable Baselines' 'linear')
#   action_noise: {type: normal, sigma: s}           (Gaussian, mean 0, per action dimension)
#   policy_kwargs.activation_fn: relu | tanh | elu | leaky_relu
#   policy_kwargs.optimizer_class: adam | rmsprop (torch's) | rmsprop_tf_like (TensorFlow's)
# Everything not given here runs at the class's default; the report prints every value a model ran with.
algorithms:
  a2c:
    class: stable_baselines3.A2C    # SB2's A2C update, but for its optimizer (below)
    n_envs: 1
    normalize: false
    time_limits: terminal
    hyperparameters:
      n_steps: 32
      learning_rate: {schedule: linear, initial: 0.001}   # lr_schedule 'linear' (Table 3.1)
      gamma: 0.99
      vf_coef: 0.5
      ent_coef: 0.0
      max_grad_norm: 0.5
      policy_kwargs:
        net_arch: {pi: [32, 32], vf: [32, 32]}
        activation_fn: relu
        optimizer_class: rmsprop_tf_like               # tf.train.RMSPropOptimizer: eps inside the sqrt, accumulator from 1
        optimizer_kwargs: {alpha: 0.99, eps: 1.0e-5, weight_decay: 0}   # SB2 A2C's alpha and epsilon
    variants:
      sb3:
        time_limits: bootstrap
        hyperparameters: {policy_kwargs: {optimizer_class: rmsprop}}   # torch's RMSprop, SB3's use_rms_prop
  trpo:
    class: drlbench.protocol.sb2.TRPO  # Fisher-vector product on every 5th sample, KL <= 1.5 max_kl accepted
    n_envs: 1
    normalize: false
    time_limits: terminal
    hyperparameters:
      n_steps: 2048
      target_kl: 0.01               # max_kl
      learning_rate: 0.00025        # the critic's (vf_stepsize); the actor's step is set by max_kl
      n_critic_updates: 5           # vf_iters
      gae_lambda: 0.98
      cg_damping: 0.01              # Stable Baselines' TRPO defaults (sb3-contrib: 0.1, 15, 0.8)
      cg_max_steps: 10
      line_search_shrinking_factor: 0.5
      gamma: 0.99
      policy_kwargs:
        net_arch: {pi: [32, 32], vf: [32, 32]}
        activation_fn: relu
        optimizer_class: adam_tf_like     # the critic's Adam: MpiAdam, epsilon 1e-8 (SB3's policies: torch's, 1e-5)
        optimizer_kwargs: {eps: 1.0e-8}
    variants:
      sb3:
        class: sb3_contrib.TRPO
        time_limits: bootstrap
        hyperparameters: {policy_kwargs: {optimizer_class: adam, optimizer_kwargs: {eps: 1.0e-5}}}
  ppo1:
    class: drlbench.protocol.sb2.PPO1
    n_envs: 1
    normalize: false
    time_limits: terminal
    hyperparameters:                # Table 3.1's PPO column in PPO1's terms (pposgd_simple's names)
      n_steps: 2048                 # timesteps_per_actorbatch (the batch size)
      batch_size: 64                # optim_batchsize, Stable Baselines 2's default: nminibatches is PPO2's
      n_epochs: 10                  # optim_epochs (noptepochs)
      learning_rate: {schedule: linear, initial: 0.0003}  # optim_stepsize, annealed by schedule='linear'
      clip_range: {schedule: linear, initial: 0.2}        # clip_param, annealed by the same multiplier
      clip_range_vf: null           # PPO1 does not clip the value function
      gae_lambda: 0.95              # lam
      gamma: 0.99
      vf_coef: 1.0                  # PPO1 has no vf coefficient: its loss adds the value loss with weight 1
      ent_coef: 0.0                 # entcoeff
      max_grad_norm: null           # PPO1 does not clip gradients
      policy_kwargs:
        net_arch: {pi: [32, 32], vf: [32, 32]}
        activation_fn: relu
        optimizer_class: adam_tf_like   # MpiAdam, adam_epsilon 1e-5
        optimizer_kwargs: {eps: 1.0e-5}
    variants:
      sb3:                          # SB3's PPO with Table 3.1 read as PPO2's names
        class: stable_baselines3.PPO
        time_limits: bootstrap
        hyperparameters: {batch_size: 32, vf_coef: 0.5, max_grad_norm: 0.5, policy_kwargs: {optimizer_class: adam}}
  ppo2:
    class: drlbench.protocol.sb2.PPO2  # value loss 0.5 * mean(max(unclipped^2, clipped^2))
    n_envs: 8
    normalize: false
    time_limits: terminal
    hyperparameters:
      n_steps: 256                  # x 8 environments = 2048 per update
      batch_size: 32                # 2048 / 64 minibatches
      n_epochs: 10
      learning_rate: 0.0003
      clip_range: 0.2
      clip_range_vf: 0.2            # PPO2: value function clipped at the clip range
      gae_lambda: 0.95
      gamma: 0.99
      vf_coef: 0.5
      ent_coef: 0.0
      max_grad_norm: 0.5
      policy_kwargs:
        net_arch: {pi: [32, 32], vf: [32, 32]}
        activation_fn: relu
        optimizer_class: adam_tf_like   # tf.train.AdamOptimizer, epsilon 1e-5
        optimizer_kwargs: {eps: 1.0e-5}
    variants:
      sb3:
        class: stable_baselines3.PPO
        time_limits: bootstrap
        hyperparameters: {policy_kwargs: {optimizer_class: adam}}
  ddpg:
    class: drlbench.protocol.sb2.DDPG  # action enters the critic after its first layer; outputs from U(+-3e-3)
    n_envs: 1
    normalize: {clip_obs: 5.0, min_var: 0.01}   # DDPG's own: observation_range (-5, 5), std >= sqrt(1e-2)
    time_limits: terminal
    hyperparameters:
      batch_size: 64
      learning_rate: 0.0001         # actor
      critic_learning_rate: 0.001
      tau: 0.001
      gamma: 0.99
      buffer_size: 500000
      learning_starts: 0            # no random warm-up: the noisy policy acts from the first step
      train_freq: 128               # Stable Baselines' DDPG: 50 gradient steps per 100 environment
      gradient_steps: 64            # steps; the same ratio on a period that divides the epoch
      action_noise: {type: normal, sigma: 0.2}
      policy_kwargs: &sb2_off_policy_nets
        net_arch: {pi: [400, 300], qf: [400, 300]}
        activation_fn: relu
        optimizer_class: adam_tf_like   # MpiAdam / tf.train.AdamOptimizer, epsilon 1e-8
        optimizer_kwargs: {eps: 1.0e-8}
    variants:
      sb3:
        class: drlbench.protocol.ddpg_two_rates.DDPG  # SB3's DDPG with an actor and a critic learning rate
        normalize: true
        time_limits: bootstrap
        hyperparameters:
          learning_starts: 100            # SB3's default: 100 uniformly random actions first
          policy_kwargs: &sb3_off_policy_optimizer {optimizer_class: adam}
  td3:
    class: drlbench.protocol.sb2.TD3   # TensorFlow's initialization; SB3's update order (the report's known differences)
    n_envs: 1
    normalize: false
    time_limits: terminal
    hyperparameters:
      batch_size: 128
      learning_rate: 0.001
      tau: 0.005
      gamma: 0.99
      buffer_size: 500000
      learning_starts: 8192
      train_freq: 1024
      gradient_steps: 1024
      action_noise: {type: normal, sigma: 0.1}
      policy_kwargs: *sb2_off_policy_nets
    variants:
      sb3:
        class: stable_baselines3.TD3
        time_limits: bootstrap
        hyperparameters: {policy_kwargs: *sb3_off_policy_optimizer}
  sac:
    class: drlbench.protocol.sb2.SAC   # the original SAC: a V network and its target, the policy loss on Q1
    n_envs: 1
    normalize: false
    time_limits: terminal
    hyperparameters:
      batch_size: 256
      learning_rate: 0.0003
      ent_coef: auto
      tau: 0.01
      gamma: 0.99
      buffer_size: 500000
      learning_starts: 10000
      train_freq: 1
      gradient_steps: 1
      policy_kwargs: *sb2_off_policy_nets
    variants:
      sb3:                          # twin target Q networks, no V
        class: stable_baselines3.SAC
        time_limits: bootstrap
        hyperparameters: {policy_kwargs: *sb3_off_policy_optimizer}

  # Contenders beyond the thesis (the `contenders` study of config/thesis.yaml and .test/config.yaml),
  # each at sb3-contrib 2.9.2's documented defaults (its constructor's), stated here so that the
  # report prints them; Stable-Baselines3's own time limits (they were never in Stable Baselines 2).
  tqc:                              # Kuznetsov et al. 2020, "Controlling Overestimation Bias with Truncated Mixture of Continuous Distributional Quantile Critics"
    class: sb3_contrib.TQC
    n_envs: 1
    normalize: false
    time_limits: bootstrap
    hyperparameters:
      learning_rate: 0.0003
      buffer_size: 1000000
      learning_starts: 100
      batch_size: 256
      tau: 0.005
      gamma: 0.99
      train_freq: 1
      gradient_steps: 1
      ent_coef: auto
      top_quantiles_to_drop_per_net: 2   # sb3-contrib's default, for every task (the RL Zoo's Hopper setting drops 5)
      policy_kwargs: {net_arch: [256, 256], n_quantiles: 25, n_critics: 2}   # sb3-contrib's 2 critics (the paper's ensemble: 5)
  crossq:                           # Bhatt et al. 2024, "CrossQ: Batch Normalization in Deep Reinforcement Learning for Greater Sample Efficiency and Simplicity"
    class: sb3_contrib.CrossQ
    n_envs: 1
    normalize: false
    time_limits: bootstrap
    hyperparameters:
      learning_rate: 0.001
      buffer_size: 1000000
      learning_starts: 100
      batch_size: 256
      gamma: 0.99
      train_freq: 1
      gradient_steps: 1
      ent_coef: auto
      policy_delay: 3
      # sb3-contrib's critics of 1024 units (the paper's: 2048); Adam with beta1 0.5, its default
      policy_kwargs: {net_arch: {pi: [256, 256], qf: [1024, 1024]}}

  # sb3-contrib's PPO with LSTM policies, at its constructor's defaults; no study runs it (name it in one).
  recurrent_ppo:
    class: sb3_contrib.RecurrentPPO
    policy: MlpLstmPolicy           # RecurrentPPO takes LSTM policies only
    n_envs: 1
    normalize: false
    time_limits: bootstrap
    hyperparameters:
      n_steps: 128                  # stated for the epoch's divisibility check (epochs of 256 hold 2 updates)
      batch_size: 128
      n_epochs: 10
      learning_rate: 0.0003
      gamma: 0.99
      gae_lambda: 0.95
      clip_range: 0.2
      policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, lstm_hidden_size: 256, n_lstm_layers: 1}

# Named overrides of an algorithm's entry (deep-merged, then the entry's own `variants.<name>`),
# used by studies. A variant that leaves an algorithm as it is (unnormalized a2c, big sac) names
# the same run as its default.
variants:
  default: {}
  normalized: {normalize: true}     # VecNormalize on observations, clip 10 (Section 4.2)
  unnormalized: {normalize: false}
  small: {hyperparameters: {policy_kwargs: {net_arch: {pi: [32, 32], qf: [32, 32]}}}}     # SmallNet (Section 4.3)
  big: {hyperparameters: {policy_kwargs: {net_arch: {pi: [400, 300], qf: [400, 300]}}}}   # BigNet, the general study's
  sb3: {}                           # Stable-Baselines3's own behaviour: each algorithm's `variants.sb3`

# What the embedded default scales down, per algorithm (deep-merged before the variant) and per
# variant (after it). config/thesis.yaml turns it off. The report prints every scaled value next to the thesis's.
scaling:
  enabled: true
  algorithms:
    trpo:
      hyperparameters:
        n_steps: 256              # 1 update per 256-step epoch (thesis: 16 per 32768-step epoch)
    ppo1:
      hyperparameters:
        n_steps: 256              # as trpo; minibatches stay of 64 samples (4 per update)
    ppo2:
      hyperparameters:
        n_steps: 16               # x 8 environments = 128, the normalization study's epoch
    ddpg:
      hyperparameters:
        policy_kwargs: {net_arch: {pi: [64, 64], qf: [64, 64]}}
    td3:
      hyperparameters:
        learning_starts: 64       # a quarter epoch, as 8192 is of 32768
        train_freq: 256           # one update of an epoch's gradient steps per epoch, as in the thesis
        gradient_steps: 256
        policy_kwargs: {net_arch: {pi: [64, 64], qf: [64, 64]}}
    sac:
      hyperparameters:
        learning_starts: 78       # 10000 / 32768 of an epoch
        policy_kwargs: {net_arch: {pi: [64, 64], qf: [64, 64]}}
    tqc:
      hyperparameters:
        policy_kwargs: {net_arch: [64, 64]}
    crossq:                       # its critics stay 4 times wider than its actor, as 1024 is of 256
      hyperparameters:
        policy_kwargs: {net_arch: {pi: [64, 64], qf: [256, 256]}}
  variants:
    big:                          # the miniature's general study runs (64, 64): BigNet stays its run
      hyperparameters:
        policy_kwargs: {net_arch: {pi: [64, 64], qf: [64, 64]}}
