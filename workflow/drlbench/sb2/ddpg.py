"""Stable Baselines 2.10's DDPG networks and update inside Stable-Baselines3's DDPG.

SB3's constructor, replay buffer, rollouts and save/load are kept; what follows is SB2's
(paths relative to stable_baselines/, v2.10.0):

- Critic: the observation passes the first hidden layer alone; the action is concatenated to
  its activated output, then the remaining hidden layers and the output
  (ddpg/policies.py:157-168). SB3 concatenates at the input (common/policies.py:966,976).
- Hidden layers start as `tf.layers.dense` defaults, Glorot-uniform kernel and zero bias
  (ddpg/policies.py:137,158); the output layers of actor and critic start U(-3e-3, 3e-3)
  with zero bias (ddpg/policies.py:141-143,166-168). Targets start as copies (ddpg/ddpg.py:722).
- Default hidden layers [64, 64] for both networks (ddpg/policies.py:119-120); SB3 [400, 300].
- One training step: the target r + (1 - done) * gamma * Q'(s', mu'(s')) (ddpg/ddpg.py:396-397,
  410, 673-677); critic loss mean((Q(s, a) - target)^2) (ddpg/ddpg.py:514); actor loss
  -mean(Q(s, mu(s))) (ddpg/ddpg.py:495). Both gradients come from one sess.run at the same,
  pre-update parameters, then both Adam updates are applied (ddpg/ddpg.py:680-708). SB3 steps the
  critic first and builds the actor loss with the updated critic (td3/td3.py:195-208).
- No target policy smoothing (ddpg/ddpg.py:396-397); SB3's DDPG samples noise that it clamps
  to zero (ddpg/ddpg.py:108-109, td3/td3.py:177-179), so this class skips that draw.
- Targets soft-updated, target <- (1 - tau) target + tau online (ddpg/ddpg.py:95), after every
  training step (ddpg/ddpg.py:973-976).
- Adam as MpiAdam, beta1 0.9, beta2 0.999, epsilon 1e-8 (ddpg/ddpg.py:503-504,534-535): same
  constants as torch.optim.Adam, but bias correction is folded into the step size and epsilon
  is added to the uncorrected sqrt(v) (common/mpi_adam.py:55-62), which torch does not do.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BaseModel, BasePolicy, ContinuousCritic
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, create_mlp
from stable_baselines3.common.utils import polyak_update
from stable_baselines3.td3.policies import Actor, TD3Policy
from torch import nn
from torch.nn import functional as F

from drlbench import algorithms
from drlbench.sb2.init import tf_dense_init, uniform_output_init


class MpiAdam(th.optim.Optimizer):
    """Adam with SB2 MpiAdam's arithmetic (common/mpi_adam.py:55-62): the parameter moves by
    -lr * sqrt(1 - beta2^t) / (1 - beta1^t) * m / (sqrt(v) + eps)."""

    def __init__(self, params, lr: float = 1e-3, betas: tuple[float, float] = (0.9, 0.999), eps: float = 1e-8):
        super().__init__(params, dict(lr=lr, betas=betas, eps=eps))

    @th.no_grad()
    def step(self, closure=None):
        for group in self.param_groups:
            beta1, beta2 = group["betas"]
            for param in group["params"]:
                if param.grad is None:
                    continue
                state = self.state[param]
                if not state:
                    state["step"] = 0
                    state["exp_avg"] = th.zeros_like(param)
                    state["exp_avg_sq"] = th.zeros_like(param)
                state["step"] += 1
                t = state["step"]
                step_size = group["lr"] * math.sqrt(1 - beta2**t) / (1 - beta1**t)
                state["exp_avg"].mul_(beta1).add_(param.grad, alpha=1 - beta1)
                state["exp_avg_sq"].mul_(beta2).addcmul_(param.grad, param.grad, value=1 - beta2)
                param.addcdiv_(state["exp_avg"], state["exp_avg_sq"].sqrt().add_(group["eps"]), value=-step_size)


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
        BaseModel.__init__(
            self, observation_space, action_space, features_extractor=features_extractor, normalize_images=normalize_images
        )
        self.share_features_extractor = share_features_extractor
        self.n_critics = n_critics
        self.q_networks: list[nn.Module] = []
        for idx in range(n_critics):
            q_net = SB2QNetwork(features_dim, get_action_dim(action_space), net_arch, activation_fn)
            tf_dense_init(q_net)
            uniform_output_init(q_net.rest[-1])
            self.add_module(f"qf{idx}", q_net)
            self.q_networks.append(q_net)


class SB2DDPGPolicy(TD3Policy):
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


class DDPG(algorithms.DDPG):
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
