"""Algorithm classes that Stable-Baselines3 lacks in the form the thesis needs."""

from __future__ import annotations

from typing import Any

import torch
from stable_baselines3 import DDPG as _SB3DDPG
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import FloatSchedule, update_learning_rate


class DDPG(_SB3DDPG):
    """SB3's DDPG with one learning rate for the actor (`learning_rate`) and one for the critic
    (`critic_learning_rate`), as Stable Baselines' DDPG had (actor_lr, critic_lr).

    The saved zip holds only SB3 classes and plain values, so `stable_baselines3.DDPG.load`
    reads it without this package (the critic rate is then a plain attribute).
    """

    def __init__(self, *args: Any, critic_learning_rate: float | Schedule = 1e-3, **kwargs: Any):
        self.critic_learning_rate = critic_learning_rate
        super().__init__(*args, **kwargs)

    def _setup_model(self) -> None:
        super()._setup_model()
        self.critic_lr_schedule = FloatSchedule(self.critic_learning_rate)
        update_learning_rate(self.critic.optimizer, self.critic_lr_schedule(1.0))

    def _update_learning_rate(self, optimizers: list[torch.optim.Optimizer] | torch.optim.Optimizer) -> None:
        # TD3.train passes [actor optimizer, critic optimizer].
        actor_optimizer, critic_optimizer = optimizers
        super()._update_learning_rate(actor_optimizer)
        critic_rate = self.critic_lr_schedule(self._current_progress_remaining)
        self.logger.record("train/critic_learning_rate", critic_rate)
        update_learning_rate(critic_optimizer, critic_rate)
