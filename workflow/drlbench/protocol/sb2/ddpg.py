"""Stable Baselines 2.10's DDPG networks and update inside Stable-Baselines3's DDPG.

SB3's constructor, replay buffer, rollouts and save/load are kept; the rest is SB2's. SB2 paths
are relative to stable_baselines/ (v2.10.0), SB3 paths (the pinned version,
envs/requirements.txt) start with stable_baselines3/.

- Critic: the observation alone passes the first hidden layer; the action is concatenated to
  its activated output, then the remaining hidden layers and the output
  (ddpg/policies.py:157-168, concat at 162-163). SB3 concatenates at the input
  (stable_baselines3/common/policies.py:966,976).
- Hidden layers start as `tf.layers.dense` defaults, Glorot-uniform kernel and zero bias
  (ddpg/policies.py:137,158); the actor's and critic's output layers start U(-3e-3, 3e-3), zero
  bias (ddpg/policies.py:141-143,166-168). Targets start as copies (ddpg/ddpg.py:722).
  SB3 keeps PyTorch's nn.Linear default.
- Hidden layers default to [64, 64] (ddpg/policies.py:119-120); SB3 [400, 300]
  (stable_baselines3/td3/policies.py:145).
- One training step: target r + (1 - done) * gamma * Q'(s', mu'(s')) (ddpg/ddpg.py:396-397,410,
  673-677); critic loss mean((Q(s, a) - target)^2) (ddpg/ddpg.py:514); actor loss
  -mean(Q(s, mu(s))) (ddpg/ddpg.py:495). Both gradients come from one sess.run at the same,
  pre-update parameters, then both Adam updates are applied (ddpg/ddpg.py:680-708). SB3 steps
  the critic first and builds the actor loss with the updated critic
  (stable_baselines3/td3/td3.py:195-208).
- No target policy smoothing (ddpg/ddpg.py:396-397). SB3's DDPG draws noise that it clamps to
  zero (stable_baselines3/ddpg/ddpg.py:107-109, stable_baselines3/td3/td3.py:177-179); this
  class skips that draw.
- Targets: target <- (1 - tau) target + tau online (ddpg/ddpg.py:95) after every training step
  (ddpg/ddpg.py:973-976).
- Adam as MpiAdam, beta1 0.9, beta2 0.999, epsilon 1e-8 (ddpg/ddpg.py:503-504,534-535): the
  constants of torch.optim.Adam (stable_baselines3/td3/policies.py:124), but the bias correction
  is folded into the step size and epsilon is added to the uncorrected sqrt(v)
  (common/mpi_adam.py:55-62), i.e. torch's epsilon times 1 / sqrt(1 - beta2^t).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BaseModel, BasePolicy, ContinuousCritic
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, create_mlp
from stable_baselines3.td3.policies import Actor, TD3Policy
from torch import nn
from torch.nn import functional as F

from drlbench.protocol import ddpg_two_rates
from drlbench.protocol.sb2.init import tf_dense_init, uniform_output_init
from drlbench.protocol.sb2.optim import MpiAdam
from drlbench.protocol.sb3_patches import ModeOnce, polyak_update


class SB2QNetwork(nn.Module):
    """Q(s, a) with the action joining after the first hidden layer. It takes SB3's
    cat([features, action]) and splits it, so ContinuousCritic.forward/q1_forward work unchanged."""

    def __init__(self, features_dim: int, action_dim: int, net_arch: list[int], activation_fn: type[nn.Module]):
        super().__init__()
        assert len(net_arch) >= 1, "SB2's critic needs a hidden layer to join the action to"
        self.features_dim = features_dim
        self.first = nn.Sequential(nn.Linear(features_dim, net_arch[0]), activation_fn())
        self.rest = nn.Sequential(*create_mlp(net_arch[0] + action_dim, 1, net_arch[1:], activation_fn))

    def forward(self, features_and_action: th.Tensor) -> th.Tensor:
        features = features_and_action[:, : self.features_dim]
        action = features_and_action[:, self.features_dim :]
        return self.rest(th.cat([self.first(features), action], dim=1))


class SB2Critic(ContinuousCritic):
    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_images: bool = True,
        n_critics: int = 1,
        share_features_extractor: bool = True,
    ):
        # ContinuousCritic.__init__ would build (and draw weights for) SB3's nets; skip it.
        BaseModel.__init__(self, observation_space, action_space, features_extractor=features_extractor, normalize_images=normalize_images)
        self.share_features_extractor = share_features_extractor
        self.n_critics = n_critics
        self.q_networks: list[nn.Module] = []
        for idx in range(n_critics):
            q_net = SB2QNetwork(features_dim, get_action_dim(action_space), net_arch, activation_fn)
            tf_dense_init(q_net)
            uniform_output_init(q_net.rest[-1])
            self.add_module(f"qf{idx}", q_net)
            self.q_networks.append(q_net)


class SB2DDPGPolicy(ModeOnce, TD3Policy):
    """SB2 DDPG's MlpPolicy: one critic, SB2's critic and initialisation, MpiAdam."""

    def __init__(
        self,
        *args: Any,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        optimizer_class: type[th.optim.Optimizer] = MpiAdam,
        n_critics: int = 1,
        **kwargs: Any,
    ):
        assert n_critics == 1, "SB2's DDPG has one critic"
        super().__init__(
            *args,
            net_arch=[64, 64] if net_arch is None else net_arch,
            optimizer_class=optimizer_class,
            n_critics=n_critics,
            **kwargs,
        )

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Actor:
        actor = super().make_actor(features_extractor)
        tf_dense_init(actor.mu)
        uniform_output_init([m for m in actor.mu if isinstance(m, nn.Linear)][-1])
        return actor

    def make_critic(self, features_extractor: BaseFeaturesExtractor | None = None) -> SB2Critic:
        critic_kwargs = self._update_features_extractor(self.critic_kwargs, features_extractor)
        return SB2Critic(**critic_kwargs).to(self.device)


class DDPG(ddpg_two_rates.DDPG):
    """drlbench's DDPG (SB3 with a critic learning rate) with SB2 2.10's networks and update."""

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": SB2DDPGPolicy}

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        self.policy.set_training_mode(True)
        self._update_learning_rate([self.actor.optimizer, self.critic.optimizer])
        actor_params, critic_params = list(self.actor.parameters()), list(self.critic.parameters())

        actor_losses, critic_losses = [], []
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            discounts = data.discounts if data.discounts is not None else self.gamma
            with th.no_grad():
                next_q = self.critic_target(data.next_observations, self.actor_target(data.next_observations))[0]
                target_q = data.rewards + (1 - data.dones) * discounts * next_q

            critic_loss = F.mse_loss(self.critic(data.observations, data.actions)[0], target_q)
            actor_loss = -self.critic.q1_forward(data.observations, self.actor(data.observations)).mean()
            # Both gradients at the pre-update parameters, as SB2's single sess.run; each loss
            # differentiates only its own network's parameters.
            actor_grads = th.autograd.grad(actor_loss, actor_params)
            critic_grads = th.autograd.grad(critic_loss, critic_params)
            for params, grads in ((actor_params, actor_grads), (critic_params, critic_grads)):
                for param, grad in zip(params, grads, strict=True):
                    param.grad = grad
            self.actor.optimizer.step()
            self.critic.optimizer.step()

            polyak_update(self.critic.parameters(), self.critic_target.parameters(), self.tau)
            polyak_update(self.actor.parameters(), self.actor_target.parameters(), self.tau)
            actor_losses.append(actor_loss.item())
            critic_losses.append(critic_loss.item())

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/actor_loss", np.mean(actor_losses))
        self.logger.record("train/critic_loss", np.mean(critic_losses))
