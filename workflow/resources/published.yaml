# Published results of the seven algorithms on this pipeline's environments, for the report's
# "published numbers" table (drlbench.report.published). Data only, carried over as facts from
# the project's reference notes on published results (the reference file "published-results.md",
# which the pipeline never reads); each number with the source it comes from and each source with
# how it measures. Nothing here is computed.
#
# sources[].evaluation: what the number is the value of.
#   last_evaluation: the last evaluation during training.
#   trained_agent_deterministic: a deterministic evaluation of the trained agent.
#   max_over_training: the maximum, over training, of the average test return (optimistic).
#   last_training_episodes: the mean return of the last training episodes (the exploring policy).
#   not_stated: the reference file does not say.
# sources[].plus_minus: what the ± of the source's numbers means (results[].plus_minus is the number).
# sources[].environment_versions: library -> the version suffixes of the environment ids the
#   source ran ("v4" as in Hopper-v4); a library not listed: the version is not stated.
# results[].algo: the algorithm of this pipeline the published one is compared with. PPO -> ppo2:
#   the PPO of Stable-Baselines3, Tianshou and CleanRL is the clipped PPO of Stable Baselines'
#   PPO2 (vectorized environments, a value-loss coefficient, the clip range on the surrogate);
#   ppo1 (also clipped) is compared with none.
sources:
  - id: sb3_a2c
    name: Stable-Baselines3 documentation, A2C
    reference: Stable-Baselines3 documentation, docs/modules/a2c.md (DLR-RM/stable-baselines3)
    seeds: 6
    evaluation: last_evaluation
    plus_minus: standard_error_across_seeds
    plus_minus_note: "most likely: their plotting script prints \"mean +/- SE\""
    environments: PyBullet (environment versions not stated)
    environment_versions: {}
    optimistic: false
  - id: sb3_ppo
    name: Stable-Baselines3 documentation, PPO
    reference: Stable-Baselines3 documentation, docs/modules/ppo.md (DLR-RM/stable-baselines3)
    seeds: 6
    evaluation: last_evaluation
    plus_minus: standard_error_across_seeds
    plus_minus_note: "most likely: their plotting script prints \"mean +/- SE\""
    environments: PyBullet (environment versions not stated)
    environment_versions: {}
    optimistic: false
  - id: sb3_ddpg
    name: Stable-Baselines3 documentation, DDPG
    reference: Stable-Baselines3 documentation, docs/modules/ddpg.md (DLR-RM/stable-baselines3)
    seeds: 6
    evaluation: last_evaluation
    plus_minus: standard_error_across_seeds
    plus_minus_note: "most likely: their plotting script prints \"mean +/- SE\""
    environments: PyBullet (environment versions not stated)
    environment_versions: {}
    optimistic: false
  - id: sb3_td3
    name: Stable-Baselines3 documentation, TD3
    reference: Stable-Baselines3 documentation, docs/modules/td3.md (DLR-RM/stable-baselines3)
    seeds: {min: 3, max: 6}
    seeds_note: "\"3-6 seeds\"; the reference file does not say which environment had how many"
    evaluation: last_evaluation
    plus_minus: standard_error_across_seeds
    plus_minus_note: "most likely: their plotting script prints \"mean +/- SE\""
    environments: PyBullet (environment versions not stated)
    environment_versions: {}
    optimistic: false
  - id: sb3_sac
    name: Stable-Baselines3 documentation, SAC
    reference: Stable-Baselines3 documentation, docs/modules/sac.md (DLR-RM/stable-baselines3)
    seeds: 3
    evaluation: last_evaluation
    plus_minus: standard_error_across_seeds
    plus_minus_note: "most likely: their plotting script prints \"mean +/- SE\""
    environments: PyBullet (environment versions not stated)
    environment_versions: {}
    optimistic: false
  - id: rl_zoo
    name: rl-baselines3-zoo benchmark
    reference: rl-baselines3-zoo, benchmark.md
    seeds: 1
    seeds_note: one trained agent per cell
    evaluation: trained_agent_deterministic
    evaluation_note: deterministic evaluation over about 150k steps
    evaluation_steps: 150000
    plus_minus: std_over_episodes
    environments: PyBullet (environment versions not stated)
    environment_versions: {}
    optimistic: false
    note: its own README says it is not a quantitative benchmark
  - id: tianshou
    name: Tianshou README, MuJoCo benchmark
    reference: Tianshou README (MuJoCo v3/v4, 1M steps)
    seeds: 10
    evaluation: max_over_training
    evaluation_note: 10 test episodes per seed
    plus_minus: std_across_seeds
    environments: MuJoCo v3/v4
    environment_versions: {gym: [v3, v4]}
    optimistic: true
  - id: cleanrl
    name: CleanRL benchmark, MuJoCo
    reference: CleanRL (MuJoCo v4)
    seeds: 3
    evaluation: last_training_episodes
    evaluation_note: the last 100
    plus_minus: std_unspecified
    plus_minus_note: "\"± std\": the reference file does not say over what; presumably across the 3 seeds"
    environments: MuJoCo v4
    environment_versions: {gym: [v4]}
    optimistic: false
  - id: cleanrl_dmc
    name: CleanRL benchmark, DeepMind Control Suite
    reference: CleanRL (DeepMind Control Suite, PPO, 8M steps)
    seeds: null
    evaluation: not_stated
    evaluation_note: >-
      the reference file gives CleanRL's protocol (3 seeds, the mean of the last 100 training
      episodes ± std) for its MuJoCo v4 results only
    plus_minus: not_stated
    environments: DeepMind Control Suite (version not stated)
    environment_versions: {}
    optimistic: false

