"""What the report compares against: the thesis's versions, protocol, figure numbers, the
mapping of Stable Baselines 2.10 onto Stable-Baselines3, and the contenders' values in their papers
and their authors' code (data, not code)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass


def stack_text(text: str, versions: Mapping[str, str]) -> str:
    """A text below with the stack's versions filled in ({sb3-contrib} and the like), from what is
    installed (drlbench.plan.software.versions), as the report's versions table reads them."""
    return text.format_map(versions)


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
    (
        "All",
        "The thesis ran Stable Baselines 2.10.0 (TensorFlow 1.15). Here every algorithm runs on "
        "Stable-Baselines3 / sb3-contrib {sb3-contrib} (PyTorch) with Stable Baselines 2.10's behaviour wherever the two "
        "differ in a way that changes numbers (the differences table below; drlbench.protocol.sb2 holds the classes). Every "
        "hyperparameter of Table 3.1 and Section 3.2.1 is set explicitly; everything else runs at the class's "
        "default, which for the drlbench.protocol.sb2 classes is Stable Baselines 2's (the full table below lists every value "
        "a model ran with). Policy and value networks are separate (net_arch with distinct pi and vf/qf lists, no "
        "shared layers), with ReLU activations.",
    ),
    (
        "A2C",
        "n_steps 32 on one environment (batch 32); learning rate 0.001 under Stable Baselines' 'linear' "
        "schedule, i.e. 0.001 times the remaining fraction of training; vf_coef 0.5, ent_coef 0, max_grad_norm 0.5. "
        "One optimizer updates actor and critic, so their learning rate is the same, as in Table 3.1.",
    ),
    (
        "TRPO",
        "n_steps 2048, max_kl 0.01 (target_kl; the 'max KL' of Table 3.1), critic learning rate 0.00025 with "
        "5 critic epochs per rollout (vf_iters) over minibatches of 128, GAE lambda 0.98, conjugate-gradient damping "
        "0.01 and 10 iterations, line search halving the step up to 10 times (Stable Baselines' TRPO defaults).",
    ),
    (
        "PPO1",
        "Table 3.1's PPO column in PPO1's own parameters: timesteps_per_actorbatch 2048 (batch size), "
        "optim_stepsize 3e-4 (one optimizer, so actor and critic share it), optim_epochs 10 (noptepochs), lam 0.95, "
        "clip_param 0.2, entcoeff 0, schedule 'linear' (step size and clip range annealed to zero). PPO1 has no "
        "vf_coef (its value term weighs 1) and no nminibatches (a PPO2 parameter): its minibatches keep "
        "optim_batchsize's default of 64 samples.",
    ),
    (
        "PPO2",
        "2048 steps per update as n_steps 256 on 8 environments, nminibatches 64 (minibatches of 32), "
        "noptepochs 10, learning rate 3e-4 and clip range 0.2 constant, cliprange_vf left at None, which in PPO2 "
        "means the value function is clipped at the clip range, GAE lambda 0.95, vf_coef 0.5, ent_coef 0.",
    ),
    (
        "DDPG",
        "batch 64, actor learning rate 1e-4 and critic 1e-3 (drlbench.protocol.ddpg_two_rates.DDPG adds the second "
        "optimizer rate SB3 lacks), tau 0.001, replay buffer 500000, Gaussian action noise sigma 0.2, Stable "
        "Baselines 2 DDPG's own observation normalization (normalize_observations). Stable Baselines' DDPG trained "
        "50 gradient steps after every 100 environment steps (nb_train_steps, nb_rollout_steps); this is mapped to "
        "train_freq 128 with 64 gradient steps, the same ratio on a period that divides the epoch.",
    ),
    (
        "TD3",
        "batch 128, learning rate 1e-3, tau 0.005, learning_starts 8192, train_freq 1024 with 1024 "
        "gradient steps, Gaussian action noise sigma 0.1, replay buffer 500000.",
    ),
    (
        "SAC",
        "batch 256, learning rate 3e-4, entropy coefficient 'auto', tau 0.01, learning_starts 10000, one "
        "gradient step per environment step, replay buffer 500000.",
    ),
    (
        "Input normalization",
        "VecNormalize on observations only, clipped to +-10 (clip_obs 10.0, Section 4.2); "
        "rewards stay raw (no reward scaling). Evaluation normalizes with the statistics frozen in each snapshot; "
        "rewards are always the raw ones.",
    ),
    (
        "Network size",
        "SmallNet (32, 32) and BigNet (400, 300) hidden layers for actor and critics of DDPG, TD3 and "
        "SAC (and SAC's V network), ReLU, everything else fixed (Section 4.3). BigNet is the general study's "
        "network, so those runs are the general study's.",
    ),
]

