"""Stable Baselines 2.10's SAC (the original one, with a state-value network V and its target)
inside Stable-Baselines3's SAC: SB3's constructor, replay buffer, rollouts and save/load, SB2's
networks and updates. Citations: SB2 paths under stable_baselines/ (v2.10.0).

- V(s) with the critics' hidden layers; SB2's one `layers` builds pi, qf1, qf2 and vf
  (sac/policies.py:196, 238-242, 250-256). V_target is a copy of V only, equal to V at the
  start; there are no target Q networks (sac/sac.py:206-210, 272-275, 309, 314).
- Q target for both Q1 and Q2: r + (1 - done) * gamma * V_target(s'), no gradient
  (sac/sac.py:217-220); losses 0.5 * mean squared error each (sac/sac.py:224-225).
- V target: min(Q1, Q2)(s, a~pi) - alpha * log pi(a|s), no gradient; loss 0.5 * MSE
  (sac/sac.py:214, 249-250).
- Policy loss: mean(alpha * log pi - Q1(s, a~pi)), Q1 only (sac/sac.py:237, 243).
- alpha ('auto'): log alpha starts at log(1.0), target entropy -dim(A),
  loss -mean(log alpha * stop_gradient(log pi + target)) (sac/sac.py:179-199, 231-233); as SB3's.
- Adam optimizers, all at one learning rate: one for pi, one for Q1 + Q2 + V together, one for
  log alpha (sac/sac.py:233, 256-261, 280).
- One sess.run per gradient step: the three updates are chained by control_dependencies
  (pi, then Q/V, then alpha) but all read the same forward pass, and each gradient involves only
  its own variables, so every gradient is from the pre-update parameters, with the same sampled
  action a~pi for every loss (sac/sac.py:167, 279-293, 343). SB3 instead steps the critic first
  and takes the actor's gradient through the updated critic.
- log pi(a|s): Gaussian log-likelihood with (std + 1e-6) in the denominator, then the tanh
  correction log(1 - tanh(u)^2 + 1e-6) (sac/policies.py:8, 24-25, 63, 212-221).
- V_target <- (1 - tau) V_target + tau V when (step + grad_step) % target_update_interval == 0,
  step being the index of the last environment step (sac/sac.py:267-270, 466-468).
- Every layer initialised as tf.layers.dense: Glorot-uniform kernels, zero biases
  (common/tf_layers.py:57, sac/policies.py:198, 201, 242, 252, 256).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
import torch as th
from stable_baselines3 import SAC as SB3SAC
from stable_baselines3.common.buffers import ReplayBufferSamples
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BaseModel, BasePolicy
from stable_baselines3.common.torch_layers import create_mlp
from stable_baselines3.sac.policies import SACPolicy
from torch import nn

from drlbench.protocol.sb2.init import tf_dense_init
from drlbench.protocol.sb3_patches import ModeOnce, polyak_update

EPS = 1e-6  # SB2's sac/policies.py:8


class ValueNetwork(BaseModel):
    """V(s): an MLP on the observation's features."""

    def __init__(
        self,
        observation_space,
        action_space,
        net_arch,
        features_extractor,
        features_dim,
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_images: bool = True,
    ):
        super().__init__(observation_space, action_space, features_extractor=features_extractor, normalize_images=normalize_images)
        self.vf = nn.Sequential(*create_mlp(features_dim, 1, net_arch, activation_fn))

    def forward(self, obs: th.Tensor) -> th.Tensor:
        return self.vf(self.extract_features(obs, self.features_extractor))


class SB2SACPolicy(ModeOnce, SACPolicy):
    """SB3's actor and twin critic, plus V (`value_net`) and V_target (`value_target`), no
    critic_target. `critic.optimizer` holds Q1, Q2 and V, as SB2's one value optimizer."""

    def _build(self, lr_schedule) -> None:
        assert self.critic_kwargs["n_critics"] == 2 and not self.share_features_extractor
        self.actor = self.make_actor()
        self.critic = self.make_critic()
        value_kwargs = self._update_features_extractor({**self.net_args, "net_arch": self.critic_kwargs["net_arch"]})
        self.value_net = ValueNetwork(**value_kwargs).to(self.device)
        for module in (self.actor, self.critic, self.value_net):
            tf_dense_init(module)
        self.value_target = ValueNetwork(**value_kwargs).to(self.device)
        self.value_target.load_state_dict(self.value_net.state_dict())
        self.value_target.set_training_mode(False)

        self.actor.optimizer = self.optimizer_class(self.actor.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)
        values_params = [*self.critic.parameters(), *self.value_net.parameters()]
        self.critic.optimizer = self.optimizer_class(values_params, lr=lr_schedule(1), **self.optimizer_kwargs)

    def switch_training_mode(self, mode: bool) -> None:
        super().switch_training_mode(mode)
        self.value_net.set_training_mode(mode)