# 63 numbers: PyBullet 6 algorithms x 4 environments = 24; MuJoCo Tianshou 6 x 4 = 24 and CleanRL
# 4 x 3 = 12 (no Ant); DeepMind Control Suite 3. published_environment: the name as published.
results:
  # PyBullet (the thesis's libraries): the reference file's first table, columns HalfCheetah, Ant, Hopper, Walker2D
  - {source: sb3_a2c, algorithm: A2C, algo: a2c, environment: pybullet/cheetah, published_environment: HalfCheetah, steps: 2000000, value: 2003, plus_minus: 54}
  - {source: sb3_a2c, algorithm: A2C, algo: a2c, environment: pybullet/ant, published_environment: Ant, steps: 2000000, value: 2286, plus_minus: 72}
  - {source: sb3_a2c, algorithm: A2C, algo: a2c, environment: pybullet/hopper, published_environment: Hopper, steps: 2000000, value: 1627, plus_minus: 158}
  - {source: sb3_a2c, algorithm: A2C, algo: a2c, environment: pybullet/walker, published_environment: Walker2D, steps: 2000000, value: 577, plus_minus: 65}
  # PPO -> ppo2: SB3's PPO is the clipped PPO of Stable Baselines' PPO2
  - {source: sb3_ppo, algorithm: PPO, algo: ppo2, environment: pybullet/cheetah, published_environment: HalfCheetah, steps: 2000000, value: 1976, plus_minus: 479}
  - {source: sb3_ppo, algorithm: PPO, algo: ppo2, environment: pybullet/ant, published_environment: Ant, steps: 2000000, value: 2364, plus_minus: 120}
  - {source: sb3_ppo, algorithm: PPO, algo: ppo2, environment: pybullet/hopper, published_environment: Hopper, steps: 2000000, value: 1567, plus_minus: 339}
  - {source: sb3_ppo, algorithm: PPO, algo: ppo2, environment: pybullet/walker, published_environment: Walker2D, steps: 2000000, value: 1230, plus_minus: 147}
  - {source: sb3_ddpg, algorithm: DDPG, algo: ddpg, environment: pybullet/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 2272, plus_minus: 69}
  - {source: sb3_ddpg, algorithm: DDPG, algo: ddpg, environment: pybullet/ant, published_environment: Ant, steps: 1000000, value: 1651, plus_minus: 407}
  - {source: sb3_ddpg, algorithm: DDPG, algo: ddpg, environment: pybullet/hopper, published_environment: Hopper, steps: 1000000, value: 1201, plus_minus: 211}
  - {source: sb3_ddpg, algorithm: DDPG, algo: ddpg, environment: pybullet/walker, published_environment: Walker2D, steps: 1000000, value: 882, plus_minus: 186}
  - {source: sb3_td3, algorithm: TD3, algo: td3, environment: pybullet/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 2774, plus_minus: 35}
  - {source: sb3_td3, algorithm: TD3, algo: td3, environment: pybullet/ant, published_environment: Ant, steps: 1000000, value: 3305, plus_minus: 43}
  - {source: sb3_td3, algorithm: TD3, algo: td3, environment: pybullet/hopper, published_environment: Hopper, steps: 1000000, value: 2429, plus_minus: 126}
  - {source: sb3_td3, algorithm: TD3, algo: td3, environment: pybullet/walker, published_environment: Walker2D, steps: 1000000, value: 2063, plus_minus: 185}
  - {source: sb3_sac, algorithm: SAC, algo: sac, environment: pybullet/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 2757, plus_minus: 53}
  - {source: sb3_sac, algorithm: SAC, algo: sac, environment: pybullet/ant, published_environment: Ant, steps: 1000000, value: 3146, plus_minus: 35}
  - {source: sb3_sac, algorithm: SAC, algo: sac, environment: pybullet/hopper, published_environment: Hopper, steps: 1000000, value: 2422, plus_minus: 168}
  - {source: sb3_sac, algorithm: SAC, algo: sac, environment: pybullet/walker, published_environment: Walker2D, steps: 1000000, value: 2184, plus_minus: 54}
  - {source: rl_zoo, algorithm: TRPO, algo: trpo, environment: pybullet/cheetah, published_environment: HalfCheetah, steps: 2000000, value: 2759, plus_minus: 327}
  - {source: rl_zoo, algorithm: TRPO, algo: trpo, environment: pybullet/ant, published_environment: Ant, steps: 2000000, value: 2561, plus_minus: 52}
  - {source: rl_zoo, algorithm: TRPO, algo: trpo, environment: pybullet/hopper, published_environment: Hopper, steps: 1000000, value: 2565, plus_minus: 410, note: "the reference file's TRPO row is at 2M steps except Hopper, at 1M"}
  - {source: rl_zoo, algorithm: TRPO, algo: trpo, environment: pybullet/walker, published_environment: Walker2D, steps: 2000000, value: 1483, plus_minus: 823}
  # MuJoCo, 1M steps: the reference file's second table (Tianshou rows), columns HalfCheetah, Ant, Hopper, Walker2d
  - {source: tianshou, algorithm: A2C, algo: a2c, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 1829.9, plus_minus: 1068.3}
  - {source: tianshou, algorithm: A2C, algo: a2c, environment: gym/ant, published_environment: Ant, steps: 1000000, value: 3485.4, plus_minus: 433.1}
  - {source: tianshou, algorithm: A2C, algo: a2c, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 1253.2, plus_minus: 458.0}
  - {source: tianshou, algorithm: A2C, algo: a2c, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 1091.6, plus_minus: 709.2}
  # PPO -> ppo2: Tianshou's PPO is the clipped PPO of PPO2
  - {source: tianshou, algorithm: PPO, algo: ppo2, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 5783.9, plus_minus: 1244.0}
  - {source: tianshou, algorithm: PPO, algo: ppo2, environment: gym/ant, published_environment: Ant, steps: 1000000, value: 3258.4, plus_minus: 1079.3}
  - {source: tianshou, algorithm: PPO, algo: ppo2, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 2609.3, plus_minus: 700.8}
  - {source: tianshou, algorithm: PPO, algo: ppo2, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 3588.5, plus_minus: 756.6}
  - {source: tianshou, algorithm: TRPO, algo: trpo, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 4471.2, plus_minus: 804.9}
  - {source: tianshou, algorithm: TRPO, algo: trpo, environment: gym/ant, published_environment: Ant, steps: 1000000, value: 2866.7, plus_minus: 707.9}
  - {source: tianshou, algorithm: TRPO, algo: trpo, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 2046.0, plus_minus: 1037.9}
  - {source: tianshou, algorithm: TRPO, algo: trpo, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 3826.7, plus_minus: 782.7}
  - {source: tianshou, algorithm: DDPG, algo: ddpg, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 11718.7, plus_minus: 465.6}
  - {source: tianshou, algorithm: DDPG, algo: ddpg, environment: gym/ant, published_environment: Ant, steps: 1000000, value: 990.4, plus_minus: 4.3}
  - {source: tianshou, algorithm: DDPG, algo: ddpg, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 2197.0, plus_minus: 971.6}
  - {source: tianshou, algorithm: DDPG, algo: ddpg, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 1400.6, plus_minus: 905.0}
  - {source: tianshou, algorithm: TD3, algo: td3, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 10201.2, plus_minus: 772.8}
  - {source: tianshou, algorithm: TD3, algo: td3, environment: gym/ant, published_environment: Ant, steps: 1000000, value: 5116.4, plus_minus: 799.9}
  - {source: tianshou, algorithm: TD3, algo: td3, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 3472.2, plus_minus: 116.8}
  - {source: tianshou, algorithm: TD3, algo: td3, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 3982.4, plus_minus: 274.5}
  - {source: tianshou, algorithm: SAC, algo: sac, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 12138.8, plus_minus: 1049.3}
  - {source: tianshou, algorithm: SAC, algo: sac, environment: gym/ant, published_environment: Ant, steps: 1000000, value: 5850.2, plus_minus: 475.7}
  - {source: tianshou, algorithm: SAC, algo: sac, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 3542.2, plus_minus: 51.5}
  - {source: tianshou, algorithm: SAC, algo: sac, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 5007.0, plus_minus: 251.5}
  # MuJoCo, 1M steps: the same table's CleanRL v4 rows (no Ant: '-' in the reference file)
  # PPO -> ppo2: CleanRL's PPO is the clipped PPO of PPO2
  - {source: cleanrl, algorithm: PPO, algo: ppo2, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 1442.64, plus_minus: 46.03}
  - {source: cleanrl, algorithm: PPO, algo: ppo2, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 2382.86, plus_minus: 271.74}
  - {source: cleanrl, algorithm: PPO, algo: ppo2, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 2287.95, plus_minus: 571.78}
  - {source: cleanrl, algorithm: DDPG, algo: ddpg, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 10374.07, plus_minus: 157.37}
  - {source: cleanrl, algorithm: DDPG, algo: ddpg, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 1576.78, plus_minus: 818.98}
  - {source: cleanrl, algorithm: DDPG, algo: ddpg, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 1240.16, plus_minus: 390.10}
  - {source: cleanrl, algorithm: TD3, algo: td3, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 9583.22, plus_minus: 126.09}
  - {source: cleanrl, algorithm: TD3, algo: td3, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 3134.61, plus_minus: 360.18}
  - {source: cleanrl, algorithm: TD3, algo: td3, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 4057.59, plus_minus: 658.78}
  - {source: cleanrl, algorithm: SAC, algo: sac, environment: gym/cheetah, published_environment: HalfCheetah, steps: 1000000, value: 9634.89, plus_minus: 1423.73}
  - {source: cleanrl, algorithm: SAC, algo: sac, environment: gym/hopper, published_environment: Hopper, steps: 1000000, value: 2310.46, plus_minus: 342.82}
  - {source: cleanrl, algorithm: SAC, algo: sac, environment: gym/walker, published_environment: Walker2d, steps: 1000000, value: 3591.45, plus_minus: 911.33}
  # DeepMind Control Suite: 'CleanRL PPO, 8M steps' (PPO -> ppo2, as above)
  - {source: cleanrl_dmc, algorithm: PPO, algo: ppo2, environment: dmc/cheetah, published_environment: cheetah-run, steps: 8000000, value: 432.56, plus_minus: 82.54}
  - {source: cleanrl_dmc, algorithm: PPO, algo: ppo2, environment: dmc/walker, published_environment: walker-walk, steps: 8000000, value: 392.51, plus_minus: 56.25}
  - {source: cleanrl_dmc, algorithm: PPO, algo: ppo2, environment: dmc/hopper, published_environment: hopper-hop, steps: 8000000, value: 0.52, plus_minus: 0.48}
