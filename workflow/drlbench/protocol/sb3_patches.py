"""What costs a job more than its networks and simulator do, done without changing a row
(tests/golden): torch's optimizers importing torch.compile's machinery, and SB3's per-step
bookkeeping at the thesis's network sizes."""

from __future__ import annotations

import sys
from collections.abc import Iterable

import torch as th
import torch._compile


def skip_dynamo_import() -> None:
    """torch.optim.Optimizer's methods (__init__ among them, through add_param_group) import
    torch._dynamo on their first call only to exclude themselves from torch.compile's tracing:
    5 s of a job's start here, more than a miniature run's training. No job compiles anything,
    so each such method is marked as already excluded: it then calls itself directly.
    Optimizers whose step imports torch._dynamo itself (torch's Adam and RMSprop) still do."""
    if "torch._dynamo" in sys.modules:
        return
    wrapper = torch._compile._disable_dynamo(lambda: None).__code__
    for cls in (th.optim.Optimizer, *vars(th.optim).values()):
        if isinstance(cls, type) and issubclass(cls, th.optim.Optimizer):
            for method in vars(cls).values():
                if getattr(method, "__code__", None) is wrapper and getattr(method.__wrapped__, "__dynamo_disable", None) is None:
                    setattr(method.__wrapped__, "__dynamo_disable", method.__wrapped__)


def polyak_update(params: Iterable[th.Tensor], target_params: Iterable[th.Tensor], tau: float) -> None:
    """stable_baselines3.common.utils.polyak_update's arithmetic, target <- target * (1 - tau)
    + tau * param in place, as two foreach calls over all tensors instead of two per tensor."""
    sources, targets = list(params), list(target_params)
    if len(sources) != len(targets):
        raise ValueError(f"polyak_update: {len(sources)} parameters for {len(targets)} targets")
    with th.no_grad():
        th._foreach_mul_(targets, 1 - tau)
        th._foreach_add_(targets, sources, alpha=tau)


class ModeOnce:
    """A policy mixin: SB3 switches the training mode of every module before each action it
    samples and each update; these policies have no module that behaves differently in the two
    modes (no dropout, no batch norm), so a switch to the mode already set is skipped."""

    _mode: bool | None = None

    def set_training_mode(self, mode: bool) -> None:
        if self._mode is not mode:
            self.switch_training_mode(mode)
            self._mode = mode

    def switch_training_mode(self, mode: bool) -> None:
        super().set_training_mode(mode)
