"""Stable Baselines 2.10's PPO1 and PPO2 updates on Stable-Baselines3's PPO (rollout, buffers,
save/load). Source lines are of stable_baselines v2.10.0 (commit cfcdb2f).

Both, unlike SB3's PPO:
- evaluate their schedules before the rollout: PPO1 `cur_lrmult = max(1 - timesteps_so_far /
  total_timesteps, 0)` (ppo1/pposgd_simple.py:240-243), PPO2 `frac = 1 - (update - 1) /
  n_updates` (ppo2/ppo2.py:329); SB3 computes progress after it (on_policy_algorithm.py:330),
  so its last update runs at learning rate 0;
- standardize advantages with numpy's std (ddof 0); SB3 uses torch's (ddof 1).
PPO1 (ppo1/pposgd_simple.py):
- advantages standardized once over the whole batch, without epsilon (:265);
- total loss pol_surr + pol_entpen + vf_loss, vf_loss = mean((V - R)^2) (:147-149): the value
  term weighs 1 (config: vf_coef 1.0), no value clipping;
- no gradient clipping (MpiAdam applies the raw gradient, :292): config max_grad_norm null.
PPO2 (ppo2/ppo2.py):
- advantages standardized per minibatch, (adv - mean) / (std + 1e-8) (:264-265);
- vf_loss = 0.5 * mean(max((V - R)^2, (V_clipped - R)^2)) (:171-178), weighed by vf_coef (:188);
  SB3: mean((V_clipped - R)^2) (ppo/ppo.py:240-244).
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from stable_baselines3 import PPO
from stable_baselines3.common.utils import explained_variance


def standardized(values: torch.Tensor, epsilon: float) -> torch.Tensor:
    """(x - mean(x)) / (std(x) + epsilon) with the population std (numpy's ddof 0)."""
    return (values - values.mean()) / (values.std(correction=0) + epsilon)


class _SB2PPO(PPO):
    """SB3's PPO rollout with a Stable Baselines 2 minibatch update; hooks: how advantages are
    standardized, and the value loss."""

    minibatch_advantage_epsilon: float | None = None  # None: not standardized per minibatch

    def __init__(self, *args, **kwargs):
        # Both always standardize advantages and have no KL early stop: refuse settings they lack.
        if not kwargs.get("normalize_advantage", True) or kwargs.get("target_kl") is not None:
            raise ValueError(f"{type(self).__name__} always standardizes advantages and has no target_kl")
        super().__init__(*args, **kwargs)

    def _update_current_progress_remaining(self, num_timesteps: int, total_timesteps: int) -> None:
        # SB2 reads its schedules at the start of the iteration, before this rollout's steps.
        super()._update_current_progress_remaining(num_timesteps - self.n_steps * self.n_envs, total_timesteps)

    def _prepare_rollout(self) -> None:
        """Called once per update, before the minibatches."""

    def _value_loss(self, values: torch.Tensor, old_values: torch.Tensor, returns: torch.Tensor, clip_range_vf: float | None) -> torch.Tensor:
        raise NotImplementedError

    def train(self) -> None:
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        clip_range = self.clip_range(self._current_progress_remaining)
        clip_range_vf = None if self.clip_range_vf is None else self.clip_range_vf(self._current_progress_remaining)
        self._prepare_rollout()
        pg_losses, value_losses, entropy_losses, clip_fractions, approx_kls = [], [], [], [], []
        for _ in range(self.n_epochs):
            for data in self.rollout_buffer.get(self.batch_size):
                values, log_prob, entropy = self.policy.evaluate_actions(data.observations, data.actions)
                values = values.flatten()
                advantages = data.advantages
                if self.minibatch_advantage_epsilon is not None:
                    advantages = standardized(advantages, self.minibatch_advantage_epsilon)
                ratio = torch.exp(log_prob - data.old_log_prob)
                policy_loss = -torch.min(advantages * ratio, advantages * torch.clamp(ratio, 1 - clip_range, 1 + clip_range)).mean()
                value_loss = self._value_loss(values, data.old_values, data.returns, clip_range_vf)
                entropy_loss = -torch.mean(entropy)
                loss = policy_loss + self.ent_coef * entropy_loss + self.vf_coef * value_loss
                self.policy.optimizer.zero_grad()
                loss.backward()
                if self.max_grad_norm is not None:
                    torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()
                with torch.no_grad():
                    log_ratio = log_prob - data.old_log_prob
                    approx_kls.append(torch.mean(torch.exp(log_ratio) - 1 - log_ratio).item())
                pg_losses.append(policy_loss.item())
                value_losses.append(value_loss.item())
                entropy_losses.append(entropy_loss.item())
                clip_fractions.append(torch.mean((torch.abs(ratio - 1) > clip_range).float()).item())
            self._n_updates += 1
        self.logger.record("train/entropy_loss", np.mean(entropy_losses))
        self.logger.record("train/policy_gradient_loss", np.mean(pg_losses))
        self.logger.record("train/value_loss", np.mean(value_losses))
        self.logger.record("train/approx_kl", np.mean(approx_kls))
        self.logger.record("train/clip_fraction", np.mean(clip_fractions))
        self.logger.record("train/explained_variance", explained_variance(self.rollout_buffer.values.flatten(), self.rollout_buffer.returns.flatten()))
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/clip_range", clip_range)


class PPO1(_SB2PPO):
    """Stable Baselines 2's PPO1 (pposgd_simple): whole-batch advantage standardization, value
    loss mean((V - R)^2) unclipped, no gradient clipping when max_grad_norm is None."""

    def __init__(self, *args, **kwargs):
        if kwargs.get("clip_range_vf") is not None:
            raise ValueError("PPO1 does not clip its value function: clip_range_vf must be None")
        super().__init__(*args, **kwargs)

    def _prepare_rollout(self) -> None:
        # Once over the whole batch, no epsilon (atarg.std() of numpy). The buffer holds (n_steps, n_envs).
        advantages = self.rollout_buffer.advantages
        self.rollout_buffer.advantages = (advantages - advantages.mean()) / advantages.std()

    def _value_loss(self, values, old_values, returns, clip_range_vf):
        return F.mse_loss(values, returns)


class PPO2(_SB2PPO):
    """Stable Baselines 2's PPO2: per-minibatch advantage standardization with epsilon 1e-8;
    value loss 0.5 * mean(max(unclipped^2, clipped^2)) when clip_range_vf is set."""

    minibatch_advantage_epsilon = 1e-8

    def _value_loss(self, values, old_values, returns, clip_range_vf):
        unclipped = (values - returns) ** 2
        if clip_range_vf is None:  # SB2: a negative cliprange_vf; max(u, u) = u
            return 0.5 * unclipped.mean()
        clipped = (old_values + torch.clamp(values - old_values, -clip_range_vf, clip_range_vf) - returns) ** 2
        return 0.5 * torch.max(unclipped, clipped).mean()
