"""What the report compares against: the thesis's versions, protocol, figure numbers, and the
mapping of Stable Baselines 2.10 onto Stable-Baselines3 (data, not code)."""

from __future__ import annotations

#: Versions of Section 3.1.
THESIS_VERSIONS = {
    "python": "3.7.4",
    "tensorflow-gpu": "1.15.0",
    "stable-baselines": "2.10.0",
    "gym": "0.17.2",
    "pybullet": "3.0.4",
    "dm-control": "0.0.322773188",
}
PACKAGES = (
    "torch", "stable-baselines3", "sb3-contrib", "gymnasium", "mujoco", "pybullet", "pybullet-envs-gymnasium",
    "dm-control", "shimmy", "snakemake", "numpy", "pandas", "pyarrow", "scipy", "matplotlib", "seaborn",
)
#: The thesis's protocol numbers: Section 3.1, and per study Sections 4.1-4.3.
THESIS_PROTOCOL = {"epoch_steps": 32768, "eval_steps": 16384}
THESIS_STUDIES = {
    "general": {"epochs": 100, "epoch_steps": 32768, "seeds": 25},
    "normalization": {"epochs": 350, "epoch_steps": 16384, "seeds": 25},
    "network": {"epochs": 100, "epoch_steps": 32768, "seeds": 25},
}

_GENERAL = {
    "hopper": ("discounted_return", "return", "length", "value_estimate", "entropy"),
    "walker": ("discounted_return", "return", "length", "value_estimate", "entropy"),
    "cheetah": ("discounted_return", "return", "value_estimate", "entropy"),
    "ant": ("discounted_return", "return", "value_estimate", "length", "entropy"),
}


def _numbered() -> dict[tuple[str, str, str], str]:
    numbers, n = {}, 1
    for task, metrics in _GENERAL.items():  # Figures 4.1-4.19; Ant: 4.17 V, 4.18 length
        for metric in metrics:
            numbers[("general", task, metric)] = f"4.{n}"
            n += 1
    for task in _GENERAL:  # Figures 4.20-4.31
        for group in ("a2c", "trpo", "ppo"):
            numbers[("normalization", task, group)] = f"4.{n}"
            n += 1
    for task in ("hopper", "cheetah", "ant"):  # Figures 4.32-4.34
        numbers[("network", task, "off_policy")] = f"4.{n}"
        n += 1
    return numbers


#: (study, task, figure name) -> the thesis's figure number.
THESIS_FIGURES = _numbered()

MAPPING = [
    ("All", "Stable Baselines 2.10.0 (TensorFlow) is replaced by Stable-Baselines3 and sb3-contrib (PyTorch). "
     "Every hyperparameter of Table 3.1 and Section 3.2.1 is set explicitly; everything else runs at "
     "Stable-Baselines3's default, which can differ from Stable Baselines' (the full table below lists every "
     "value a model ran with). Policy and value networks are separate (net_arch with distinct pi and vf/qf "
     "lists, no shared layers), with ReLU activations."),
    ("A2C", "n_steps 32 on one environment (batch 32); learning rate 0.001 under Stable Baselines' 'linear' "
     "schedule, i.e. 0.001 times the remaining fraction of training; vf_coef 0.5, ent_coef 0. One optimizer "
     "updates actor and critic, so their learning rate is the same, as in Table 3.1."),
    ("TRPO", "sb3-contrib's TRPO: n_steps 2048, target_kl 0.01 (the 'max KL' of Table 3.1), critic learning "
     "rate 0.00025 with 5 critic updates per rollout (vf_iters), GAE lambda 0.98. Where sb3-contrib's defaults "
     "differ from Stable Baselines' TRPO, the latter's are set: conjugate-gradient damping 0.01 and 10 "
     "iterations, line-search step shrinking by 0.5."),
    ("PPO1 / PPO2", "Stable-Baselines3 has one PPO; ppo1 and ppo2 are two configurations of it mirroring how "
     "Stable Baselines' PPO1 and PPO2 differ. Both: 2048 steps per update, 64 minibatches (batch_size 32), 10 "
     "epochs, learning rate 3e-4, clip range 0.2, GAE lambda 0.95, vf_coef 0.5, ent_coef 0. ppo1 collects on "
     "one environment, does not clip the value function, and anneals its learning rate and clip range "
     "linearly to zero over training (Stable Baselines' PPO1 default schedule='linear'); ppo2 collects on "
     "n_envs vectorized environments (n_steps x n_envs = 2048), clips the value function at the clip range "
     "(clip_range_vf 0.2; PPO2's cliprange_vf=None meant the same) and keeps both constant, as PPO2 did."),
    ("DDPG", "batch 64, tau 0.001, replay buffer 500000, Gaussian action noise sigma 0.2, normalized "
     "observations. Stable-Baselines3's DDPG has one learning rate; drlbench.algorithms.DDPG gives the actor "
     "(1e-4) and the critic (1e-3) an optimizer learning rate each. Its saved models load with "
     "stable_baselines3.DDPG alone. Stable Baselines' DDPG (unlike SB3's, one gradient step per step) trained "
     "50 gradient steps after every 100 environment steps (nb_train_steps, nb_rollout_steps); this is mapped to "
     "train_freq 128 with 64 gradient steps, the same ratio on a period that divides the epoch. Stable "
     "Baselines clipped DDPG's normalized observations to +-5; VecNormalize here clips to +-10."),
    ("TD3", "batch 128, learning rate 1e-3, tau 0.005, learning_starts 8192, train_freq 1024 with 1024 "
     "gradient steps, Gaussian action noise sigma 0.1, replay buffer 500000."),
    ("SAC", "batch 256, learning rate 3e-4, entropy coefficient 'auto', tau 0.01, learning_starts 10000, one "
     "gradient step per environment step, replay buffer 500000."),
    ("Input normalization", "VecNormalize on observations only, clipped to +-10 (clip_obs 10.0, Section 4.2); "
     "rewards stay raw (no reward scaling). Evaluation normalizes with the statistics frozen in each snapshot; "
     "rewards are always the raw ones."),
    ("Network size", "SmallNet (32, 32) and BigNet (400, 300) hidden layers for actor and critics of DDPG, TD3 and "
     "SAC, ReLU, everything else fixed (Section 4.3). BigNet is the general study's network, so those runs "
     "are the general study's."),
]