_SB2 = "stable_baselines (v2.10.0, commit cfcdb2f) "
#: Where Stable Baselines 2.10 and Stable-Baselines3 / sb3-contrib / Gymnasium / shimmy (their
#: pinned versions, envs/requirements.txt) differ, each with its source lines in both code bases (SB2 paths under
#: stable_baselines/, the others under site-packages/), and what each configuration runs.
#: (topic, Stable Baselines 2.10, Stable-Baselines3 and the others, thesis configuration, `sb3` variant)
DIFFERENCES = [
    (
        "Time limits (all seven)",
        "Every done is stored and used as terminal, the 1000-step limit's included: td3/td3.py:349, sac/sac.py:430, "
        "ddpg/ddpg.py:639 store float(done); A2C a2c/a2c.py:16-30 (discount_with_dones), PPO2 ppo2/ppo2.py:510-518, "
        "PPO1 and TRPO common/runners.py:184-185 with trpo_mpi/utils.py:21-23 cut the return at every done. "
        "Nothing in the code base reads TimeLimit.truncated.",
        "Truncation is bootstrapped: stable_baselines3/common/on_policy_algorithm.py:236-245 adds gamma V(s_T) to "
        "the last reward; common/buffers.py:193, 277-278, 322 (handle_timeout_termination) masks the done; "
        "common/vec_env/dummy_vec_env.py:66 sets TimeLimit.truncated. shimmy/utils/dm_env.py:89-94 reports "
        "DeepMind Control's 1000-step end as truncated (dm_control/rl/control.py:115-116: discount 1).",
        "time_limits: terminal (drlbench.protocol.models.TimeLimitAsTerminal clears TimeLimit.truncated, so neither "
        "bootstrap happens). Changes the value targets of the last steps of every episode that reaches the limit "
        "(a state k steps before it loses gamma^k V(s_T)): all episodes of DMC and both Cheetahs, and Hopper, "
        "Walker and Ant once they stay up; and through them the learning. The value at the initial state, the "
        "thesis's metric, is affected directly only by gamma^1000 = 4.3e-5 times the value at the limit.",
        "time_limits: bootstrap",
    ),
    (
        "SAC: V network",
        "The original SAC: a state-value network V and its target; the Q target is r + gamma (1 - d) V_target(s') "
        "(sac/sac.py:217-220); V's target min(Q1, Q2)(s, a~pi) - alpha log pi (sac/sac.py:249-250); the policy "
        "loss uses Q1 only; tau moves V_target towards V; all gradients come from one forward pass at the "
        "pre-update parameters (sac/sac.py:279-293, 343); log pi divides by (std + 1e-6) (sac/policies.py:24-25).",
        "Twin target Q networks and no V: stable_baselines3/sac/sac.py:261, 263 (target "
        "min Q_target(s', a') - alpha log pi(a'|s')); the actor loss uses min(Q1, Q2) (sac/sac.py:282-284), "
        "computed after the critic's step (:275-290).",
        "drlbench.protocol.sb2.SAC (SB3's structure, SB2's networks and updates; its docstring cites each line).",
        "stable_baselines3.SAC",
    ),
    (
        "SAC: value metric and entropy",
        "The policy exposes gaussian_entropy(log_std), the Gaussian's before the tanh (sac/policies.py:28-35, 218); "
        "SB2 logs it as 'entropy' (sac/sac.py:168-170), the only entropy a user of Stable Baselines 2 could read.",
        "SquashedDiagGaussianDistribution.entropy() returns None (stable_baselines3/common/distributions.py:244-247).",
        "sac_entropy: gaussian, the pre-tanh entropy, which is what Figures 4.5, 4.10, 4.14 and 4.19 can have shown; "
        "protocol.sac_entropy: squashed gives a Monte-Carlo estimate after the tanh. The value metric is "
        'min(Q1, Q2)(s0, greedy action), as Section 3.1 states ("the minimum value of the two Q-value functions"), '
        "not the V network's output.",
        "the same metrics",
    ),
    (
        "A2C: optimizer",
        "tf.train.RMSPropOptimizer(decay=alpha 0.99, epsilon 1e-5) (a2c/a2c.py:65-66, 182-183): epsilon inside the square root, accumulator starting at 1.",
        "torch.optim.RMSprop (stable_baselines3/a2c/a2c.py:125-127): epsilon outside the square root, accumulator "
        "from 0; RMSpropTFLike (stable_baselines3/common/sb2_compat/rmsprop_tf_like.py:18-20, 103, 128) is "
        "TensorFlow's.",
        "policy_kwargs.optimizer_class: rmsprop_tf_like with alpha 0.99, eps 1e-5.",
        "optimizer_class: rmsprop",
    ),
    (
        "PPO1: loss and minibatches",
        "total_loss = pol_surr + pol_entpen + vf_loss, vf_loss = mean((V - R)^2): weight 1 "
        "(ppo1/pposgd_simple.py:147-149); advantages standardized once over the whole batch, numpy std, no epsilon "
        "(:265); no gradient clipping (flatgrad with clip_norm None, :194); optim_batchsize default 64 (:53-55).",
        "One PPO: loss = policy + ent_coef entropy + vf_coef mse (stable_baselines3/ppo/ppo.py:244, 256); "
        "per-minibatch standardization with torch's unbiased std + 1e-8 (:218-219); gradients always clipped "
        "at max_grad_norm (:277).",
        "drlbench.protocol.sb2.PPO1 with vf_coef 1.0, max_grad_norm null, batch_size 64.",
        "stable_baselines3.PPO with vf_coef 0.5, max_grad_norm 0.5, batch_size 32 (what this pipeline ran before)",
    ),
    (
        "PPO1 and PPO2: schedules",
        "Read at the start of an iteration, before its rollout: PPO1 cur_lrmult = max(1 - timesteps_so_far / "
        "total, 0) (ppo1/pposgd_simple.py:230-243), applied to step size and clip range (:127, 305); PPO2 "
        "frac = 1 - (update - 1) / n_updates (ppo2/ppo2.py:329-332).",
        "Progress is taken after the rollout (stable_baselines3/common/on_policy_algorithm.py:324, 330, 337): the "
        "last update of a linear schedule runs at rate 0.",
        "drlbench.protocol.sb2.PPO1 / PPO2 read the schedules before the rollout.",
        "after it",
    ),
    (
        "PPO2: value loss",
        "vf_loss = 0.5 mean(max((V - R)^2, (V_clipped - R)^2)) (ppo2/ppo2.py:171-178), weighted by vf_coef (:188); "
        "advantages standardized per minibatch with numpy's std + 1e-8 (:264-265).",
        "mean((V_clipped - R)^2) (stable_baselines3/ppo/ppo.py:240-244); torch's unbiased std (:218-219).",
        "drlbench.protocol.sb2.PPO2.",
        "stable_baselines3.PPO",
    ),
    (
        "TRPO: step",
        "Fisher-vector product on every 5th sample, fvpargs = [arr[::5] for arr in args] (trpo_mpi/trpo_mpi.py:356), "
        "plus damping (:317); a line-search try is accepted unless its losses are not finite, its mean "
        "KL(old || new) > 1.5 max_kl, or the surrogate got worse (:395-411); the KL is summed over action "
        "dimensions (common/distributions.py:407-410); conjugate gradient from x = 0 (common/cg.py:4-49); "
        "advantages standardized with numpy's std (:343).",
        "Full batch for the product; a step is accepted only if KL < target_kl and the objective strictly improves "
        "(sb3_contrib/trpo/trpo.py:341-346); sub_sampling_factor subsamples objective and KL too (:249); the KL is "
        "KL(new || old) averaged over action dimensions as well as samples (:284, 336; "
        "stable_baselines3/common/distributions.py:737), a trust region act_dim times wider; conjugate gradient from "
        "1e-4 randn (sb3_contrib/common/utils.py:104).",
        "drlbench.protocol.sb2.TRPO.",
        "sb3_contrib.TRPO",
    ),
    (
        "TRPO: critic optimizer",
        "MpiAdam, epsilon 1e-8 (common/mpi_adam.py:9); vf_iters epochs over minibatches of 128, the last partial one "
        "dropped (trpo_mpi/trpo_mpi.py:424-431, common/dataset.py:95-101).",
        "The policy's Adam, eps 1e-5 (stable_baselines3/common/policies.py:468-472); the partial minibatch kept (sb3_contrib/trpo/trpo.py:363).",
        "policy_kwargs.optimizer_kwargs.eps 1e-8; drlbench.protocol.sb2.TRPO drops the partial minibatch.",
        "eps 1e-5",
    ),
    (
        "DDPG: networks and update",
        "The action enters the critic after its first hidden layer (ddpg/policies.py:162-163); the actor's and the "
        "critic's output kernels start from U(-3e-3, 3e-3) (:141-143, 166-168), the hidden layers from TensorFlow's "
        "Glorot-uniform with zero biases; the actor and critic gradients come from one session run.",
        "The action is concatenated at the critic's input; PyTorch's default initialization; the critic is "
        "updated before the actor's loss is computed (stable_baselines3/td3/td3.py:195-208).",
        "drlbench.protocol.sb2.DDPG.",
        "drlbench.protocol.ddpg_two_rates.DDPG (SB3's DDPG with a critic learning rate)",
    ),
    (
        "DDPG: observations",
        "Normalized inside the model, (obs - mean) / sqrt(max(var, 1e-2)), clipped to observation_range (-5, 5) "
        "(ddpg/ddpg.py:202, 356-359; common/mpi_running_mean_std.py:34-36).",
        "VecNormalize: (obs - mean) / sqrt(var + 1e-8), clipped to +-10 (stable_baselines3/common/vec_env/vec_normalize.py:221).",
        "normalize: {clip_obs: 5.0, min_var: 0.01} (drlbench.protocol.models.FlooredVecNormalize).",
        "normalize: true",
    ),
    (
        "DDPG: warm-up",
        "No random actions: the noisy policy acts from the first step; training starts once the buffer holds a batch (ddpg/ddpg.py:959).",
        "learning_starts 100 uniformly random actions (stable_baselines3/common/off_policy_algorithm.py:401-403).",
        "learning_starts 0.",
        "learning_starts 100",
    ),
    (
        "TD3 and SAC: initialization",
        "tf.layers.dense defaults: Glorot-uniform kernels, zero biases (common/tf_layers.py:57, td3/policies.py:129-153, sac/policies.py:198-256).",
        "PyTorch nn.Linear: U(+-1/sqrt(fan_in)) for weights and biases (stable_baselines3/common/torch_layers.py:153-178).",
        "drlbench.protocol.sb2.TD3 and drlbench.protocol.sb2.SAC re-initialize as TensorFlow did.",
        "PyTorch's",
    ),
    (
        "Gym tasks",
        "gym 0.17's Hopper-v3, Walker2d-v3, HalfCheetah-v3, Ant-v3 on mujoco-py with MuJoCo 2.0, where Ant's "
        "contact forces are always zero (gymnasium/envs/mujoco/ant_v5.py:114-115; gym issue #1541).",
        "v4 is v3 on the mujoco bindings (gymnasium/envs/mujoco/hopper_v5.py:147, ant_v5.py:212). v5 changes "
        "Walker2d's right-foot friction 0.9 -> 1.9 (walker2d_v5.py:151), drops the alive bonus on the terminal "
        "step (hopper_v5.py:249-250, walker2d_v5.py:254-255; v4 pays it, hopper_v4.py:89-93) and always computes "
        "Ant's contact forces and cost (ant_v5.py:203-204, 379-380).",
        "Hopper-v4, Walker2d-v4, HalfCheetah-v4, Ant-v4 with use_contact_forces false (27 observations, no "
        "contact cost: v3 under MuJoCo 2.0 less its 84 always-zero entries; ant_v4.py:27, 69-73, 153-156).",
        "the same tasks (both arms)",
    ),
    (
        "Adam (all but A2C)",
        "MpiAdam (PPO1, TRPO's critic, DDPG; common/mpi_adam.py:55-62) and tf.train.AdamOptimizer (PPO2, TD3, SAC) "
        "add epsilon to sqrt(v) before the bias correction: the step is lr sqrt(1 - b2^t) / (1 - b1^t) m / "
        "(sqrt(v) + eps). Epsilon: 1e-5 in PPO1 (adam_epsilon) and PPO2 (ppo2/ppo2.py:206), 1e-8 elsewhere.",
        "torch.optim.Adam adds it after the correction (torch/optim/adam.py), an epsilon up to 32 times smaller "
        "in the first steps; SB3's SAC hard-codes torch's Adam for its entropy coefficient.",
        "policy_kwargs.optimizer_class: adam_tf_like (drlbench.protocol.sb2.optim.MpiAdam) with SB2's epsilon; "
        "drlbench.protocol.sb2.SAC uses it for the entropy coefficient too.",
        "optimizer_class: adam",
    ),
    (
        "Observation normalization (VecNormalize)",
        "clip_obs 10, epsilon 1e-8, (obs - mean) / sqrt(var + epsilon) (common/vec_env/vec_normalize.py:28-29, 117-119); RunningMeanStd starts at count 1e-4.",
        "The same (stable_baselines3/common/vec_env/vec_normalize.py:39-44, 221; common/running_mean_std.py:5-15).",
        "Not a difference.",
        "the same",
    ),
    (
        "On-policy initialization",
        "Orthogonal, gain sqrt(2) for hidden layers, 0.01 for the action mean, 1 for the value, zero biases, "
        "log std 0 (common/policies.py:83-87, 563-566; common/distributions.py:239-240).",
        "The same gains (stable_baselines3/common/policies.py:612-631); only the random draw differs.",
        "Not a difference in distribution.",
        "the same",
    ),
]

