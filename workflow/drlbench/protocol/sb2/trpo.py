"""sb3-contrib's TRPO with the policy and critic update of Stable Baselines 2.10.0's TRPO.

Rollout collection, the policy class, GAE (`gae_lambda`) and save/load are sb3-contrib's; `train()`
follows SB2 (paths relative to `stable_baselines/`):

- advantages standardized over the whole batch, numpy std (ddof=0) + 1e-8
  (`trpo_mpi/trpo_mpi.py:343`); sb3-contrib divides by torch's unbiased std.
- surrogate `optimgain = mean(ratio * adv) + entcoeff * mean(entropy)`, here `ent_coef`
  (`trpo_mpi/trpo_mpi.py:153-165`); sb3-contrib has no entropy term.
- mean KL(old || new) (`kloldnew`, `trpo_mpi/trpo_mpi.py:152-154`), summed over action dimensions
  (`common/distributions.py:407-410`); sb3-contrib uses KL(new || old) and, for Gaussians, also
  averages over action dimensions.
- policy gradient on the full batch (`trpo_mpi/trpo_mpi.py:353,373`); a zero gradient
  (`np.allclose(grad, 0)`) skips the policy step (`trpo_mpi/trpo_mpi.py:379-380`).
- Fisher-vector product: Hessian-vector product of the mean KL on every 5th sample, plus
  `cg_damping * v` (`trpo_mpi/trpo_mpi.py:187-190,316-317,356`).
- conjugate gradient from x = 0, `cg_max_steps` (SB2 `cg_iters`) iterations, stop once r.r < 1e-10
  (`common/cg.py:4-49`); sb3-contrib starts from 1e-4 * randn.
- full step `stepdir / sqrt(|0.5 s.Fs| / max_kl)`, F with damping, on the subsample
  (`trpo_mpi/trpo_mpi.py:386-390`).
- line search from step size 1, times `line_search_shrinking_factor` (SB2: 0.5) for up to
  `line_search_max_iter` (SB2: 10) tries, acceptance as `accept_step`
  (`trpo_mpi/trpo_mpi.py:393-411`); no accepted try restores the old parameters
  (`trpo_mpi/trpo_mpi.py:412-414`).
- critic: `n_critic_updates` (SB2 `vf_iters`) epochs over shuffled minibatches of `batch_size`
  (SB2 fixes 128), the final partial minibatch dropped, mean squared error to the returns
  computed before the policy step, Adam at `learning_rate` (SB2 `vf_stepsize`)
  (`trpo_mpi/trpo_mpi.py:158,424-431`, `common/dataset.py:95-101`).

Defaults are SB2's (`trpo_mpi/trpo_mpi.py:50-51`), not sb3-contrib's.
"""

from __future__ import annotations

import copy
import math
from functools import partial

import numpy as np
import sb3_contrib
import torch as th
from gymnasium import spaces
from stable_baselines3.common.distributions import kl_divergence
from stable_baselines3.common.utils import explained_variance
from torch.nn import functional as F

FVP_SUBSAMPLE = 5  # SB2: fvpargs = [arr[::5] for arr in args]


def accept_step(kl: float, improvement: float, max_kl: float, finite: bool) -> bool:
    """Whether a line-search try is kept: ``finite and kl <= 1.5 * max_kl and improvement >= 0``.

    SB2 `trpo_mpi/trpo_mpi.py:402-410` rejects non-finite losses, ``kl_loss > self.max_kl * 1.5``
    and ``improve < 0`` (so no change, improvement == 0, is accepted). `kl` is the mean
    KL(old || new); `improvement` is the new surrogate minus the old.
    """
    return bool(finite) and kl <= 1.5 * max_kl and improvement >= 0


def mean_kl(old_dist, new_dist) -> th.Tensor:
    """Mean over samples of KL(old || new), summed over action dimensions (SB2's `kl`)."""
    kl = kl_divergence(old_dist, new_dist)
    return (kl.sum(dim=1) if kl.dim() > 1 else kl).mean()