def sb2_sample(mean: th.Tensor, log_std: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
    """A reparameterised tanh-Gaussian action and its log-likelihood, as SB2 computes it (EPS in
    the Gaussian's denominator, unlike torch's Normal.log_prob)."""
    std = th.exp(log_std)
    u = mean + th.randn_like(mean) * std
    log_prob = (-0.5 * (((u - mean) / (std + EPS)) ** 2 + 2 * log_std + math.log(2 * math.pi))).sum(dim=1)
    action = th.tanh(u)
    return action, log_prob - th.log(1 - action**2 + EPS).sum(dim=1)


class SAC(SB3SAC):
    """SB3's SAC running Stable Baselines 2.10's SAC updates (see the module docstring)."""

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": SB2SACPolicy}
    policy: SB2SACPolicy

    def _setup_model(self) -> None:
        # SB3's SAC._setup_model would read critic_target, which this policy does not have.
        OffPolicyAlgorithm._setup_model(self)
        assert self.n_steps == 1, "SB2's SAC has one-step targets"
        self._create_aliases()
        if self.target_entropy == "auto":
            self.target_entropy = float(-np.prod(self.env.action_space.shape).astype(np.float32))
        else:
            self.target_entropy = float(self.target_entropy)
        if isinstance(self.ent_coef, str) and self.ent_coef.startswith("auto"):
            init_value = float(self.ent_coef.split("_")[1]) if "_" in self.ent_coef else 1.0
            self.log_ent_coef = th.log(th.ones(1, device=self.device) * init_value).requires_grad_(True)
            # SB2: a third Adam of the same kind (sac/sac.py:233); SB3 hard-codes torch's Adam.
            self.ent_coef_optimizer = self.policy.optimizer_class([self.log_ent_coef], lr=self.lr_schedule(1), **self.policy.optimizer_kwargs)
        else:
            self.ent_coef_tensor = th.tensor(float(self.ent_coef), device=self.device)

    def _create_aliases(self) -> None:
        self.actor = self.policy.actor
        self.critic = self.policy.critic
        self.value_net = self.policy.value_net
        self.value_target = self.policy.value_target

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "value_net", "value_target"]

    def losses(self, data: ReplayBufferSamples) -> dict[str, th.Tensor]:
        """SB2's losses on one batch, from one forward pass and one sampled action per state."""
        obs = data.observations
        mean, log_std, _ = self.actor.get_action_dist_params(obs)
        actions_pi, log_prob = sb2_sample(mean, log_std)
        log_prob = log_prob.reshape(-1, 1)
        if self.log_ent_coef is not None:
            ent_coef = th.exp(self.log_ent_coef.detach())
            ent_coef_loss = -(self.log_ent_coef * (log_prob + self.target_entropy).detach()).mean()
        else:
            ent_coef, ent_coef_loss = self.ent_coef_tensor, None

        qf1, qf2 = self.critic(obs, data.actions)
        qf1_pi, qf2_pi = self.critic(obs, actions_pi)
        value = self.value_net(obs)
        with th.no_grad():
            q_backup = data.rewards + (1 - data.dones) * self.gamma * self.value_target(data.next_observations)
            v_backup = th.min(qf1_pi, qf2_pi) - ent_coef * log_prob
        return {
            "policy_loss": (ent_coef * log_prob - qf1_pi).mean(),
            "qf1_loss": 0.5 * ((q_backup - qf1) ** 2).mean(),
            "qf2_loss": 0.5 * ((q_backup - qf2) ** 2).mean(),
            "value_loss": 0.5 * ((value - v_backup) ** 2).mean(),
            "ent_coef_loss": ent_coef_loss,
            "ent_coef": ent_coef,
        }

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        self.policy.set_training_mode(True)
        steps = [(self.actor.optimizer, "policy")]
        steps.append((self.critic.optimizer, "values"))
        if self.ent_coef_optimizer is not None:
            steps.append((self.ent_coef_optimizer, "ent_coef"))
        self._update_learning_rate([optimizer for optimizer, _ in steps])

        step = self.num_timesteps - 1  # SB2's loop index of the environment step just taken
        params = {name: [p for group in optimizer.param_groups for p in group["params"]] for optimizer, name in steps}
        logs: dict[str, list[float]] = {}
        for grad_step in range(gradient_steps):
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            losses = self.losses(data)
            totals = {
                "policy": losses["policy_loss"],
                "values": losses["qf1_loss"] + losses["qf2_loss"] + losses["value_loss"],
                "ent_coef": losses["ent_coef_loss"],
            }
            # All gradients first (each only into its optimizer's parameters), then the steps.
            for optimizer, name in steps:
                optimizer.zero_grad()
                totals[name].backward(inputs=params[name])
            for optimizer, _ in steps:
                optimizer.step()
            if (step + grad_step) % self.target_update_interval == 0:
                polyak_update(self.value_net.parameters(), self.value_target.parameters(), self.tau)
            for name, value in losses.items():
                if value is not None:
                    logs.setdefault(name, []).append(value.item())

        self._n_updates += gradient_steps
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        for name, values in logs.items():
            self.logger.record(f"train/{name}", float(np.mean(values)))