#: What could not be made faithful, with its expected effect.
KNOWN_DIFFERENCES = [
    (
        "Random numbers",
        "TensorFlow's and numpy's generators are not PyTorch's: no run reproduces a thesis run "
        "seed for seed. Only the distributions of results can be compared, which is what the thesis reports.",
    ),
    (
        "Simulators",
        "MuJoCo {mujoco} through the mujoco bindings instead of MuJoCo 2.0 through mujoco-py, pybullet "
        "{pybullet} instead of 3.0.4, dm-control {dm-control} instead of 0.0.322773188: the same models, but not bit-identical "
        "dynamics. Expected effect: small against the spread over seeds.",
    ),
    (
        "DDPG's normalizer statistics",
        "Stable Baselines 2 updated them with each stored observation and started "
        "from a count of 1e-2 (ddpg/ddpg.py:641); VecNormalize updates with every observation the environment "
        "returns and starts from 1e-4. The two agree after the first steps.",
    ),
    (
        "TD3's update order",
        "Stable Baselines 2 fetches the critic, actor and target updates in one session run "
        "(td3/td3.py:250-262), so the actor's gradient is taken at the critic before that step's update, and counts "
        "its policy delay from the rollout step ((step + grad_step) % 2, :386): the actor is updated on gradient steps "
        "0, 2, 4, .... SB3 steps the critic first, takes the actor's gradient at the updated critic, and updates the "
        "actor on steps 1, 3, 5, .... Both update the actor every second gradient step, with one critic step between "
        "them. Expected effect: small (the actor sees a critic one step newer), not measured apart from the port study.",
    ),
    (
        "A2C's schedule",
        "Stable Baselines 2 reads its 'linear' learning rate one sample before the end of the "
        "rollout (common/schedules.py:243-244), SB3 at its end: a difference of 1 / total steps in the rate.",
    ),
]