def conjugate_gradient(f_ax, b: th.Tensor, cg_iters: int, residual_tol: float = 1e-10) -> th.Tensor:
    """SB2's `common/cg.py` solver for F x = b, started at x = 0."""
    p, r, x = b.clone(), b.clone(), th.zeros_like(b)
    rdotr = r.dot(r)
    for _ in range(cg_iters):
        z = f_ax(p)
        v = rdotr / p.dot(z)
        x += v * p
        r -= v * z
        new_rdotr = r.dot(r)
        p = r + (new_rdotr / rdotr) * p
        rdotr = new_rdotr
        if rdotr < residual_tol:
            break
    return x


def flat_grad(output: th.Tensor, params, **kwargs) -> th.Tensor:
    """d output / d params, flattened; zeros for parameters `output` does not depend on."""
    grads = th.autograd.grad(output, params, allow_unused=True, **kwargs)
    return th.cat([(th.zeros_like(p) if g is None else g).reshape(-1) for g, p in zip(grads, params)])


def set_flat(params, flat: th.Tensor) -> None:
    with th.no_grad():
        start = 0
        for p in params:
            p.copy_(flat[start : start + p.numel()].view_as(p))
            start += p.numel()


class TRPO(sb3_contrib.TRPO):
    """sb3-contrib TRPO whose `train()` is Stable Baselines 2.10's update (see module docstring).

    `ent_coef` is SB2's `entcoeff`; `sub_sampling_factor` must stay 1 (SB2 subsamples only the
    Fisher-vector product, always every 5th sample).
    """

    def __init__(
        self,
        policy,
        env,
        learning_rate=3e-4,
        n_steps: int = 1024,
        batch_size: int = 128,
        gamma: float = 0.99,
        cg_max_steps: int = 10,
        cg_damping: float = 1e-2,
        line_search_shrinking_factor: float = 0.5,
        line_search_max_iter: int = 10,
        n_critic_updates: int = 3,
        gae_lambda: float = 0.98,
        target_kl: float = 0.01,
        sub_sampling_factor: int = 1,
        ent_coef: float = 0.0,
        _init_setup_model: bool = True,
        **kwargs,
    ):
        if sub_sampling_factor != 1:
            raise ValueError("sub_sampling_factor must be 1: SB2 subsamples only the Fisher-vector product")
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            n_steps=n_steps,
            batch_size=batch_size,
            gamma=gamma,
            cg_max_steps=cg_max_steps,
            cg_damping=cg_damping,
            line_search_shrinking_factor=line_search_shrinking_factor,
            line_search_max_iter=line_search_max_iter,
            n_critic_updates=n_critic_updates,
            gae_lambda=gae_lambda,
            target_kl=target_kl,
            sub_sampling_factor=sub_sampling_factor,
            _init_setup_model=False,
            **kwargs,
        )
        self.ent_coef = ent_coef  # the parent passes 0.0 to OnPolicyAlgorithm
        if _init_setup_model:
            self._setup_model()

    def _actor_params(self) -> list[th.nn.Parameter]:
        # sb3-contrib's rule (trpo.py:202): everything but the critic's parameters
        return [p for name, p in self.policy.named_parameters() if "value" not in name]

    def _full_batch(self):
        """The rollout buffer flattened as `RolloutBuffer.get` does, in time order (not shuffled)."""
        buf = self.rollout_buffer
        if not buf.generator_ready:
            for name in ("observations", "actions", "values", "log_probs", "advantages", "returns"):
                buf.__dict__[name] = buf.swap_and_flatten(buf.__dict__[name])
            buf.generator_ready = True
        return buf._get_samples(np.arange(buf.buffer_size * buf.n_envs))

    def _objective(self, observations, actions, advantages, old_dist, old_log_prob):
        """SB2's (optimgain, meankl, finite): surrogate + entropy bonus, KL(old || new)."""
        dist = self.policy.get_distribution(observations)
        ratio = th.exp(dist.log_prob(actions) - old_log_prob)
        surrogate = (ratio * advantages).mean()
        entropy = dist.entropy()
        entropy = surrogate.new_zeros(()) if entropy is None else entropy.mean()
        gain = surrogate + self.ent_coef * entropy
        kl = mean_kl(old_dist, dist)
        finite = bool(th.isfinite(th.stack([gain, kl, surrogate, entropy])).all())
        return gain, kl, finite

    def fisher_vector_product_fn(self, observations, params):
        """v -> (Hessian of the mean KL on observations[::5]) v + cg_damping * v, at the current policy."""
        sub = observations[::FVP_SUBSAMPLE]
        with th.no_grad():
            old_sub = copy.copy(self.policy.get_distribution(sub))
        grad_kl = flat_grad(mean_kl(old_sub, self.policy.get_distribution(sub)), params, create_graph=True)

        def fvp(vector: th.Tensor) -> th.Tensor:
            return flat_grad((grad_kl * vector).sum(), params, retain_graph=True) + self.cg_damping * vector

        return fvp

    def _line_search_try(self, step_size: float, kl: float, improvement: float, accepted: bool) -> None:
        """Hook called on every line-search try (no-op; tests record tries through it)."""

    def train(self) -> None:
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        data = self._full_batch()
        observations, actions = data.observations, data.actions
        if isinstance(self.action_space, spaces.Discrete):
            actions = actions.long().flatten()
        advantages = data.advantages
        if self.normalize_advantage:  # SB2: numpy std, ddof=0
            advantages = (advantages - advantages.mean()) / (advantages.std(unbiased=False) + 1e-8)

        params = self._actor_params()
        with th.no_grad():
            old_dist = copy.copy(self.policy.get_distribution(observations))
            old_log_prob = old_dist.log_prob(actions)
        objective = partial(self._objective, observations, actions, advantages, old_dist, old_log_prob)

        gain_before, _, _ = objective()
        grad = flat_grad(gain_before, params)
        gain_before = gain_before.item()
        success, kl_accepted, gain_after = False, 0.0, gain_before
        if not bool((grad.abs() <= 1e-8).all()):  # SB2: np.allclose(grad, 0) -> no policy step
            fvp = self.fisher_vector_product_fn(observations, params)
            stepdir = conjugate_gradient(fvp, grad, self.cg_max_steps)
            assert th.isfinite(stepdir).all()
            shs = 0.5 * stepdir.dot(fvp(stepdir))
            fullstep = stepdir / th.sqrt(shs.abs() / self.target_kl)
            theta_before = th.cat([p.detach().reshape(-1) for p in params]).clone()
            step_size = 1.0
            for _ in range(self.line_search_max_iter):
                set_flat(params, theta_before + step_size * fullstep)
                with th.no_grad():
                    gain, kl, finite = objective()
                improvement = gain.item() - gain_before
                success = accept_step(kl.item(), improvement, self.target_kl, finite)
                self._line_search_try(step_size, kl.item(), improvement, success)
                if success:
                    kl_accepted, gain_after = kl.item(), gain.item()
                    break
                step_size *= self.line_search_shrinking_factor
            if not success:
                set_flat(params, theta_before)

        # Critic: SB2 dataset.iterbatches(shuffle=True, include_final_partial_batch=False)
        value_losses = []
        n = self.rollout_buffer.buffer_size * self.rollout_buffer.n_envs
        for _ in range(self.n_critic_updates):
            indices = np.arange(n)
            np.random.shuffle(indices)
            for start in range(0, n - self.batch_size + 1, self.batch_size):
                batch = self.rollout_buffer._get_samples(indices[start : start + self.batch_size])
                value_loss = F.mse_loss(self.policy.predict_values(batch.observations).flatten(), batch.returns)
                value_losses.append(value_loss.item())
                self.policy.optimizer.zero_grad()
                value_loss.backward()
                for p in params:  # the actor moves only through the line search
                    p.grad = None
                self.policy.optimizer.step()

        self._n_updates += 1
        explained_var = explained_variance(self.rollout_buffer.values.flatten(), self.rollout_buffer.returns.flatten())
        self.logger.record("train/policy_objective", gain_after)
        self.logger.record("train/value_loss", np.mean(value_losses) if value_losses else math.nan)
        self.logger.record("train/kl_divergence_loss", kl_accepted)
        self.logger.record("train/explained_variance", explained_var)
        self.logger.record("train/is_line_search_success", float(success))
        if hasattr(self.policy, "log_std"):
            self.logger.record("train/std", th.exp(self.policy.log_std).mean().item())
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
