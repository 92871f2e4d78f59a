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