#: A contender's paper and its authors' code, at the commit whose files the deviations cite.
@dataclass(frozen=True)
class ContenderSources:
    paper: str
    code: str  # owner/name on GitHub, at `commit`
    commit: str


#: The paper column where the paper's own text was not read when the table was written: said, not guessed.
NOT_READ = "not checked against the paper"


@dataclass(frozen=True)
class Deviation:
    """One value of a contender: as it ran here, in its paper and in its authors' code, each with
    its source (a file of the authors' repository, at ContenderSources.commit, with its lines).

    The value as run is never written here: it is read (drlbench.report.deviations.deviation_table)
    off the finished runs' models, their manifests' `model` key (`part`: a key inside that value),
    else off the resolved config entry at `entry` (default: hyperparameters.policy_kwargs.NAME for
    policy.NAME, hyperparameters.NAME for NAME), else off the class's signature."""

    what: str
    model: str | None
    code: str
    code_source: str
    part: str | None = None
    entry: tuple[str, ...] | None = None
    paper: str = NOT_READ
    paper_source: str = ""


#: By class: what each contender's sources are.
CONTENDER_SOURCES = {
    "sb3_contrib.TQC": ContenderSources(
        paper='Kuznetsov, Shvechikov, Grishin and Vetrov 2020, "Controlling Overestimation Bias with Truncated Mixture of '
        'Continuous Distributional Quantile Critics", ICML 2020 (arXiv:2005.04269)',
        code="SamsungLabs/tqc_pytorch",
        commit="65114eba5d868e9f0355e33b96acab7530191f16",
    ),
    "sb3_contrib.CrossQ": ContenderSources(
        paper='Bhatt, Palenicek, Belousov, Argus, Amiranashvili, Brox and Peters 2024, "CrossQ: Batch Normalization in Deep '
        'Reinforcement Learning for Greater Sample Efficiency and Simplicity", ICLR 2024 (arXiv:1902.05605)',
        code="adityab/CrossQ",
        commit="a318a266679bec3f9d93c44e029860a6da077c89",
    ),
}

