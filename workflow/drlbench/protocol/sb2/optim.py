"""Stable Baselines 2's Adam: its MpiAdam (common/mpi_adam.py) and TensorFlow 1's
tf.train.AdamOptimizer, which SB2's other algorithms use, share this arithmetic; torch's Adam
adds epsilon after the bias correction, so its effective epsilon is sqrt(1 - beta2^t) times
SB2's (32 times smaller at the first step, the same after a few thousand)."""

from __future__ import annotations

import math

import torch as th


class MpiAdam(th.optim.Optimizer):
    """Adam with SB2 MpiAdam's arithmetic (common/mpi_adam.py:55-62), which is also TensorFlow
    1's AdamOptimizer's: the parameter moves by -lr * sqrt(1 - beta2^t) / (1 - beta1^t) * m / (sqrt(v) + eps)."""

    def __init__(self, params, lr: float = 1e-3, betas: tuple[float, float] = (0.9, 0.999), eps: float = 1e-8):
        super().__init__(params, dict(lr=lr, betas=betas, eps=eps))

    @th.no_grad()
    def step(self, closure=None):
        for group in self.param_groups:
            beta1, beta2 = group["betas"]
            # The parameters at each step count, with foreach calls over them (the same arithmetic
            # per tensor as one call per tensor: fewer Python calls at small networks' sizes).
            by_step: dict[int, list[th.Tensor]] = {}
            for param in group["params"]:
                if param.grad is None:
                    continue
                state = self.state[param]
                if not state:
                    state["step"] = 0
                    state["exp_avg"] = th.zeros_like(param)
                    state["exp_avg_sq"] = th.zeros_like(param)
                state["step"] += 1
                by_step.setdefault(state["step"], []).append(param)
            for t, params in by_step.items():
                grads = [param.grad for param in params]
                exp_avgs = [self.state[param]["exp_avg"] for param in params]
                exp_avg_sqs = [self.state[param]["exp_avg_sq"] for param in params]
                step_size = group["lr"] * math.sqrt(1 - beta2**t) / (1 - beta1**t)
                th._foreach_mul_(exp_avgs, beta1)
                th._foreach_add_(exp_avgs, grads, alpha=1 - beta1)
                th._foreach_mul_(exp_avg_sqs, beta2)
                th._foreach_addcmul_(exp_avg_sqs, grads, grads, value=1 - beta2)
                denominators = th._foreach_sqrt(exp_avg_sqs)
                th._foreach_add_(denominators, group["eps"])
                th._foreach_addcdiv_(params, exp_avgs, denominators, value=-step_size)