#: By class: the contender's values against its paper's and its authors' code's. The authors'
#: code is read at CONTENDER_SOURCES' commit (CrossQ's: `train.py -algo crossq`, which sets its
#: values on top of its own SAC, sbx/); a paper value is NOT_READ unless its text was read.
CONTENDER_DEVIATIONS = {
    "sb3_contrib.TQC": (
        Deviation("critics (n_critics)", "policy.n_critics", "5", "main.py:94, --n_nets"),
        Deviation("critic hidden layers", "policy.net_arch", "[512, 512, 512]", "tqc/structures.py:94", part="qf"),
        Deviation("actor hidden layers", "policy.net_arch", "[256, 256]", "tqc/structures.py:108", part="pi"),
        Deviation("quantiles per critic (n_quantiles)", "policy.n_quantiles", "25", "main.py:92"),
        Deviation(
            "top quantiles dropped per critic",
            "top_quantiles_to_drop_per_net",
            "2 by default; per task: Hopper 5, HalfCheetah 0, Walker2d 2, Ant 2, Humanoid 2",
            "main.py:93; README.md:42-48",
        ),
        Deviation("batch size", "batch_size", "256", "main.py:95"),
        Deviation("learning rate (actor, critics and entropy coefficient)", "learning_rate", "0.0003", "tqc/trainer.py:25-27"),
        Deviation("discount gamma", "gamma", "0.99", "main.py:96"),
        Deviation("target update rate tau", "tau", "0.005", "main.py:97"),
        Deviation("replay buffer", "buffer_size", "1000000", "tqc/structures.py:63"),
        Deviation(
            "warm-up (learning_starts)",
            "learning_starts",
            "no uniformly random warm-up: the policy acts from the first step; updates start once 256 (the batch size) steps are stored",
            "main.py:55, 65-66",
        ),
        Deviation("gradient steps per environment step", "gradient_steps", "1", "main.py:65-66"),
        Deviation("target entropy", "target_entropy", "-dim(A)", "main.py:45"),
        Deviation(
            "time limits",
            None,
            "bootstrap: the environment is unwrapped and its episodes cut at 1000 steps without a done",
            "main.py:16, 23, 68",
            entry=("time_limits",),
        ),
    ),
    "sb3_contrib.CrossQ": (
        Deviation(
            "critic hidden layers",
            "policy.net_arch",
            "[2048, 2048]",
            "train.py:131",
            part="qf",
            paper="[2048, 2048]",
            paper_source="as sb3-contrib {sb3-contrib} reports it, crossq/policies.py:405; not checked against the paper",
        ),
        Deviation("actor hidden layers", "policy.net_arch", "[256, 256]", "train.py:71", part="pi"),
        Deviation("critics (n_critics)", "policy.n_critics", "2", "train.py:129"),
        Deviation("learning rate (actor and critics)", "learning_rate", "0.001", "train.py:50, 197-198"),
        Deviation("Adam betas", "critic.optimizer_kwargs", "[0.5, 0.999]", "train.py:127, 187", part="betas"),
        Deviation("policy delay (critic updates per actor update)", "policy_delay", "3", "train.py:128"),
        Deviation("warm-up (learning_starts)", "learning_starts", "5000", "train.py:196"),
        Deviation("batch size", "batch_size", "256", "sbx/sac/sac.py:58, its default: train.py passes none"),
        Deviation(
            "gradient steps per environment step (UTD)",
            "gradient_steps",
            "1",
            "train.py:130",
            paper="1",
            paper_source='abstract: "a low UTD ratio of 1"',
        ),
        Deviation(
            "target networks (tau)",
            "tau",
            "1.0: none",
            "train.py:135",
            paper="none",
            paper_source='abstract: "removes target networks"',
        ),
        Deviation(
            "batch renormalization in critics and actor",
            "policy.batch_norm",
            "true: bn_mode brn_actor, batch renormalization in both",
            "train.py:45, 132; sbx/sac/policies.py:200-203, 286-287",
        ),
        Deviation(
            "batch renormalization momentum",
            "policy.batch_norm_momentum",
            "0.99 in flax's convention (running = 0.99 running + 0.01 batch), sb3-contrib's 0.01",
            "train.py:133; sbx/sac/policies.py:164-167",
        ),
        Deviation("batch renormalization epsilon", "policy.batch_norm_eps", "0.001", "sbx/sac/policies.py:72"),
        Deviation(
            "batch renormalization warm-up (training-mode passes on batch statistics)",
            "policy.renorm_warmup_steps",
            "100000",
            "sbx/sac/policies.py:159-160",
        ),
        Deviation("discount gamma", "gamma", "0.99 (0.9999 on Swimmer)", "train.py:200"),
        Deviation("replay buffer", "buffer_size", "1000000", "train.py:202"),
        Deviation("target entropy", "target_entropy", "-dim(A)", "sbx/sac/sac.py:175"),
    ),
}
